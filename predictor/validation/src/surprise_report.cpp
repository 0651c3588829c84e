// The surprise experiment's table and results.json (surprise_experiment.hpp).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <utility>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/validation/paired_difference.hpp"
#include "contactfusion/validation/report.hpp"
#include "contactfusion/validation/surprise_experiment.hpp"
#include "contactfusion/validation/touch_metrics.hpp"

namespace contactfusion::predictor {

// The validation report's stylesheet (report/report.css, embedded at build time).
extern const char* const kReportCss;

namespace {

using Json = nlohmann::ordered_json;

const char* KindName(SurpriseCaseKind k) {
  switch (k) {
    case SurpriseCaseKind::kUnexpected: return "unexpected";
    case SurpriseCaseKind::kMissing: return "missing";
    case SurpriseCaseKind::kMoved: return "moved";
    case SurpriseCaseKind::kNormal: return "normal";
  }
  return "?";
}

constexpr double kDeg = 180.0 / M_PI;

// Median over the objects of a track's error after the a-th pose_after entry (those that got that far).
template <class F>
double MedianAt(const std::vector<ObjectPoseTrack>& objects, std::size_t a, bool depth, F field, int* n) {
  std::vector<double> v;
  for (const ObjectPoseTrack& o : objects) {
    const auto& errors = depth ? o.depth : o.refined;
    if (a < errors.size()) v.push_back(field(errors[a]));
  }
  *n = static_cast<int>(v.size());
  return Median(v);
}

constexpr double kWorseMargin = 0.0005;  // m: further off than the camera by more than this counts as worse

// The audit of the refined positions after each pose_after entry some object got to, over the
// objects that got that far: (touches, audit).
std::vector<std::pair<int, RefinementAudit>> Audits(const SurpriseResults& r, const SurpriseCaseResult& c) {
  std::vector<std::pair<int, RefinementAudit>> out;
  for (std::size_t a = 0; a < r.pose_after.size(); ++a) {
    std::vector<RefinementSample> samples;
    for (const ObjectPoseTrack& o : c.objects)
      if (a < o.position.size()) samples.push_back(o.position[a]);
    if (!samples.empty()) out.emplace_back(r.pose_after[a], AuditRefinement(samples, kWorseMargin));
  }
  return out;
}

// Refined − depth posterior's position error per object after the a-th pose_after entry (m).
PairedDifference PoseDifferenceAt(const SurpriseCaseResult& c, std::size_t a) {
  std::vector<double> d;
  for (const ObjectPoseTrack& o : c.objects)
    if (a < o.refined.size() && a < o.depth.size()) d.push_back(o.refined[a].position_m - o.depth[a].position_m);
  return SummarizePairedDifferences(d);
}

// With − without refinement, the contacts' ε per touch both rows detected (m).
PairedDifference TouchDifference(const SurpriseCaseResult& c) {
  std::vector<double> d;
  for (const TouchErrorPair& t : c.touch_errors) d.push_back(t.with_m - t.without_m);  // NaN where either missed: left out
  return SummarizePairedDifferences(d);
}

// "mean ± half width" in the unit `scale` turns metres into, with `digits` decimals.
std::string MeanWithInterval(const PairedDifference& d, double scale, int digits) {
  if (d.n == 0) return "—";
  return FixedText(scale * d.mean, digits) + " ± " + (std::isfinite(d.half_width_95) ? FixedText(scale * d.half_width_95, digits) : "∞");
}

Json DifferenceJson(const PairedDifference& d) {
  return {{"pairs", d.n},
          {"mean_m", RoundTo(d.mean, 1e6)},
          {"half_width_95_m", RoundedOrNull(d.half_width_95, 1e6)},
          {"median_m", RoundTo(d.median, 1e6)},
          {"lower", d.lower},
          {"higher", d.higher}};
}

Json VectorJson(const Eigen::Vector3d& v) { return {RoundTo(v.x(), 1e6), RoundTo(v.y(), 1e6), RoundTo(v.z(), 1e6)}; }

Json ErrorJson(const PoseError& e) {
  return {{"position_m", RoundTo(e.position_m, 1e6)}, {"rotation_deg", RoundTo(e.rotation_rad * kDeg, 1e4)}};
}

}  // namespace

namespace {

// A table as cells: the text table and the page draw the same ones.
struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // below it
};

Table CasesTable(const SurpriseResults& r) {
  Table t;
  t.title = "Surprises per case (seeds pooled)";
  t.header = {"Case", "Kind", "Scored", "Detected", "Delay median [ms]", "False/touch", "False/s free", "Touches with contacts"};
  for (const SurpriseCaseResult& c : r.cases) {
    const bool normal = c.kind == SurpriseCaseKind::kNormal;
    t.rows.push_back(
        {c.name, KindName(c.kind), std::to_string(normal ? c.all_touches : c.touches),
         normal ? "—" : std::to_string(c.detected) + "/" + std::to_string(c.touches) + " (" +
                            std::to_string(c.touches ? 100 * c.detected / c.touches : 0) + "%)",
         c.delays_s.empty() ? "—" : FixedText(1000 * Median(c.delays_s), 0),
         FixedText(c.all_touches ? static_cast<double>(c.false_onsets) / c.all_touches : 0.0, 2),
         FixedText(c.free_time_s > 0 ? c.false_onsets_free / c.free_time_s : 0.0, 3),
         c.kind == SurpriseCaseKind::kMissing ? std::to_string(c.touches_with_contacts) + "/" + std::to_string(c.all_touches) : "—"});
  }
  for (const SurpriseCaseResult& c : r.cases)
    if (!c.contact_delays_s.empty())
      t.note += c.name + ": the first reported contact came " + FixedText(1000 * Median(c.contact_delays_s), 0) +
                " ms (median) after the true contact — no surprise about it can come sooner. ";
  for (const SurpriseCaseResult& c : r.cases)
    t.note += c.name + ": onsets " + std::to_string(c.onsets_unexpected) + " unexpected, " + std::to_string(c.onsets_missing) +
              " missing over " + std::to_string(c.all_touches) + " touches. ";
  return t;
}

Table PoseTable(const SurpriseResults& r, const SurpriseCaseResult& c) {
  Table t;
  t.title = c.name + ": the object's pose error in the world, median over " + std::to_string(c.objects.size()) + " objects";
  t.header = {"After", "Refined: position [cm]", "rotation [°]", "Depth posterior alone: position [cm]", "rotation [°]",
              "Objects", "Refined − depth, per object: mean ± 95 % [mm]", "lower | higher"};
  std::vector<double> bp, br;
  for (const ObjectPoseTrack& o : c.objects) bp.push_back(o.before.position_m), br.push_back(o.before.rotation_rad);
  t.rows.push_back({"no touch (the estimate)", FixedText(100 * Median(bp), 2), FixedText(kDeg * Median(br), 2), "", "",
                    std::to_string(c.objects.size()), "", ""});
  for (std::size_t a = 0; a < r.pose_after.size(); ++a) {
    int n = 0, m = 0;
    const double rp = MedianAt(c.objects, a, false, [](const PoseError& e) { return e.position_m; }, &n);
    const double rr = MedianAt(c.objects, a, false, [](const PoseError& e) { return e.rotation_rad; }, &n);
    const double dp = MedianAt(c.objects, a, true, [](const PoseError& e) { return e.position_m; }, &m);
    const double dr = MedianAt(c.objects, a, true, [](const PoseError& e) { return e.rotation_rad; }, &m);
    if (n == 0) continue;
    const PairedDifference d = PoseDifferenceAt(c, a);
    t.rows.push_back({std::to_string(r.pose_after[a]) + (r.pose_after[a] == 1 ? " touch" : " touches"), FixedText(100 * rp, 2),
                      FixedText(kDeg * rr, 2), FixedText(100 * dp, 2), FixedText(kDeg * dr, 2), std::to_string(n),
                      MeanWithInterval(d, 1000, 1), std::to_string(d.lower) + " | " + std::to_string(d.higher)});
  }
  int lowered = 0, below_depth = 0, never_worse = 0, compared = 0;
  const std::size_t three = std::find(r.pose_after.begin(), r.pose_after.end(), 3) - r.pose_after.begin();
  for (const ObjectPoseTrack& o : c.objects) {
    if (o.refined.empty()) continue;
    ++compared;
    if (o.refined.back().position_m < o.before.position_m) ++lowered;
    if (o.refined.back().position_m <= o.depth.back().position_m + 1e-9) ++never_worse;
    if (three < o.refined.size() && o.refined[three].position_m < o.depth[three].position_m) ++below_depth;
  }
  const std::string of = "/" + std::to_string(compared);
  t.note = "Position error lowered by the touches (after the last vs the estimate): " + std::to_string(lowered) + of +
           " objects; refined at most the depth posterior's (after the last): " + std::to_string(never_worse) + of +
           "; below it after 3 touches: " + std::to_string(below_depth) + of +
           ". Refined − depth: the paired difference's mean with its 95 % interval (Student's t); where the interval holds 0, "
           "these objects cannot tell the two apart.";
  return t;
}

Table AuditTable(const SurpriseResults& r, const SurpriseCaseResult& c) {
  Table t;
  t.title = c.name + ": refined against the depth posterior alone, per object (position)";
  t.header = {"After", "Objects", "Worse by > 0.5 mm", "Expected: as claimed", "calibrated", "Move scale κ", "NEES median"};
  for (const auto& [touches, audit] : Audits(r, c)) {
    t.rows.push_back({std::to_string(touches) + (touches == 1 ? " touch" : " touches"), std::to_string(audit.objects),
                      std::to_string(audit.worse), FixedText(audit.worse_expected, 1), FixedText(audit.worse_expected_calibrated, 1),
                      std::isfinite(audit.move_scale) ? FixedText(audit.move_scale, 2) + " ± " + FixedText(audit.move_scale_se, 2) : "—",
                      FixedText(audit.nees_median, 2)});
  }
  t.note =
      "Expected: the objects the posterior mean of a correct model would leave worse, given the same moves and the refinement's "
      "covariance (as claimed, and scaled to a mean normalised squared error of 3 on these objects): its remaining error owes "
      "nothing to its move, so it points along the move about as often as not. κ: the scale of the moves that fits the truth "
      "best (1: as far as they should; < 1: too far). NEES: χ²₃'s median is 2.37.";
  return t;
}

Table ErrorTable(const SurpriseResults& r) {
  Table t;
  t.title = "Contacts' ε (measuring cycles, matched one to one)";
  t.header = {"Case", "Without refinement [cm]", "Detected", "With refinement [cm]", "Detected",
              "With − without, per touch: mean ± 95 % [cm]", "median", "lower | higher", "Per seed, without | with [cm]"};
  for (const SurpriseCaseResult& c : r.cases) {
    if (c.measured == 0) continue;
    std::string per_seed;
    for (const auto& [a, b] : c.error_per_seed_m) per_seed += (per_seed.empty() ? "" : "  ") + FixedText(100 * a, 2) + " | " + FixedText(100 * b, 2);
    const PairedDifference d = TouchDifference(c);
    t.rows.push_back({c.name, FixedText(100 * c.error_fused_m, 2), std::to_string(c.detected_fused) + "/" + std::to_string(c.measured),
                      FixedText(100 * c.error_refined_m, 2), std::to_string(c.detected_refined) + "/" + std::to_string(c.measured),
                      MeanWithInterval(d, 100, 2), d.n ? FixedText(100 * d.median, 2) : "—",
                      std::to_string(d.lower) + " | " + std::to_string(d.higher), per_seed});
  }
  t.note = "With − without: over the touches both rows detected, the paired difference's mean with its 95 % interval "
           "(Student's t), its median, and the touches refinement put nearer (lower) and further (higher).";
  return t;
}

std::vector<Table> Tables(const SurpriseResults& r) {
  std::vector<Table> tables{CasesTable(r)};
  for (const SurpriseCaseResult& c : r.cases)
    if (!c.objects.empty()) {
      tables.push_back(PoseTable(r, c));
      tables.push_back(AuditTable(r, c));
    }
  tables.push_back(ErrorTable(r));
  return tables;
}

}  // namespace

