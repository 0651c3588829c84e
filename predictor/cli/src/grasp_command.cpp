#include "contactfusion/cli/grasp_command.hpp"

#include <filesystem>
#include <ostream>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/cli/progress_bar.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/grasp_experiment.hpp"

namespace contactfusion::predictor {

int RunGrasp(const GraspCommandOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const ValidateOptions& o = options.common;
    const std::string path = o.scenario.empty() ? DataFile("config/scenarios/grasp_bottle.yaml") : o.scenario;
    const GraspScenarioConfig scenario = LoadGraspScenario(path);
    CF_THROW_UNLESS(o.jobs >= 1 && o.jobs <= 64, "--jobs: expected 1..64, got ", o.jobs);
    CF_THROW_UNLESS(options.trials < 0 || (options.trials >= 1 && options.trials <= scenario.max_trials),
                    "--trials: expected 1..", scenario.max_trials, " (the scenario's max_trials), got ", options.trials);
    GraspOptions run;
    run.seeds = ParseSeeds(o, scenario.max_seeds);
    run.trials = options.trials;
    run.jobs = o.jobs;
    ProgressBar bar(&err, o.progress);
    run.progress = bar.Callback();
    const std::string dir = o.report.empty() ? "grasp-report" : o.report;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    CF_THROW_UNLESS(!ec, "--report ", dir, ": cannot create this folder (", ec.message(), ")");
    GraspTiming timing;
    const GraspResults results = RunGraspExperiment(scenario, run, &timing);
    bar.Finish();
    WriteGraspResultsJson(results, dir + "/results.json");
    WriteGraspTimingJson(timing, dir + "/timing.json");
    WriteGraspReportHtml(results, dir + "/report.html");
    out << GraspTableText(results) << timing.total_s << " s with " << timing.jobs << " jobs\nwritten: " << dir << "/results.json, "
        << dir << "/timing.json, " << dir << "/report.html\n";
    return 0;
  } catch (const LoadError& e) {
    err << "\ncontactfusion grasp: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace contactfusion::predictor
