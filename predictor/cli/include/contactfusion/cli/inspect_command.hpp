#pragma once
/// @file
/// `contactfusion inspect`: what a URDF or robot config loads to, as JSON.

#include <iosfwd>
#include <string>
#include <vector>

namespace contactfusion::predictor {

struct InspectOptions {
  std::string robot;                        ///< URDF or robot config YAML
  std::string joints;                       ///< "name=value,name=value" (rad or m)
  std::vector<std::string> package_paths;   ///< extra package folders
  std::vector<std::string> allowed_paths;   ///< extra folders meshes may come from
};

/// Prints links, joints, meshes and link world poses at the configuration.
/// @return 0, or 2 with the message on `err` for bad input (file, URDF, joints).
int RunInspect(const InspectOptions& options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
