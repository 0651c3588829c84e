#pragma once
/// @file
/// `contactfusion fuse`: offline fusion of recorded hypothesis batches (JSON Lines) into
/// one JSON document of cycles with their condensed contacts.

#include <iosfwd>
#include <string>
#include <vector>

namespace contactfusion::predictor {

struct FuseOptions {
  std::string input;                   ///< JSON Lines path, or "-" for standard input
  std::string config;                  ///< YAML path; empty: built-in defaults
  std::vector<std::string> overrides;  ///< "dotted.key=value", applied after the file
  std::string output;                  ///< JSON path; empty: standard output
  bool voxels{false};                  ///< also list each cycle's voxels
  std::string octomap;                 ///< write the final space as .bt or .ot
  std::string ply;                     ///< write the final space as PLY
  bool flush{false};                   ///< emit a partial cycle at end of input
  bool strict{false};                  ///< an invalid hypothesis or batch is fatal
};

/// Runs the command. Reads `stdin_stream` when options.input is "-". Writes the document
/// to `out` (or the output file, atomically) and messages to `err`.
/// @return 0 on success; 2 for bad input (malformed record, bad config, strict
///         rejection) with nothing written; 1 when an output cannot be written; 3 when
///         every record was rejected (e.g. batches of sources nobody plugged): the output
///         is written, but nothing was fused.
int RunFuse(const FuseOptions& options, std::istream& stdin_stream, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
