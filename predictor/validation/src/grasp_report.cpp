// The grasping experiment's table, results.json, timing.json and report.html (grasp_experiment.hpp).
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "contactfusion/validation/grasp_experiment.hpp"
#include "contactfusion/validation/report.hpp"

namespace contactfusion::predictor {

// The reports' stylesheet and the grasp view's script (report/, embedded at build time).
extern const char* const kReportCss;
extern const char* const kGraspReportJs;
extern const char* const kView3dJs;

namespace {

using Json = nlohmann::ordered_json;

Json Point(const Eigen::Vector3d& p) { return Json::array({RoundTo(p.x(), 1e6), RoundTo(p.y(), 1e6), RoundTo(p.z(), 1e6)}); }

Json ActedJson(const grasp::ActedContact& a) {
  return {{"t", RoundTo(a.t, 1e6)}, {"p", Point(a.p_W)}, {"palm_side", a.on_palm_side}, {"lateral", RoundTo(a.lateral, 1e6)},
          {"shift", RoundTo(a.shift, 1e6)}, {"real", a.real}};
}

Json ResultsJson(const GraspResults& r) {
  Json json;
  json["scenario"] = r.scenario;
  json["seeds"] = r.seeds;
  Json controllers = Json::array();
  for (const GraspControllerSummary& c : r.controllers)
    controllers.push_back({{"name", c.name}, {"trials", c.trials}, {"successes", c.successes},
                           {"push_median_m", RoundedOrNull(c.push_median_m, 1e6)}, {"corrections_mean", RoundedOrNull(c.corrections_mean, 1e4)},
                           {"time_to_grasp_median_s", RoundedOrNull(c.time_to_grasp_median_s, 1e6)}});
  json["controllers"] = controllers;
  Json trials = Json::array();
  for (const GraspTrialResult& t : r.trials) {
    Json per = Json::array();
    for (std::size_t i = 0; i < t.controllers.size(); ++i) {
      const GraspOutcome& o = t.controllers[i];
      Json acted = Json::array();
      for (const grasp::ActedContact& a : o.acted) acted.push_back(ActedJson(a));
      per.push_back({{"name", r.controllers[i].name}, {"success", o.success}, {"failure", o.failure},
                     {"push_m", RoundTo(o.push_m, 1e6)}, {"corrections", o.corrections},
                     {"time_to_grasp_s", RoundedOrNull(o.time_to_grasp_s, 1e6)}, {"rise_m", RoundTo(o.rise_m, 1e6)},
                     {"slip_m", RoundTo(o.slip_m, 1e6)}, {"contacts_acted", acted}});
    }
    trials.push_back({{"seed", t.seed}, {"trial", t.trial}, {"offset", Point(t.offset_W)}, {"belief_error", Point(t.belief_error_W)},
                      {"controllers", per}});
  }
  json["trials"] = trials;
  return json;
}

std::string Dump(const Json& j, int indent) { return j.dump(indent, ' ', false, Json::error_handler_t::replace); }

std::vector<std::vector<std::string>> Rows(const GraspResults& r) {
  std::vector<std::vector<std::string>> rows;
  for (const GraspControllerSummary& c : r.controllers) {
    const double rate = c.trials ? 100.0 * c.successes / c.trials : 0.0;
    rows.push_back({c.name, std::to_string(c.successes) + "/" + std::to_string(c.trials) + " (" + FixedText(rate, 0) + " %)",
                    FixedText(100 * c.push_median_m, 2), FixedText(c.corrections_mean, 2), FixedText(c.time_to_grasp_median_s, 2)});
  }
  return rows;
}
const std::vector<std::string> kHeader{"Controller", "Success", "Push median [cm]", "Corrections", "Time to grasp [s]"};

std::string SeedList(const std::vector<int>& seeds) {
  std::string s;
  for (std::size_t i = 0; i < seeds.size(); ++i) s += (i ? " " : "") + std::to_string(seeds[i]);
  return s;
}

}  // namespace

std::string GraspTableText(const GraspResults& r) {
  const auto rows = Rows(r);
  std::vector<std::size_t> width(kHeader.size());
  for (std::size_t c = 0; c < kHeader.size(); ++c) {
    width[c] = DisplayWidth(kHeader[c]);
    for (const auto& row : rows) width[c] = std::max(width[c], DisplayWidth(row[c]));
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::size_t pad = width[c] - DisplayWidth(cells[c]);
      s += c == 0 ? cells[c] + std::string(pad, ' ') : std::string(pad + 2, ' ') + cells[c];
    }
    return s + "\n";
  };
  std::string out = "Grasp " + r.scenario + ", seeds " + SeedList(r.seeds) + ": " + std::to_string(r.trials.size()) +
                    " trials per controller\n";
  out += line(kHeader);
  for (const auto& row : rows) out += line(row);
  return out;
}

