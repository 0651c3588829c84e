#pragma once
/// @file
/// A problem found by a config struct's Validate(): the loader adds file and line.

#include <string>
#include <vector>

namespace contactfusion {

/// One invalid value: `path` is the dotted key ("integrator.space.voxel_size").
struct ConfigProblem {
  std::string path;
  std::string got;
  std::string expected;
};

using ConfigProblems = std::vector<ConfigProblem>;

}  // namespace contactfusion
