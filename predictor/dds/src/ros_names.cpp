#include "contactfusion/dds/ros_names.hpp"

#include <cctype>
#include <stdexcept>

namespace contactfusion::dds {
namespace {

// Checks the tokens of an absolute name "/a/b" ("/" alone allowed when `root_ok`).
void CheckTokens(const std::string& name, const std::string& what, bool root_ok) {
  if (name.empty() || name[0] != '/') throw std::invalid_argument(what + " '" + name + "' must start with '/'");
  if (name == "/") {
    if (root_ok) return;
    throw std::invalid_argument(what + " '/' names nothing");
  }
  std::size_t start = 1;
  while (start <= name.size()) {
    const std::size_t end = name.find('/', start);
    const std::string token = name.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (token.empty()) throw std::invalid_argument(what + " '" + name + "' has an empty token (\"//\" or a trailing '/')");
    if (std::isdigit(static_cast<unsigned char>(token[0])))
      throw std::invalid_argument(what + " '" + name + "': token '" + token + "' starts with a digit");
    for (char c : token)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
        throw std::invalid_argument(what + " '" + name + "': character '" + std::string(1, c) +
                                    "' (ROS names take letters, digits, '_' and '/')");
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

}  // namespace

std::string NormalizeNamespace(const std::string& ns) {
  std::string n = ns.empty() ? "/" : ns;
  if (n[0] != '/') n = "/" + n;
  CheckTokens(n, "namespace", true);
  return n;
}

std::string ResolveName(const std::string& ns, const std::string& name) {
  const std::string n = NormalizeNamespace(ns);
  const std::string full = !name.empty() && name[0] == '/' ? name : (n == "/" ? "/" : n + "/") + name;
  CheckTokens(full, "name", false);
  return full;
}

void Remappings::Add(const std::string& rule) {
  const std::size_t at = rule.find(":=");
  if (at == std::string::npos || at == 0 || at + 2 == rule.size())
    throw std::invalid_argument("remapping '" + rule + "' is not FROM:=TO");
  const std::string from = rule.substr(0, at), to = rule.substr(at + 2);
  CheckTokens("/" + from, "remapped name", false);
  CheckTokens(to[0] == '/' ? to : "/" + to, "remapping target", false);
  rules_[from] = to;
}

std::string Remappings::Resolve(const std::string& ns, const std::string& name) const {
  const auto it = rules_.find(name);
  return ResolveName(ns, it == rules_.end() ? name : it->second);
}

}  // namespace contactfusion::dds