void WriteGraspResultsJson(const GraspResults& r, const std::string& path) { WriteFile(path, Dump(ResultsJson(r), 2) + "\n"); }

void WriteGraspTimingJson(const GraspTiming& t, const std::string& path) {
  Json json;
  json["total_s"] = RoundTo(t.total_s, 1e3);
  json["jobs"] = t.jobs;
  Json per = Json::object();
  for (const auto& [name, s] : t.controller_s) per[name] = RoundTo(s, 1e3);
  json["controllers"] = per;
  WriteFile(path, Dump(json, 2) + "\n");
}

void WriteGraspReportHtml(const GraspResults& r, const std::string& path, const std::string& three_js_path) {
  const std::string three_js = ReadScript(three_js_path, "libjs-three");
  Json data = ResultsJson(r);
  data["object"] = {{"radius", RoundTo(r.object_radius, 1e6)}, {"height", RoundTo(r.object_height, 1e6)},
                    {"base_z", RoundTo(r.object_base_z, 1e6)}};
  Json views = Json::array();
  for (const GraspView& v : r.views) {
    Json hand = Json::array(), object = Json::array(), believed = Json::array(), t = Json::array(), acted = Json::array();
    for (std::size_t i = 0; i < v.t.size(); ++i) {
      t.push_back(RoundTo(v.t[i], 1e3));
      hand.push_back(Point(v.hand_W[i]));
      object.push_back(Point(v.object_W[i]));
      believed.push_back(Point(v.believed_W[i]));
    }
    for (const grasp::ActedContact& a : v.acted) acted.push_back(ActedJson(a));
    views.push_back({{"seed", v.seed}, {"trial", v.trial}, {"controller", v.controller}, {"t", t}, {"hand", hand},
                     {"object", object}, {"believed", believed}, {"acted", acted}});
  }
  data["views"] = views;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>contactfusion grasp: "
       << EscapeHtml(r.scenario) << "</title>\n<style>\n" << kReportCss << "</style>\n</head>\n<body>\n<h1>Grasping: "
       << EscapeHtml(r.scenario) << "</h1>\n<p class=\"summary\">Seeds " << SeedList(r.seeds) << "; " << r.trials.size()
       << " trials per controller, the same trials for each. Every figure is in results.json.</p>\n<table>\n<thead><tr>";
  for (const std::string& h : kHeader) html << "<th>" << EscapeHtml(h) << "</th>";
  html << "</tr></thead>\n<tbody>\n";
  for (const auto& row : Rows(r)) {
    html << "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) html << "<td" << (c == 0 ? " class=\"name\"" : "") << ">" << EscapeHtml(row[c]) << "</td>";
    html << "</tr>\n";
  }
  html << "</tbody>\n</table>\n<h2>Trials</h2>\n<table>\n<thead><tr><th>Seed</th><th>Trial</th><th>Belief error [cm]</th>";
  for (const GraspControllerSummary& c : r.controllers) html << "<th>" << EscapeHtml(c.name) << "</th>";
  html << "</tr></thead>\n<tbody>\n";
  for (const GraspTrialResult& t : r.trials) {
    html << "<tr><td>" << t.seed << "</td><td>" << t.trial << "</td><td>" << FixedText(100 * t.belief_error_W.x(), 1) << ", "
         << FixedText(100 * t.belief_error_W.y(), 1) << "</td>";
    for (const GraspOutcome& o : t.controllers)
      html << "<td>" << (o.success ? "held" : EscapeHtml(o.failure)) << "; push " << FixedText(100 * o.push_m, 1) << " cm, "
           << o.corrections << " corr.</td>";
    html << "</tr>\n";
  }
  html << "</tbody>\n</table>\n<h2>A trial in 3D</h2>\n<p><select id=\"view-select\"></select></p>\n"
       << "<div id=\"view-box\" class=\"view\"><p id=\"webgl-status\" class=\"status\"></p></div>\n"
       << "<script type=\"application/json\" id=\"report-data\">" << EscapeJsonForHtml(Dump(data, -1)) << "</script>\n"
       << "<script>\n" << EscapeScript(three_js) << "\n</script>\n"
       << "<script>" << EscapeScript(std::string("\n") + kView3dJs) << "</script>\n"
       << "<script>" << EscapeScript(std::string("\n") + kGraspReportJs) << "</script>\n</body>\n</html>\n";
  WriteFile(path, html.str());
}

}  // namespace contactfusion::predictor
