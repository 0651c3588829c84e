#pragma once
/// @file
/// Reading a YAML configuration file strictly into a struct with Serialize().

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "contactfusion/common/error.hpp"
#include "contactfusion/predictor/yaml_archive.hpp"

namespace contactfusion::predictor {

/// Parses `path`. @throws LoadError naming the file (and line) when it cannot be read or
/// is not YAML; `what` says what the file should be ("robot configuration").
YAML::Node LoadYamlFile(const std::string& path, const std::string& what);

/// Reads `node` strictly into `value`. @throws LoadError listing every problem with
/// `file:line: key: …`.
template <class T>
void ReadStrict(const YAML::Node& node, const std::string& file, T* value) {
  std::vector<std::string> errors;
  YamlReadArchive archive(node, file, "", &errors, nullptr);
  archive.Accept(value);
  if (errors.empty()) return;
  std::string m;
  for (const auto& e : errors) m += (m.empty() ? "" : "\n") + e;
  throw LoadError(m);
}

}  // namespace contactfusion::predictor
