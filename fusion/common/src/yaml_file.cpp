#include "contactfusion/common/yaml_file.hpp"

#include "contactfusion/common/file_reader.hpp"

#include <yaml-cpp/depthguard.h>

namespace contactfusion {

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  const std::string text = ReadWholeFile(path, "the " + what);
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // its own message says "bad file"
    CF_THROW_UNLESS(false, path, ":", e.mark.line + 1, ": not valid YAML: nested deeper than ", e.depth(),
                    " levels (no configuration needs more than a few)");
  } catch (const YAML::Exception& e) {
    CF_THROW_UNLESS(false, path, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  } catch (const std::exception& e) {  // a read error (std::ios_failure), not the YAML's fault
    CF_THROW_UNLESS(false, path, ": cannot read the ", what, " (", e.what(), ")");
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
