#include "contactfusion/cli/validate_command.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <ostream>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/cli/progress_bar.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/report.hpp"
#include "contactfusion/common/output_file.hpp"
#include "contactfusion/validation/confidence_fit.hpp"
#include "contactfusion/validation/touch_metrics.hpp"
#include "contactfusion/io/confidence_config_yaml.hpp"
#include "contactfusion/validation/runner.hpp"

namespace contactfusion::predictor {

std::vector<int> ParseSeeds(const ValidateOptions& o, int max_seeds) {
  if (o.seeds.empty()) return {o.seed};
  // Each side whole digits and in range: "1-2x" or "1e3" is an error, not 1-2 or 1.
  auto number = [](std::string_view t, int* v) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), *v);
    return !t.empty() && t.front() != '-' && r.ec == std::errc() && r.ptr == t.data() + t.size();
  };
  const std::string_view text(o.seeds);
  const auto dash = text.find('-');
  int a = 0, b = 0;
  const bool ok = number(text.substr(0, dash), &a) && (dash == std::string_view::npos ? (b = a, true) : number(text.substr(dash + 1), &b));
  CF_THROW_UNLESS(ok, "--seeds: got '", o.seeds, "', expected A-B of whole numbers 0 to 2147483647 (e.g. 1-5)");
  CF_THROW_UNLESS(a <= b && static_cast<long long>(b) - a < max_seeds, "--seeds: got '", o.seeds,
                  "', expected A-B with A <= B (at most ", max_seeds, " seeds: the scenario's max_seeds)");
  std::vector<int> seeds;
  for (long long s = a; s <= b; ++s) seeds.push_back(static_cast<int>(s));  // long long: b may be INT_MAX
  return seeds;
}

namespace {

// The rows compared on the touches both detect (predictor/validation/README.md "Rows"): each row against
// the first fused row ("All"), so a row that detects only easy touches cannot look better.
std::string PairedComparison(const ValidationResults& r) {
  std::size_t base = r.rows.size();
  for (std::size_t i = 0; i < r.rows.size(); ++i)
    if (r.rows[i].name == "All") base = i;
  if (base == r.rows.size()) return "";
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << "\nOn the touches both detect (first seed), ε [cm] of each row vs All:\n";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    if (i == base) continue;
    double a = 0, b = 0;
    int n = 0;
    for (const TouchResult& t : r.touches) {
      if (t.dropped || t.rows.size() != r.rows.size() || !t.rows[i].detected || !t.rows[base].detected) continue;
      a += t.rows[i].error_m;
      b += t.rows[base].error_m;
      ++n;
    }
    os << "  " << std::left << std::setw(30) << r.rows[i].name << std::right << " n = " << std::setw(2) << n;
    if (n > 0) os << "   " << std::setw(5) << 100 * a / n << " vs " << std::setw(5) << 100 * b / n;
    os << "\n";
  }
  return os.str();
}

// With several seeds: each seed's ε per row, so the medians of the table can be checked and
// their spread seen (results.json has every figure under seed_rows).
std::string PerSeedErrors(const ValidationResults& r) {
  if (r.seed_rows.size() < 2) return "";
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << "\nε [cm] per seed (" ;
  for (std::size_t k = 0; k < r.seeds.size(); ++k) os << (k ? " " : "") << r.seeds[k];
  os << "):\n";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    os << "  " << std::left << std::setw(30) << r.rows[i].name << std::right;
    for (const auto& seed : r.seed_rows) {
      os << " " << std::setw(5);
      if (i < seed.size() && seed[i].detected > 0) os << 100 * seed[i].error_mean_m;
      else os << "-";  // nothing detected: no ε
    }
    os << "\n";
  }
  return os.str();
}

// Fits the confidence model on the run's contacts and writes it, saying what it was fitted on
// and how well it is calibrated on those same contacts (the figures' seeds must be others).
void WriteConfidenceFit(const ValidationResults& results, const std::string& scenario, const std::string& file,
                        std::ostream& out) {
  std::vector<ConfidenceSample> samples;
  for (const auto& [features, real] : results.confidence_samples) samples.push_back({features, real});
  ConfidenceConfig model = FitConfidence(samples);
  std::ostringstream on;
  on << std::filesystem::path(scenario).filename().string() << ", seeds";
  for (int s : results.seeds) on << " " << s;
  on << ", every row's measuring cycles: " << samples.size() << " contacts";
  model.fitted_on = on.str();
  std::vector<std::pair<double, bool>> scored;
  int real = 0;
  for (const ConfidenceSample& s : samples) {
    scored.emplace_back(Confidence(model, s.features), s.real);
    real += s.real ? 1 : 0;
  }
  const std::string text = SaveConfidenceConfig(model);
  WriteAtomically(file, ".yaml", [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    CF_THROW_UNLESS(f.good(), file, ": cannot write");
  });
  out << "confidence model: " << samples.size() << " contacts (" << real << " real), calibration error on them "
      << std::setprecision(3) << CalibrationError(ReliabilityDiagram(scored)) << "; written: " << file << "\n";
}

}  // namespace

int RunValidate(const ValidateOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const std::string path = options.scenario.empty() ? DataFile("config/scenarios/builtin.yaml") : options.scenario;
    const ScenarioConfig scenario = LoadScenario(path);
    CF_THROW_UNLESS(options.jobs >= 1 && options.jobs <= 64, "--jobs: expected 1..64, got ", options.jobs);
    ValidationOptions run;
    run.seeds = ParseSeeds(options, scenario.max_seeds);
    run.jobs = options.jobs;
    run.collect_confidence_samples = !options.fit_confidence.empty();
    ProgressBar bar(&err, options.progress);
    run.progress = bar.Callback();
    const std::string dir = options.report.empty() ? "validation-report" : options.report;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    CF_THROW_UNLESS(!ec, "--report ", dir, ": cannot create this folder (", ec.message(), ")");
    ValidationTiming timing;
    const ValidationResults results = RunValidation(scenario, run, &timing);
    bar.Finish();
    WriteResultsJson(results, dir + "/results.json");
    WriteTimingJson(timing, dir + "/timing.json");
    WriteReportHtml(results, dir + "/report.html");
    out << TableText(results) << PerSeedErrors(results) << PairedComparison(results);
    if (!options.fit_confidence.empty()) WriteConfidenceFit(results, path, options.fit_confidence, out);
    out << "touches: " << results.touches.size() << " (" << results.dropped << " dropped, "
        << results.two_region_touches << " with two contact regions); " << timing.total_s << " s with " << timing.jobs
        << " jobs\nwritten: " << dir << "/results.json, " << dir << "/timing.json, " << dir << "/report.html\n";
    return 0;
  } catch (const LoadError& e) {
    err << "\ncontactfusion validate: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace contactfusion::predictor
