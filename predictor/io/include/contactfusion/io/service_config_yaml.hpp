#pragma once
/// @file
/// The prediction service's configuration file (config/service.yaml): the service's own keys
/// and the paths of the robot, objects, generator and fusion configs it names, all loaded
/// into a ServiceSetup. Relative paths resolve against the file's folder.

#include <optional>
#include <string>
#include <vector>

#include "contactfusion/generators/generators_config.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "contactfusion/scene/robot_config.hpp"

namespace contactfusion::predictor {

/// What replaces parts of the file (the validation's rows use it).
struct ServiceOverrides {
  std::optional<scene::Robot> robot;  ///< e.g. a model with a real robot's calibration errors
  std::optional<ServiceConfig> config;  ///< instead of the file's keys (paths still resolve against it)
  std::optional<generators::GeneratorsConfig> generators;
  std::optional<std::vector<scene::SceneObject>> objects;  ///< the mirror's objects instead of the file's list
};

/// Loads `path` and everything it names. @throws LoadError naming the file, line and key.
ServiceSetup LoadServiceSetup(const std::string& path, ServiceOverrides overrides = {});

}  // namespace contactfusion::predictor
