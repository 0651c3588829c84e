#include "contactfusion/predictor/scene_config_yaml.hpp"

#include <filesystem>
#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/predictor/yaml_archive.hpp"

namespace contactfusion::predictor {

std::vector<scene::SceneObject> LoadObjects(const std::string& path) {
  std::ifstream in(path);
  CF_THROW_UNLESS(in.good(), path, ": cannot open the object list");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    CF_THROW_UNLESS(false, path, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  std::vector<std::string> errors;
  scene::SceneObjectsConfig config;
  YamlReadArchive archive(root, path, "", &errors, nullptr);
  archive.Accept(&config);
  if (!errors.empty()) {
    std::string m;
    for (const auto& e : errors) m += (m.empty() ? "" : "\n") + e;
    throw LoadError(m);
  }
  return scene::BuildObjects(config, std::filesystem::absolute(path).parent_path().string(), path);
}

}  // namespace contactfusion::predictor
