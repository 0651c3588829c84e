#pragma once
/// @file
/// Reading a YAML configuration file strictly into a struct with Serialize().

#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_archive.hpp"

namespace contactfusion {

/// Parses `path`. @throws LoadError naming the file (and line) when it cannot be read or
/// is not YAML; `what` says what the file should be ("robot configuration").
YAML::Node LoadYamlFile(const std::string& path, const std::string& what);

/// Reads `node` strictly into `value`; `origins` (optional) receives each key's line.
/// @throws LoadError listing every problem with `file:line: key: …`.
template <class T>
void ReadStrict(const YAML::Node& node, const std::string& file, T* value,
                std::map<std::string, KeyOrigin>* origins = nullptr) {
  std::vector<std::string> errors;
  YamlReadArchive archive(node, file, "", &errors, origins);
  archive.Accept(value);
  if (errors.empty()) return;
  std::string m;
  for (const auto& e : errors) m += (m.empty() ? "" : "\n") + e;
  throw LoadError(m);
}

/// `file:line: prefix.key: got …, expected …` per problem (`--set prefix.key` for values
/// from a command-line override, plain `file:` when the key's line is unknown).
std::string FormatProblems(const std::string& file, const ConfigProblems& problems, const std::string& prefix,
                           const std::map<std::string, KeyOrigin>& origins);

}  // namespace contactfusion
