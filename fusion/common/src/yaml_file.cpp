#include "contactfusion/common/yaml_file.hpp"

#include <fstream>

namespace contactfusion {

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

std::string FormatProblems(const std::string& file, const ConfigProblems& problems, const std::string& prefix,
                           const std::map<std::string, KeyOrigin>& origins) {
  std::string out;
  for (const ConfigProblem& p : problems) {
    const std::string key = prefix.empty() ? p.path : prefix + "." + p.path;
    auto it = origins.find(key);
    if (it != origins.end() && it->second.line > 0) {
      out += file + ":" + std::to_string(it->second.line) + ": ";
    } else if (it != origins.end()) {
      out += "--set ";
    } else {
      out += file + ": ";
    }
    out += key + ": got " + p.got + ", expected " + p.expected + "\n";
  }
  return out;
}

}  // namespace contactfusion
