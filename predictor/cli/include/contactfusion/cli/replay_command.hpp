#pragma once
/// @file
/// `contactfusion replay`: the prediction service offline over recorded raw readings
/// (JSON Lines; predictor/io/README.md), printing one JSON record per cycle.

#include <iosfwd>
#include <string>

namespace contactfusion::predictor {

struct ReplayOptions {
  std::string input;   ///< readings (JSON Lines), or "-" for standard input
  std::string config;  ///< service YAML; default: config/service.yaml
  std::string output;  ///< default: standard output
  std::string record;  ///< also write the fused batches as `fuse` JSON Lines here
  bool strict{false};  ///< a sensor that never sent a reading is an error (exit 3), not a warning
};

/// Cycles are written as they complete (a pipe sees them at once).
/// @return 0; 2 for a malformed reading (`FILE:LINE: field: expected`, the document left
///         unterminated) or a bad config (nothing written); 3 when the service refused a
///         reading (each reason named once on `err`, all counted under "refused"), or with
///         `strict` when a sensor never sent; 1 when the output cannot be written.
int RunReplay(const ReplayOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
