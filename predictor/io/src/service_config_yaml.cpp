#include "contactfusion/io/service_config_yaml.hpp"

#include <filesystem>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/io/confidence_config_yaml.hpp"
#include "contactfusion/io/fuse_config.hpp"
#include "contactfusion/io/generators_config_yaml.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"

namespace contactfusion::predictor {
namespace {

namespace fs = std::filesystem;

std::string Resolve(const std::string& path, const fs::path& dir) {
  if (path.empty()) return path;
  const fs::path p(path);
  return p.is_absolute() ? p.string() : (dir / p).lexically_normal().string();
}

}  // namespace

ServiceSetup LoadServiceSetup(const std::string& path, ServiceOverrides overrides) {
  const fs::path dir = fs::absolute(path).parent_path();
  ServiceSetup setup;
  setup.name = path;
  if (overrides.config)
    setup.config = *overrides.config;
  else
    ReadStrict(LoadYamlFile(path, "service configuration"), path, &setup.config);
  CF_THROW_UNLESS(overrides.robot || !setup.config.robot.empty(), path, ": robot: expected a robot config or URDF path");
  ValidateServiceConfig(setup.config, path);  // before loading what it names: the first problem is the file's own
  const FuseConfig fusion = LoadFuseConfig(Resolve(setup.config.fusion, dir));
  setup.integrator = fusion.integrator;
  setup.condenser = fusion.condenser;
  if (overrides.generators)
    setup.generators = *overrides.generators;
  else if (!setup.config.generators.empty())
    setup.generators = LoadGeneratorsConfig(Resolve(setup.config.generators, dir));
  if (!setup.config.confidence.empty()) {
    setup.confidence = LoadConfidenceConfig(Resolve(setup.config.confidence, dir));
  }
  if (overrides.objects)
    setup.objects = std::move(*overrides.objects);
  else if (!setup.config.objects.empty())
    setup.objects = LoadObjects(Resolve(setup.config.objects, dir));
  setup.robot = overrides.robot ? std::move(*overrides.robot) : LoadRobot(Resolve(setup.config.robot, dir));
  return setup;
}

}  // namespace contactfusion::predictor
