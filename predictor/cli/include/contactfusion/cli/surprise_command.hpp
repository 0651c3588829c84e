#pragma once
/// @file
/// `contactfusion surprise`: the surprise and refinement experiment on a scenario of cases
/// (config/scenarios/surprise.yaml); prints its tables and writes results.json and report.html.

#include <iosfwd>

#include "contactfusion/cli/validate_command.hpp"

namespace contactfusion::predictor {

/// The validation's options (--scenario, --seed/--seeds, --jobs, --report; default report
/// folder surprise-report); fit_confidence is not used.
/// @return 0; 2 for a bad scenario or option (the message names the file and key).
int RunSurprise(const ValidateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
