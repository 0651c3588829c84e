#include "contactfusion/cli/surprise_command.hpp"

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <set>
#include <sstream>
#include <vector>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/cli/progress_bar.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/surprise_experiment.hpp"

namespace contactfusion::predictor {

void KeepCases(const std::string& names, const std::string& path, SurpriseScenarioConfig* scenario) {
  if (names.empty()) return;
  std::set<std::string> wanted;
  std::stringstream list(names);
  for (std::string name; std::getline(list, name, ',');)
    if (!name.empty()) wanted.insert(name);
  std::string known;
  for (const SurpriseCaseConfig& c : scenario->cases) known += (known.empty() ? "" : ", ") + c.name;
  for (const std::string& name : wanted) {
    const bool found = std::any_of(scenario->cases.begin(), scenario->cases.end(), [&](const auto& c) { return c.name == name; });
    CF_THROW_UNLESS(found, "--cases: no case '", name, "' in ", path, " (its cases: ", known, ")");
  }
  CF_THROW_UNLESS(!wanted.empty(), "--cases: expected case names separated by commas (", path, " has: ", known, ")");
  std::vector<SurpriseCaseConfig> kept;
  for (const SurpriseCaseConfig& c : scenario->cases)
    if (wanted.count(c.name)) kept.push_back(c);
  scenario->cases = kept;
}

int RunSurprise(const SurpriseCommandOptions& command, std::ostream& out, std::ostream& err) {
  const ValidateOptions& options = command.common;
  try {
    const std::string path = options.scenario.empty() ? DataFile("config/scenarios/surprise.yaml") : options.scenario;
    SurpriseScenarioConfig scenario = LoadSurpriseScenario(path);
    KeepCases(command.cases, path, &scenario);
    CF_THROW_UNLESS(options.jobs >= 1 && options.jobs <= 64, "--jobs: expected 1..64, got ", options.jobs);
    SurpriseOptions run;
    run.seeds = ParseSeeds(options, scenario.max_seeds);
    run.jobs = options.jobs;
    ProgressBar bar(&err, options.progress);
    run.progress = bar.Callback();
    const std::string dir = options.report.empty() ? "surprise-report" : options.report;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    CF_THROW_UNLESS(!ec, "--report ", dir, ": cannot create this folder (", ec.message(), ")");
    const SurpriseResults results = RunSurpriseExperiment(scenario, run);
    bar.Finish();
    WriteSurpriseResultsJson(results, dir + "/results.json");
    WriteSurpriseReportHtml(results, dir + "/report.html");
    out << SurpriseTableText(results) << results.total_s << " s with " << results.jobs << " jobs\nwritten: " << dir
        << "/results.json, " << dir << "/report.html\n";
    return 0;
  } catch (const LoadError& e) {
    err << "\ncontactfusion surprise: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace contactfusion::predictor
