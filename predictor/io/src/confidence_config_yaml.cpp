#include "contactfusion/io/confidence_config_yaml.hpp"

#include "contactfusion/common/yaml_file.hpp"

namespace contactfusion::predictor {

ConfidenceConfig LoadConfidenceConfig(const std::string& path) {
  ConfidenceConfig config;
  std::map<std::string, KeyOrigin> origins;
  ReadStrict(LoadYamlFile(path, "confidence model"), path, &config, &origins);
  std::string message = FormatProblems(path, Validate(config), "", origins);
  if (!message.empty()) {
    message.pop_back();
    throw LoadError(message);
  }
  return config;
}

std::string SaveConfidenceConfig(const ConfidenceConfig& config) {
  ConfidenceConfig copy = config;
  YAML::Emitter out;
  out << YamlWriteArchive::Write(copy);
  return "# The contacts' confidence model (predictor/prediction/README.md \"Confidence\"): p = 1 / (1 + exp(-(bias +\n"
         "# sum of weight * feature))). Written by `contactfusion validate --fit-confidence`; refit it for\n"
         "# another robot, sensor set or fusion configuration.\n" +
         std::string(out.c_str()) + "\n";
}

}  // namespace contactfusion::predictor
