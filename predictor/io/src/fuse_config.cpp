#include "contactfusion/io/fuse_config.hpp"

#include <fstream>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"

namespace contactfusion::predictor {
namespace {

std::vector<std::string> SplitPath(const std::string& dotted) {
  std::vector<std::string> parts;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

// A copy of `n` without source marks, so messages say the value came from --set.
YAML::Node WithoutMarks(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : n) out.push_back(WithoutMarks(item));
    return out;
  }
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& kv : n) out[kv.first.Scalar()] = WithoutMarks(kv.second);
    return out;
  }
  return YAML::Node(YAML::NodeType::Null);
}

// Sets `root[a][b]…` to the YAML value of `value`, creating mappings on the way.
void ApplyOverride(YAML::Node root, const std::string& assignment, std::vector<std::string>* errors) {
  const auto eq = assignment.find('=');
  const std::vector<std::string> parts = eq == std::string::npos ? std::vector<std::string>{} : SplitPath(assignment.substr(0, eq));
  if (eq == std::string::npos || parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); })) {
    errors->push_back("--set " + assignment + ": expected dotted.key=value (e.g. condenser.method=threshold)");
    return;
  }
  YAML::Node value;
  try {
    value = WithoutMarks(YAML::Load(assignment.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    errors->push_back("--set " + assignment + ": value is not valid YAML: " + e.msg);
    return;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsMap()) {
      if (next.IsDefined() && !next.IsNull()) {
        errors->push_back("--set " + assignment + ": " + parts[i] + " is not a mapping");
        return;
      }
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

}  // namespace

FuseConfig LoadFuseConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root;
  const std::string file = path.empty() ? std::string("(defaults)") : path;
  if (!path.empty()) root = LoadYamlFile(path, "configuration file");
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::vector<std::string> errors;
  for (const std::string& o : overrides) ApplyOverride(root, o, &errors);
  FuseConfig config;
  std::map<std::string, KeyOrigin> origins;
  if (errors.empty()) {
    YamlReadArchive archive(root, file, "", &errors, &origins);
    archive.Accept(&config);
  }
  std::string message;
  for (const auto& e : errors) message += e + "\n";
  if (errors.empty()) {
    message += FormatProblems(file, fusion::Validate(config.integrator), "integrator", origins);
    message += FormatProblems(file, fusion::Validate(config.condenser), "condenser", origins);
  }
  if (!message.empty()) {
    message.pop_back();
    throw LoadError(message);
  }
  return config;
}

std::string SaveFuseConfig(const FuseConfig& config) {
  FuseConfig copy = config;
  YAML::Emitter out;
  out << YamlWriteArchive::Write(copy);
  return std::string(out.c_str()) + "\n";
}

fusion::SourceSettings ParseSourceSettings(const std::string& text, const std::string& where,
                                           const fusion::SourceSettings& defaults,
                                           std::vector<std::string>* errors) {
  fusion::SourceSettings settings = defaults;
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    errors->push_back(where + ": not valid settings: " + e.msg);
    return settings;
  }
  // Marks of a re-parsed fragment have no meaning in the caller's file: report `where`.
  std::vector<std::string> local;
  YamlReadArchive archive(node, "", "", &local, nullptr);
  archive.Accept(&settings);
  for (std::string& e : local) {
    // "…:LINE: key: message" → "where.key: message"
    const auto colon = e.find(": ");
    errors->push_back(where + "." + (colon == std::string::npos ? e : e.substr(colon + 2)));
  }
  if (local.empty()) {
    for (const ConfigProblem& p : fusion::Validate(settings, ""))
      errors->push_back(where + p.path + ": got " + p.got + ", expected " + p.expected);
  }
  return settings;
}

}  // namespace contactfusion::predictor