std::string SurpriseTableText(const SurpriseResults& r) {
  std::ostringstream os;
  for (const Table& t : Tables(r)) {
    std::vector<std::size_t> width(t.header.size(), 0);
    for (std::size_t c = 0; c < t.header.size(); ++c) width[c] = DisplayWidth(t.header[c]);
    for (const auto& row : t.rows)
      for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], DisplayWidth(row[c]));
    auto line = [&](const std::vector<std::string>& cells) {
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string pad(width[c] - DisplayWidth(cells[c]), ' ');
        os << (c == 0 ? cells[c] + pad : "  " + pad + cells[c]);  // the first column left, the rest right
      }
      os << "\n";
    };
    os << t.title << ":\n";
    line(t.header);
    for (const auto& row : t.rows) line(row);
    if (!t.note.empty()) os << t.note << "\n";
    os << "\n";
  }
  return os.str();
}

void WriteSurpriseReportHtml(const SurpriseResults& r, const std::string& path) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>contactfusion surprise: "
       << EscapeHtml(r.scenario) << "</title>\n<style>\n" << kReportCss << "</style>\n</head>\n<body>\n<h1>Surprise and refinement: "
       << EscapeHtml(r.scenario) << "</h1>\n<p class=\"summary\">Seeds";
  for (int s : r.seeds) html << " " << s;
  html << "; the mirror wrong on purpose, case by case, on the validation's world, sensors and protocol. Every figure is in "
          "results.json.</p>\n";
  for (const Table& t : Tables(r)) {
    html << "<h2>" << EscapeHtml(t.title) << "</h2>\n<table>\n<thead><tr>";
    for (const std::string& h : t.header) html << "<th>" << EscapeHtml(h) << "</th>";
    html << "</tr></thead>\n<tbody>\n";
    for (const auto& row : t.rows) {
      html << "<tr>";
      for (std::size_t c = 0; c < row.size(); ++c) html << "<td" << (c == 0 ? " class=\"name\"" : "") << ">" << EscapeHtml(row[c]) << "</td>";
      html << "</tr>\n";
    }
    html << "</tbody>\n</table>\n";
    if (!t.note.empty()) html << "<p class=\"summary\">" << EscapeHtml(t.note) << "</p>\n";
  }
  html << "</body>\n</html>\n";
  const std::string text = html.str();
  WriteAtomically(path, ".html", [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    CF_THROW_UNLESS(out.good(), path, ": write failed");
  });
}

