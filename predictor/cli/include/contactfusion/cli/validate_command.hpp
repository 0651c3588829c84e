#pragma once
/// @file
/// `contactfusion validate`: the validation experiment (paper §VI-A, Table I) on a scenario;
/// prints the table with the paper's figures and writes results.json, timing.json and
/// report.html.

#include <iosfwd>
#include <string>
#include <vector>

namespace contactfusion::predictor {

struct ValidateOptions {
  std::string scenario;  ///< default: config/scenarios/builtin.yaml
  int seed{1};
  std::string seeds;     ///< "A-B": every seed from A to B (the table is their median)
  int jobs{2};
  std::string report;    ///< output folder (default: validation-report)
  bool progress{true};  ///< a progress bar on standard error (the command line: only on a terminal)
  /// When set: every row keeps every contact, and the confidence model fitted on the run's
  /// measuring-cycle contacts is written here (use seeds never used for the figures, e.g. 100-102).
  std::string fit_confidence;
};

/// The seeds of `options` (--seeds A-B, else --seed). @throws LoadError for anything but two
/// whole numbers A <= B, at most `max_seeds` seeds (the scenario's max_seeds).
std::vector<int> ParseSeeds(const ValidateOptions& options, int max_seeds = 100);

/// @return 0; 2 for a bad scenario or option (the message names the file and key).
int RunValidate(const ValidateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
