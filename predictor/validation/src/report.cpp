#include "contactfusion/validation/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/output_file.hpp"

namespace contactfusion::predictor {

// The page's stylesheet and script: report/report.css and report/report.js, embedded at build
// time (cmake/EmbedReportAssets.cmake). Their colours are part of the report's look and of
// report_test's pixel checks.
extern const char* const kReportCss;
extern const char* const kReportJs;
extern const char* const kView3dJs;  // the 3D view's renderer and orbit camera (report/view3d.js)
namespace {

using Json = nlohmann::ordered_json;

// Quanta of the rounding (per unit): 1e-6 m, 1e-6 s, 1e-6 for unit vectors, 1e-4 for rates
// and likelihoods.
constexpr double kPerMetre = 1e6;
constexpr double kPerSecond = 1e6;
constexpr double kPerUnit = 1e6;
constexpr double kPerRate = 1e4;
constexpr double kPerLikelihood = 1e4;
constexpr double kPerTimingSecond = 1e3;

Json Point(const Eigen::Vector3d& p, double per_unit = kPerMetre) {
  return Json::array({RoundTo(p.x(), per_unit), RoundTo(p.y(), per_unit), RoundTo(p.z(), per_unit)});
}

Json Points(const std::vector<Eigen::Vector3d>& points) {
  Json out = Json::array();
  for (const Eigen::Vector3d& p : points) out.push_back(Point(p));
  return out;
}

std::string Dump(const Json& json, int indent) {
  return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

// Rounds to 1/per_unit. Dividing by the integer count (rather than multiplying by the quantum)
// gives the double nearest to the decimal, which nlohmann prints in its shortest form; -0
// becomes 0 and NaN stays NaN (printed as null).
double RoundTo(double value, double per_unit) {
  if (!std::isfinite(value)) return value;
  const double rounded = std::round(value * per_unit) / per_unit;
  return rounded == 0.0 ? 0.0 : rounded;
}

nlohmann::ordered_json RoundedOrNull(double value, double per_unit) {
  return std::isfinite(value) ? nlohmann::ordered_json(RoundTo(value, per_unit)) : nlohmann::ordered_json();
}

std::string FixedText(double value, int digits) {
  if (!std::isfinite(value)) return "—";
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << value;
  return os.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  WriteAtomically(path, std::filesystem::path(path).extension().string(), [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    CF_THROW_UNLESS(out.good(), path, ": cannot open for writing");
    out << text;
    out.close();
    CF_THROW_UNLESS(out.good(), path, ": write failed");
  });
}

std::string ReadScript(const std::string& path, const char* package) {
  std::ifstream in(path, std::ios::binary);
  CF_THROW_UNLESS(in.good(), path, ": cannot read this JavaScript file for report.html (install the Debian package ",
                  package, ")");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

namespace {

// ---- Table cells (shared by the terminal and HTML tables) ----

std::string Format(const char* format, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, a);
  return buffer;
}

std::string Format(const char* format, double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

const char* const kDash = "\u2014";

std::string DetectedCell(int detected, int total) {
  const std::string count = std::to_string(detected) + "/" + std::to_string(total);
  if (total <= 0) return count + " (" + kDash + ")";
  return count + " (" + Format("%.0f%%", 100.0 * detected / total) + ")";
}

std::string CentimetreCell(double metres) {
  return std::isfinite(metres) ? Format("%.2f", 100.0 * metres) : kDash;
}

struct TableCells {
  std::vector<std::string> header;
  std::vector<bool> paper_column;  // per column: the paper's figure (shaded in HTML)
  std::vector<std::vector<std::string>> rows;
};

TableCells MakeTableCells(const ValidationResults& results) {
  TableCells cells;
  cells.header = {"Row",          "Detected",       "Recall",        "Precision",         "Spurious",
                  "\u03b5 [cm]",  "\u03c3 [cm]",    "Top-1",         "\u03b5 top [cm]",   "Delay [ms]",
                  "ECE",          "False/s",        "Paper detected", "Paper \u03b5 [cm]", "Paper \u03c3 [cm]"};
  cells.paper_column.assign(cells.header.size(), false);
  for (std::size_t c = cells.header.size() - 3; c < cells.header.size(); ++c) cells.paper_column[c] = true;
  for (const RowResult& row : results.rows) {
    std::vector<std::string> line;
    line.push_back(row.name);
    line.push_back(DetectedCell(row.detected, row.total));
    line.push_back(Format("%.2f", row.recall));
    line.push_back(Format("%.2f", row.precision));
    line.push_back(Format("%.1f", row.spurious_per_touch));
    const bool any = row.detected > 0;
    line.push_back(any && std::isfinite(row.error_mean_m) && std::isfinite(row.error_sd_m)
                       ? Format("%.2f \u00b1 %.2f", 100.0 * row.error_mean_m, 100.0 * row.error_sd_m)
                       : kDash);
    line.push_back(any ? CentimetreCell(row.sigma_mean_m) : kDash);
    line.push_back(Format("%.0f%%", 100.0 * row.top1_hit));
    line.push_back(row.top1_hit > 0 || row.top1_error_m > 0 ? CentimetreCell(row.top1_error_m) : kDash);
    line.push_back(row.delayed > 0 ? Format("%.0f", 1000.0 * row.delay_median_s) : kDash);
    line.push_back(Format("%.2f", row.calibration_error));
    line.push_back(std::isfinite(row.false_per_s) ? Format("%.3f", row.false_per_s) : kDash);
    if (row.paper) {
      line.push_back(DetectedCell(row.paper->detected, row.paper->total));
      line.push_back(CentimetreCell(row.paper->error_m));
      line.push_back(CentimetreCell(row.paper->sigma_m));
    } else {
      line.insert(line.end(), 3, kDash);
    }
    cells.rows.push_back(std::move(line));
  }
  return cells;
}

std::string SeedList(const std::vector<int>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size(); ++i) out += (i > 0 ? ", " : "") + std::to_string(seeds[i]);
  return out.empty() ? kDash : out;
}

std::string Summary(const ValidationResults& results) {
  const std::size_t touches = results.touches.size();
  return "Scenario " + results.scenario + ", seeds " + SeedList(results.seeds) + ": " + std::to_string(touches) +
         (touches == 1 ? " touch, " : " touches, ") + std::to_string(results.dropped) + " dropped, " +
         std::to_string(results.two_region_touches) + " with two or more contact regions";
}

}  // namespace

// A script's text must not end the <script> element early: "</script" (any case) becomes
// "<\/script", which means the same inside JavaScript strings and regular expressions.
std::string EscapeScript(const std::string& code) {
  std::string lower = code;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  std::string out;
  out.reserve(code.size());
  std::size_t from = 0;
  for (std::size_t at = lower.find("</script"); at != std::string::npos; at = lower.find("</script", at + 1)) {
    out.append(code, from, at - from);
    out += "<\\/";
    from = at + 2;
  }
  out.append(code, from, std::string::npos);
  return out;
}

// JSON inside <script type="application/json">: '<', '>' and '&' can only occur in strings,
// where their \u escapes mean the same, so no "</script" or "<!--" can appear.
std::string EscapeJsonForHtml(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

int ClassIndex(ViewVoxel::Class cls) {
  switch (cls) {
    case ViewVoxel::Class::kDiscarded: return 0;
    case ViewVoxel::Class::kAboveThreshold: return 1;
    case ViewVoxel::Class::kContact: return 2;
  }
  return 0;
}

// A pose as its 3 × 4 matrix, row by row (rotation | translation).
Json Pose(const Eigen::Isometry3d& X) {
  Json out = Json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out.push_back(RoundTo(X.matrix()(r, c), kPerUnit));
  return out;
}

const char* RoleName(ViewBody::Role role) {
  switch (role) {
    case ViewBody::Role::kHandLink: return "hand";
    case ViewBody::Role::kObject: return "object";
    case ViewBody::Role::kBelievedObject: return "believed";
  }
  return "hand";
}

// A body's shapes; each mesh once in `meshes` ({"vertices": [x, y, z, …], "triangles": [i, j,
// k, …]}), named by its order of appearance.
Json BodyJson(const ViewBody& body, Json* meshes, std::vector<const scene::TriangleMesh*>* seen) {
  Json shapes = Json::array();
  for (const scene::PlacedGeometry& placed : body.shapes) {
    const scene::Geometry& g = placed.geometry;
    Json shape;
    shape["kind"] = g.KindName();
    shape["pose"] = Pose(placed.X_BS);
    switch (g.kind) {
      case scene::Geometry::Kind::kBox: shape["size"] = Point(g.size); break;
      case scene::Geometry::Kind::kCylinder: shape["radius"] = RoundTo(g.radius, kPerMetre); shape["length"] = RoundTo(g.length, kPerMetre); break;
      case scene::Geometry::Kind::kSphere: shape["radius"] = RoundTo(g.radius, kPerMetre); break;
      case scene::Geometry::Kind::kMesh: {
        if (!g.mesh) continue;
        auto it = std::find(seen->begin(), seen->end(), g.mesh.get());
        if (it == seen->end()) {
          Json vertices = Json::array(), triangles = Json::array();
          for (const Eigen::Vector3d& v : g.mesh->vertices)
            for (int k = 0; k < 3; ++k) vertices.push_back(RoundTo(v[k], kPerMetre));
          for (const Eigen::Vector3i& t : g.mesh->triangles)
            for (int k = 0; k < 3; ++k) triangles.push_back(t[k]);
          (*meshes)["m" + std::to_string(seen->size())] = Json::object({{"vertices", std::move(vertices)}, {"triangles", std::move(triangles)}});
          seen->push_back(g.mesh.get());
          it = seen->end() - 1;
        }
        shape["mesh"] = "m" + std::to_string(it - seen->begin());
        break;
      }
    }
    shapes.push_back(std::move(shape));
  }
  return Json::object({{"name", body.name}, {"role", RoleName(body.role)}, {"pose", Pose(body.X_W)}, {"shapes", std::move(shapes)}});
}

// views: [{"touch", "row", "voxel_size", "voxels": [[x, y, z, class, likelihood]], "contacts",
// "ground_truth", "bodies"}], class 0 discarded, 1 above threshold, 2 contact; the bodies'
// meshes in `meshes`.
Json ViewsJson(const ValidationResults& results, Json* meshes) {
  std::vector<const scene::TriangleMesh*> seen;
  Json views = Json::array();
  for (std::size_t i = 0; i < results.views.size(); ++i) {
    const TouchView& view = results.views[i];
    CF_THROW_UNLESS(view.touch >= 0 && static_cast<std::size_t>(view.touch) < results.touches.size(), "views[", i,
                    "].touch: got ", view.touch, ", expected an index into the ", results.touches.size(), " touches");
    CF_THROW_UNLESS(view.voxel_size > 0, "views[", i, "].voxel_size: got ", view.voxel_size, ", expected > 0");
    Json voxels = Json::array();
    for (const ViewVoxel& voxel : view.voxels) {
      voxels.push_back(Json::array({RoundTo(voxel.p_W.x(), kPerMetre), RoundTo(voxel.p_W.y(), kPerMetre),
                                    RoundTo(voxel.p_W.z(), kPerMetre), ClassIndex(voxel.cls),
                                    RoundTo(voxel.likelihood, kPerLikelihood)}));
    }
    Json out;
    out["touch"] = view.touch;
    out["row"] = view.row;
    out["voxel_size"] = RoundTo(view.voxel_size, kPerMetre);
    out["voxels"] = std::move(voxels);
    out["contacts"] = Points(view.contacts_W);
    out["ground_truth"] = Points(view.ground_truth_W);
    Json bodies = Json::array();
    for (const ViewBody& body : view.bodies) bodies.push_back(BodyJson(body, meshes, &seen));
    out["bodies"] = std::move(bodies);
    views.push_back(std::move(out));
  }
  return views;
}

std::string TableHtml(const ValidationResults& results) {
  const TableCells cells = MakeTableCells(results);
  std::ostringstream html;
  html << "<table id=\"results-table\">\n<thead><tr>";
  for (std::size_t c = 0; c < cells.header.size(); ++c) {
    html << "<th" << (cells.paper_column[c] ? " class=\"paper\"" : "") << ">" << EscapeHtml(cells.header[c])
         << "</th>";
  }
  html << "</tr></thead>\n<tbody>\n";
  for (const std::vector<std::string>& row : cells.rows) {
    html << "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const char* cls = c == 0 ? " class=\"name\"" : cells.paper_column[c] ? " class=\"paper\"" : "";
      html << "<td" << cls << ">" << EscapeHtml(row[c]) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</tbody>\n</table>\n";
  return html.str();
}

}  // namespace

// Terminal columns: UTF-8 code points (all characters used here are one column wide).
std::size_t DisplayWidth(const std::string& text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}


Json ResultsJson(const ValidationResults& results) {
  Json json;
  json["scenario"] = results.scenario;
  json["seeds"] = results.seeds;
  auto row_json = [](const RowResult& row, bool with_paper) {
    Json out;
    out["name"] = row.name;
    out["detected"] = row.detected;
    out["total"] = row.total;
    out["error_mean_m"] = RoundTo(row.error_mean_m, kPerMetre);
    out["error_sd_m"] = RoundTo(row.error_sd_m, kPerMetre);
    out["sigma_mean_m"] = RoundTo(row.sigma_mean_m, kPerMetre);
    out["recall"] = RoundTo(row.recall, kPerLikelihood);
    out["precision"] = RoundTo(row.precision, kPerLikelihood);
    out["spurious_per_touch"] = RoundTo(row.spurious_per_touch, kPerLikelihood);
    out["top1_hit"] = RoundTo(row.top1_hit, kPerLikelihood);
    out["top1_error_m"] = RoundTo(row.top1_error_m, kPerMetre);
    out["delay_median_s"] = RoundTo(row.delay_median_s, kPerSecond);
    out["calibration_error"] = RoundTo(row.calibration_error, kPerLikelihood);
    out["false_per_s"] = RoundTo(row.false_per_s, kPerRate);
    Json bins = Json::array();
    for (const ReliabilityBin& b : row.reliability)
      bins.push_back(Json::object({{"count", b.count},
                                   {"mean_confidence", RoundTo(b.mean_confidence, kPerLikelihood)},
                                   {"matched_share", RoundTo(b.matched_share, kPerLikelihood)}}));
    out["reliability"] = std::move(bins);
    if (with_paper && row.paper) {
      out["paper"] = Json::object({{"detected", row.paper->detected},
                      {"total", row.paper->total},
                      {"error_m", RoundTo(row.paper->error_m, kPerMetre)},
                      {"sigma_m", RoundTo(row.paper->sigma_m, kPerMetre)}});
    }
    return out;
  };
  Json rows = Json::array();
  for (const RowResult& row : results.rows) rows.push_back(row_json(row, true));
  json["rows"] = std::move(rows);
  // Each seed's own rows, so the medians above can be checked (and the spread seen).
  Json per_seed = Json::array();
  for (std::size_t k = 0; k < results.seed_rows.size(); ++k) {
    Json seed_rows = Json::array();
    for (const RowResult& row : results.seed_rows[k]) seed_rows.push_back(row_json(row, false));
    per_seed.push_back(Json::object({{"seed", k < results.seeds.size() ? Json(results.seeds[k]) : Json()},
                                     {"rows", std::move(seed_rows)}}));
  }
  json["seed_rows"] = std::move(per_seed);
  Json touches = Json::array();
  for (std::size_t i = 0; i < results.touches.size(); ++i) {
    const TouchResult& touch = results.touches[i];
    CF_THROW_UNLESS(touch.rows.size() == results.rows.size() || (touch.dropped && touch.rows.empty()), "touches[", i,
                    "] (", touch.object, ", direction ", touch.direction, "): got ", touch.rows.size(),
                    " row results, expected ", results.rows.size(), " (one per row; none if dropped)");
    Json out;
    out["object"] = touch.object;
    out["direction"] = touch.direction;
    out["approach"] = Point(touch.approach_W, kPerUnit);
    out["dropped"] = touch.dropped;
    out["drop_reason"] = touch.drop_reason;
    out["ground_truth"] = Points(touch.ground_truth_W);
    out["stop_time_s"] = RoundTo(touch.stop_time_s, kPerSecond);
    Json touch_rows = Json::array();
    for (std::size_t r = 0; r < touch.rows.size(); ++r) {
      const TouchRowResult& result = touch.rows[r];
      Json contacts = Json::array();
      for (const ReportedContact& c : result.contacts)
        contacts.push_back(Json::object({{"centroid", Point(c.centroid_W)},
                                         {"sigma_m", RoundTo(c.sigma_m, kPerMetre)},
                                         {"total_likelihood", RoundTo(c.total_likelihood, kPerLikelihood)},
                                         {"peak_likelihood", RoundTo(c.peak_likelihood, kPerLikelihood)},
                                         {"confidence", RoundTo(c.confidence, kPerLikelihood)},
                                         {"sources", c.sources},
                                         {"link", c.link}}));
      Json match = Json::array();
      for (const auto& [region, contact] : result.match) match.push_back(Json::array({region, contact}));
      touch_rows.push_back(Json::object({{"name", results.rows[r].name},
                            {"measured", result.measured},
                            {"detected", result.detected},
                            {"error_m", RoundTo(result.error_m, kPerMetre)},
                            {"sigma_m", RoundTo(result.sigma_m, kPerMetre)},
                            {"strongest", result.strongest},
                            {"strongest_distance_m", result.strongest >= 0 && std::isfinite(result.strongest_distance_m)
                                                         ? Json(RoundTo(result.strongest_distance_m, kPerMetre))
                                                         : Json()},
                            {"delay_s", result.delay_s ? Json(RoundTo(*result.delay_s, kPerSecond)) : Json()},
                            {"contacts", std::move(contacts)},
                            {"match", std::move(match)}}));
    }
    out["rows"] = std::move(touch_rows);
    touches.push_back(std::move(out));
  }
  json["touches"] = std::move(touches);
  json["dropped"] = results.dropped;
  json["two_region_touches"] = results.two_region_touches;
  return json;
}

void WriteResultsJson(const ValidationResults& results, const std::string& path) {
  WriteFile(path, Dump(ResultsJson(results), 2) + "\n");
}

void WriteTimingJson(const ValidationTiming& timing, const std::string& path) {
  Json json;
  json["total_s"] = RoundTo(timing.total_s, kPerTimingSecond);
  json["simulation_s"] = RoundTo(timing.simulation_s, kPerTimingSecond);
  json["fusion_s"] = RoundTo(timing.fusion_s, kPerTimingSecond);
  json["jobs"] = timing.jobs;
  WriteFile(path, Dump(json, 2) + "\n");
}

std::string TableText(const ValidationResults& results) {
  const TableCells cells = MakeTableCells(results);
  std::vector<std::size_t> widths(cells.header.size(), 0);
  auto measure = [&widths](const std::vector<std::string>& line) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], DisplayWidth(line[c]));
  };
  measure(cells.header);
  for (const auto& line : cells.rows) measure(line);
  // Names left-aligned, figures right-aligned, two spaces between columns.
  auto print = [&widths](const std::vector<std::string>& line) {
    std::string out;
    for (std::size_t c = 0; c < line.size(); ++c) {
      const std::string pad(widths[c] - DisplayWidth(line[c]), ' ');
      if (c > 0) out += "  ";
      out += c == 0 ? line[c] + pad : pad + line[c];
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };
  std::size_t total_width = 0;
  for (std::size_t w : widths) total_width += w;
  total_width += 2 * (widths.size() - 1);
  std::string text = Summary(results) + "\n";
  text += print(cells.header);
  text += std::string(total_width, '-') + "\n";
  for (const auto& line : cells.rows) text += print(line);
  return text;
}

void WriteReportHtml(const ValidationResults& results, const std::string& path, const ReportScripts& scripts) {
  const std::string three_js = ReadScript(scripts.three_js, "libjs-three");
  const std::string chart_js = ReadScript(scripts.chart_js, "libjs-chart.js");
  Json data = ResultsJson(results);
  Json meshes = Json::object();
  data["views"] = ViewsJson(results, &meshes);
  data["meshes"] = std::move(meshes);

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>contactfusion validation: " << EscapeHtml(results.scenario) << "</title>\n"
       << "<style>\n" << kReportCss << "</style>\n</head>\n<body>\n"
       << "<h1>contactfusion validation: " << EscapeHtml(results.scenario) << "</h1>\n"
       << "<p class=\"summary\">" << EscapeHtml(Summary(results)) << "</p>\n"
       << TableHtml(results)
       << "<div class=\"panels\">\n"
       << "<section id=\"chart-panel\">\n<h2>Per-touch error \u03b5 and spread \u03c3 (cf. the paper's Fig. 7)</h2>\n"
       << "<div class=\"chart-box\"><canvas id=\"touch-chart\"></canvas></div>\n"
       << "<p id=\"chart-status\" class=\"status\">Chart not drawn (the page's script did not run)</p>\n"
       << "</section>\n"
       << "<section id=\"view-panel\">\n<h2>Hypothesis space at the measuring cycle (cf. the paper's Fig. 3)</h2>\n"
       << "<div class=\"view-controls\"><label>View <select id=\"view-select\"></select></label>\n"
       << "<label><input type=\"checkbox\" id=\"show-discarded\" checked> discarded voxels</label></div>\n"
       << "<div id=\"view-box\"><p id=\"webgl-status\" class=\"status\">3D view not drawn "
       << "(the page's script did not run)</p></div>\n"
       << "<div class=\"legend\">"
       << "<span><i style=\"background:#000000\"></i>discarded</span>"
       << "<span><i style=\"background:#00c000\"></i>above threshold</span>"
       << "<span><i style=\"background:#e00000\"></i>contact voxel</span>"
       << "<span><i style=\"background:#900000;border-radius:6px\"></i>condensed contact</span>"
       << "<span><i style=\"background:#0050ff;border-radius:6px\"></i>ground truth</span>"
       << "<span><i style=\"background:#7a8a9a\"></i>hand (as believed)</span>"
       << "<span><i style=\"background:#c89a50\"></i>object (true pose)</span>"
       << "<span><i style=\"border:1px solid #404040\"></i>object (mirror's belief)</span>"
       << "</div>\n</section>\n"
       << "<section id=\"reliability-panel\">\n<h2>Calibration of the contacts' confidence (reliability diagram)</h2>\n"
       << "<div class=\"chart-box\"><canvas id=\"reliability-chart\"></canvas></div>\n"
       << "<p id=\"reliability-status\" class=\"status\">Chart not drawn (the page's script did not run)</p>\n"
       << "</section>\n"
       << "</div>\n"
       << "<script type=\"application/json\" id=\"report-data\">" << EscapeJsonForHtml(Dump(data, -1))
       << "</script>\n"
       << "<script>\n" << EscapeScript(three_js) << "\n</script>\n"
       << "<script>\n" << EscapeScript(chart_js) << "\n</script>\n"
       << "<script>" << EscapeScript(std::string("\n") + kView3dJs) << "</script>\n"
       << "<script>" << EscapeScript(std::string("\n") + kReportJs) << "</script>\n"
       << "</body>\n</html>\n";
  WriteFile(path, html.str());
}

}  // namespace contactfusion::predictor
