#include "contactfusion/io/scene_config_yaml.hpp"

#include <filesystem>
#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"

namespace contactfusion::predictor {

std::vector<scene::SceneObject> LoadObjects(const std::string& path) {
  scene::SceneObjectsConfig config;
  ReadStrict(LoadYamlFile(path, "object list"), path, &config);
  return scene::BuildObjects(config, std::filesystem::absolute(path).parent_path().string(), path);
}

}  // namespace contactfusion::predictor
