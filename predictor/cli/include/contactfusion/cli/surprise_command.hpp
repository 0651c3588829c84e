#pragma once
/// @file
/// `contactfusion surprise`: the surprise and refinement experiment on a scenario of cases
/// (config/scenarios/surprise.yaml); prints its tables and writes results.json and report.html.

#include <iosfwd>
#include <string>

#include "contactfusion/cli/validate_command.hpp"
#include "contactfusion/validation/surprise_experiment.hpp"

namespace contactfusion::predictor {

struct SurpriseCommandOptions {
  /// --scenario, --seed/--seeds, --jobs, --report (default surprise-report); fit_confidence is not used.
  ValidateOptions common;
  std::string cases;  ///< --cases: comma-separated case names to run (empty: every case of the scenario)
};

/// The scenario's cases named in `names` (comma-separated, in the scenario's order; empty:
/// all). @throws LoadError naming --cases, the file and its cases for a name it does not have.
void KeepCases(const std::string& names, const std::string& path, SurpriseScenarioConfig* scenario);

/// @return 0; 2 for a bad scenario or option (the message names the file and key).
int RunSurprise(const SurpriseCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
