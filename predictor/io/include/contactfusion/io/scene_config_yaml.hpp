#pragma once
/// @file
/// Object lists (config/scenes/*.yaml): strict YAML into scene::SceneObjectsConfig.

#include <string>
#include <vector>

#include "contactfusion/scene/object_config.hpp"

namespace contactfusion::predictor {

/// Reads and builds the objects of `path`. @throws LoadError naming file, line and key.
std::vector<scene::SceneObject> LoadObjects(const std::string& path);

}  // namespace contactfusion::predictor
