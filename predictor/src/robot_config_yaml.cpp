#include "contactfusion/predictor/robot_config_yaml.hpp"

#include <filesystem>
#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/predictor/yaml_archive.hpp"

namespace contactfusion::predictor {
namespace {

// The file's top level: everything sits under `robot:`.
struct RobotConfigFile {
  scene::RobotConfig robot;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("robot", &robot);
  }
};

}  // namespace

scene::RobotConfig LoadRobotConfig(const std::string& path) {
  std::ifstream in(path);
  CF_THROW_UNLESS(in.good(), path, ": cannot open the robot configuration");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    CF_THROW_UNLESS(false, path, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  CF_THROW_UNLESS(root.IsMap() && root["robot"], path, ": expected a top-level key 'robot'");
  std::vector<std::string> errors;
  YamlReadArchive outer(root, path, "", &errors, nullptr);
  RobotConfigFile file;
  outer.Accept(&file);
  if (!errors.empty()) {
    std::string m;
    for (const auto& e : errors) m += (m.empty() ? "" : "\n") + e;
    throw LoadError(m);
  }
  return file.robot;
}

scene::Robot LoadRobot(const std::string& path, const std::vector<std::string>& package_paths) {
  const std::filesystem::path p(path);
  const std::string ext = p.extension().string();
  scene::RobotConfig config;
  std::string dir = std::filesystem::absolute(p).parent_path().string();
  if (ext == ".urdf" || ext == ".URDF" || ext == ".xml") {
    config.urdfs.push_back({std::filesystem::absolute(p).string(), "", {}, ""});
  } else {
    config = LoadRobotConfig(path);
  }
  for (const auto& extra : package_paths) config.package_paths.push_back(std::filesystem::absolute(extra).string());
  return scene::BuildRobot(config, dir, path);
}

}  // namespace contactfusion::predictor
