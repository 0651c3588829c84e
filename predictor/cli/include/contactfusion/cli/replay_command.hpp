#pragma once
/// @file
/// `contactfusion replay`: the prediction service offline over recorded raw readings
/// (JSON Lines; README "Replay input format"), printing one JSON record per cycle.

#include <iosfwd>
#include <string>

namespace contactfusion::predictor {

struct ReplayOptions {
  std::string input;   ///< readings (JSON Lines), or "-" for standard input
  std::string config;  ///< service YAML; default: config/service.yaml
  std::string output;  ///< default: standard output
  std::string record;  ///< also write the fused batches as `fuse` JSON Lines here
};

/// @return 0; 2 for a malformed reading (`FILE:LINE: field: expected`) or a bad config, with
///         nothing written; readings the service refuses are counted and reported per cycle.
int RunReplay(const ReplayOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
