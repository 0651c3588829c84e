#pragma once
/// @file
/// A problem found by a config struct's Validate(): the loader adds file and line.

#include <sstream>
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

/// A number as a problem's `got` (shortest stream form: 0.5, 1e+400 is inf, nan).
inline std::string ValueText(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

}  // namespace contactfusion
