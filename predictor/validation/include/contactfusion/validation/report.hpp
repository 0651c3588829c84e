#pragma once
/// @file
/// Writers of the validation experiment's outputs (predictor/validation/README.md "Outputs"):
/// results.json (deterministic: the same results give a byte-identical file), timing.json,
/// the terminal table and report.html (table, per-touch ε/σ chart like the paper's Fig. 7 and
/// a 3D view of the voxels coloured as its Fig. 3), which opens offline.

#include <nlohmann/json.hpp>

#include <string>

#include "contactfusion/validation/results.hpp"

namespace contactfusion::predictor {

/// results.json's content, keys in this order:
/// `"scenario"`, `"seeds"`,
/// `"rows": [{"name", "detected", "total", "error_mean_m", "error_sd_m", "sigma_mean_m",
/// "false_per_s", "paper": {"detected", "total", "error_m", "sigma_m"}}]` ("paper" only for
/// rows that have the paper's figures),
/// `"touches": [{"object", "direction", "approach", "dropped", "drop_reason", "ground_truth":
/// [[x, y, z], …], "stop_time_s", "rows": [{"name", "detected", "error_m", "sigma_m",
/// "contacts"}]}]` (positions and the approach in frame W), `"dropped"`, `"two_region_touches"`.
/// Lengths (m) and times (s) are rounded to 1e-6, the approach direction to 1e-6 and rates
/// (1/s) to 1e-4, so float noise below that cannot change the file; NaN becomes null. The
/// views are not in it (they go into report.html only). Cost: linear in rows × touches.
/// @throws contactfusion::LoadError if a touch has a different number of row results than
/// `results.rows`.
nlohmann::ordered_json ResultsJson(const ValidationResults& results);

/// Writes ResultsJson(results) to `path` (2-space indent, trailing newline).
/// @throws contactfusion::LoadError naming `path` if it cannot be written.
void WriteResultsJson(const ValidationResults& results, const std::string& path);

/// Writes `{"total_s", "simulation_s", "fusion_s", "jobs"}` to `path` (seconds rounded to 1e-3).
/// @throws contactfusion::LoadError naming `path` if it cannot be written.
void WriteTimingJson(const ValidationTiming& timing, const std::string& path);

/// The table for the terminal, one line per row with aligned columns: name, detected n/N (%),
/// ε mean ± sd (cm), σ mean (cm), false contacts/s, then the paper's detected, ε and σ for
/// rows that have them ("—" otherwise). UTF-8; ends with a newline.
std::string TableText(const ValidationResults& results);

/// `value` rounded to 1 / per_unit (the results files' rule: float noise below it cannot
/// change a file); -0 becomes 0, NaN and infinities are kept.
double RoundTo(double value, double per_unit);
/// RoundTo(value, per_unit) as JSON; null where `value` is not finite (a row that measured nothing).
nlohmann::ordered_json RoundedOrNull(double value, double per_unit);
/// `value` with `digits` decimals for a table, "—" when it is not finite.
std::string FixedText(double value, int digits);

/// Writes `text` to `path` atomically (a temporary file in its folder, then renamed).
/// @throws contactfusion::LoadError naming `path` if it cannot be written.
void WriteFile(const std::string& path, const std::string& text);
/// The text of a JavaScript file a report inlines. @throws LoadError naming it and `package`.
std::string ReadScript(const std::string& path, const char* package);
/// JavaScript made safe inside a <script> element ("</script" cannot end it early).
std::string EscapeScript(const std::string& code);
/// JSON made safe inside <script type="application/json"> (<, >, & as \u escapes).
std::string EscapeJsonForHtml(const std::string& json);

/// Terminal columns of UTF-8 text (every character the tables use is one column wide).
std::size_t DisplayWidth(const std::string& text);
/// `text` with &, <, > and " escaped for HTML.
std::string EscapeHtml(const std::string& text);

/// Where WriteReportHtml finds the JavaScript it inlines (Debian's packages by default).
struct ReportScripts {
  std::string three_js{"/usr/share/javascript/three/three.min.js"};      ///< libjs-three, r111
  std::string chart_js{"/usr/share/javascript/chart.js/chart.min.js"};  ///< libjs-chart.js, 3.9.1
};

/// Writes report.html to `path`: one self-contained file (three.js and Chart.js inlined, the
/// data as an embedded JSON object `<script type="application/json" id="report-data">`
/// holding ResultsJson(results) plus `"views"`), with the table, a per-touch ε/σ bar chart
/// (status in `#chart-status`) and a WebGL 3D view of `results.views` with a selector
/// (status in `#webgl-status`, which says so when WebGL is unavailable). Deterministic.
/// @throws contactfusion::LoadError naming the missing script and its Debian package, or
/// `path` if it cannot be written.
void WriteReportHtml(const ValidationResults& results, const std::string& path, const ReportScripts& scripts = {});

}  // namespace contactfusion::predictor
