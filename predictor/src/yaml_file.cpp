#include "contactfusion/predictor/yaml_file.hpp"

#include <fstream>

namespace contactfusion::predictor {

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  CF_THROW_UNLESS(in.good(), path, ": cannot open the ", what);
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    CF_THROW_UNLESS(false, path, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  return {};
}

}  // namespace contactfusion::predictor
