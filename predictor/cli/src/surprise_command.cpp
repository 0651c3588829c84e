#include "contactfusion/cli/surprise_command.hpp"

#include <filesystem>
#include <ostream>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/cli/progress_bar.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/surprise_experiment.hpp"

namespace contactfusion::predictor {

int RunSurprise(const ValidateOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const std::string path = options.scenario.empty() ? DataFile("config/scenarios/surprise.yaml") : options.scenario;
    const SurpriseScenarioConfig scenario = LoadSurpriseScenario(path);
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
