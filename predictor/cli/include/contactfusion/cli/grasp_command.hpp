#pragma once
/// @file
/// `contactfusion grasp`: the grasping experiment (config/scenarios/grasp_bottle.yaml): each
/// controller grasps the same trials; prints the table and writes results.json, timing.json and
/// report.html.

#include <iosfwd>
#include <string>

#include "contactfusion/cli/validate_command.hpp"

namespace contactfusion::predictor {

struct GraspCommandOptions {
  ValidateOptions common;  ///< --scenario, --seed/--seeds, --jobs, --report (default grasp-report)
  int trials{-1};          ///< --trials: per seed (< 0: the scenario's)
};

/// @return 0; 2 for a bad scenario or option (the message names the file and key).
int RunGrasp(const GraspCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
