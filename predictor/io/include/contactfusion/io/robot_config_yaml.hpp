#pragma once
/// @file
/// Robot configuration files (config/robots/*.yaml): strict YAML into scene::RobotConfig,
/// then scene::BuildRobot. A bare URDF path is accepted too (one URDF, no sensors).

#include <string>

#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::predictor {

/// Reads `path` strictly. @throws LoadError naming file, line and key.
scene::RobotConfig LoadRobotConfig(const std::string& path);

/// A robot from a robot config YAML or a URDF file (by extension); `package_paths` and
/// `allowed_paths` (folders meshes may also come from) are added to the config's.
/// @throws LoadError.
scene::Robot LoadRobot(const std::string& path, const std::vector<std::string>& package_paths = {},
                       const std::vector<std::string>& allowed_paths = {});

}  // namespace contactfusion::predictor
