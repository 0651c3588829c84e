#include "contactfusion/io/robot_config_yaml.hpp"

#include <filesystem>
#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"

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
  const YAML::Node root = LoadYamlFile(path, "robot configuration");
  CF_THROW_UNLESS(root.IsMap() && root["robot"], path, ": expected a top-level key 'robot'");
  RobotConfigFile file;
  ReadStrict(root, path, &file);
  return file.robot;
}

scene::Robot LoadRobot(const std::string& path, const std::vector<std::string>& package_paths,
                       const std::vector<std::string>& allowed_paths) {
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
  for (const auto& extra : allowed_paths) config.allowed_paths.push_back(std::filesystem::absolute(extra).string());
  return scene::BuildRobot(config, dir, path);
}

}  // namespace contactfusion::predictor
