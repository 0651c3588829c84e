#include "contactfusion/io/generators_config_yaml.hpp"

#include "contactfusion/common/yaml_file.hpp"

namespace contactfusion::predictor {

generators::GeneratorsConfig LoadGeneratorsConfig(const std::string& path) {
  generators::GeneratorsConfig config;
  std::map<std::string, KeyOrigin> origins;
  ReadStrict(LoadYamlFile(path, "generator configuration"), path, &config, &origins);
  std::string message = FormatProblems(path, generators::Validate(config), "", origins);
  if (!message.empty()) {
    message.pop_back();
    throw LoadError(message);
  }
  return config;
}

std::string SaveGeneratorsConfig(const generators::GeneratorsConfig& config) {
  generators::GeneratorsConfig copy = config;
  YAML::Emitter out;
  out << YamlWriteArchive::Write(copy);
  return std::string(out.c_str()) + "\n";
}

}  // namespace contactfusion::predictor