void WriteSurpriseResultsJson(const SurpriseResults& r, const std::string& path) {
  Json json;
  json["scenario"] = r.scenario;
  json["seeds"] = r.seeds;
  json["pose_after"] = r.pose_after;
  Json cases = Json::array();
  for (const SurpriseCaseResult& c : r.cases) {
    Json k;
    k["name"] = c.name;
    k["kind"] = KindName(c.kind);
    k["touches"] = c.all_touches;
    k["scored"] = c.touches;
    k["detected"] = c.detected;
    k["detection_rate"] = c.touches ? RoundTo(static_cast<double>(c.detected) / c.touches, 1e4) : 0.0;
    Json delays = Json::array();
    for (double d : c.delays_s) delays.push_back(RoundTo(d, 1e6));
    k["delays_s"] = delays;
    k["delay_median_s"] = c.delays_s.empty() ? Json() : Json(RoundTo(Median(c.delays_s), 1e6));
    Json contact_delays = Json::array();
    for (double d : c.contact_delays_s) contact_delays.push_back(RoundTo(d, 1e6));
    k["contact_delays_s"] = contact_delays;
    k["false_onsets"] = c.false_onsets;
    k["false_onsets_free"] = c.false_onsets_free;
    k["onsets_unexpected"] = c.onsets_unexpected;
    k["onsets_missing"] = c.onsets_missing;
    k["false_per_touch"] = c.all_touches ? RoundTo(static_cast<double>(c.false_onsets) / c.all_touches, 1e4) : 0.0;
    k["free_time_s"] = RoundTo(c.free_time_s, 1e6);
    k["false_per_s_free"] = c.free_time_s > 0 ? RoundTo(c.false_onsets_free / c.free_time_s, 1e4) : 0.0;
    k["touches_with_contacts"] = c.touches_with_contacts;
    k["measured"] = c.measured;
    k["error_fused_m"] = RoundTo(c.error_fused_m, 1e6);
    k["error_refined_m"] = RoundTo(c.error_refined_m, 1e6);
    k["detected_fused"] = c.detected_fused;
    k["detected_refined"] = c.detected_refined;
    Json per_seed = Json::array();
    for (const auto& [a, b] : c.error_per_seed_m) per_seed.push_back({RoundTo(a, 1e6), RoundTo(b, 1e6)});
    k["error_per_seed_m"] = per_seed;
    Json touch_errors = Json::array();
    for (const TouchErrorPair& t : c.touch_errors)
      touch_errors.push_back({{"seed", t.seed},
                              {"object", t.object},
                              {"touch", t.touch},
                              {"without_m", RoundedOrNull(t.without_m, 1e6)},
                              {"with_m", RoundedOrNull(t.with_m, 1e6)}});
    k["touch_errors"] = touch_errors;
    k["touch_difference"] = DifferenceJson(TouchDifference(c));
    Json objects = Json::array();
    for (const ObjectPoseTrack& o : c.objects) {
      Json j;
      j["seed"] = o.seed;
      j["object"] = o.object;
      j["touches"] = o.touches;
      j["touches_felt"] = o.touches_felt;
      j["before"] = ErrorJson(o.before);
      Json a = Json::array(), b = Json::array();
      for (const PoseError& e : o.refined) a.push_back(ErrorJson(e));
      for (const PoseError& e : o.depth) b.push_back(ErrorJson(e));
      j["refined"] = a;
      j["depth_posterior"] = b;
      Json position = Json::array();
      for (const RefinementSample& p : o.position) {
        Json covariance = Json::array();
        for (int row = 0; row < 3; ++row) covariance.push_back(VectorJson(p.refined_covariance.row(row).transpose()));
        position.push_back({{"depth_posterior_error_m", VectorJson(p.camera_error)},
                            {"refined_error_m", VectorJson(p.refined_error)},
                            {"refined_covariance_m2", covariance}});
      }
      j["position"] = position;
      objects.push_back(j);
    }
    k["objects"] = objects;
    Json pose_difference = Json::array();
    for (std::size_t a = 0; a < r.pose_after.size(); ++a) {
      const PairedDifference d = PoseDifferenceAt(c, a);
      if (d.n == 0) continue;
      Json j = DifferenceJson(d);
      j["after"] = r.pose_after[a];
      pose_difference.push_back(j);
    }
    k["pose_difference"] = pose_difference;
    Json audits = Json::array();
    for (const auto& [touches, audit] : Audits(r, c)) {
      audits.push_back({{"after", touches},
                        {"objects", audit.objects},
                        {"worse_margin_m", kWorseMargin},
                        {"worse", audit.worse},
                        {"worse_expected", RoundTo(audit.worse_expected, 1e3)},
                        {"worse_expected_calibrated", RoundTo(audit.worse_expected_calibrated, 1e3)},
                        {"move_scale", RoundTo(audit.move_scale, 1e4)},
                        {"move_scale_se", RoundTo(audit.move_scale_se, 1e4)},
                        {"nees_median", RoundTo(audit.nees_median, 1e4)}});
    }
    k["refinement_audit"] = audits;
    k["notes"] = c.notes;
    cases.push_back(k);
  }
  json["cases"] = cases;
  const std::string text = json.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
  WriteAtomically(path, ".json", [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    CF_THROW_UNLESS(out.good(), path, ": write failed");
  });
}

}  // namespace contactfusion::predictor
