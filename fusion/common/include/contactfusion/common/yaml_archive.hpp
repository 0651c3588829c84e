#pragma once
/// @file
/// Strict YAML reading and writing of config structs through their Serialize(Archive*)
/// (each struct visits its fields in declaration order). Reading collects every problem —
/// unknown key, wrong type, bad enum name — with file, line and dotted key before throwing,
/// and records each key's line so Validate() problems can name it too. Enums are read and
/// written by the names declared beside them (enum_names.hpp).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/common/enum_names.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/common/timestamp.hpp"

namespace contactfusion {

namespace internal {
template <class T, class = void>
struct HasSerialize : std::false_type {};
// Detect a member template Serialize(Archive*) by trying a dummy archive.
struct ProbeArchive {
  template <class U>
  void Visit(const char*, U*) {}
};
template <class T>
struct HasSerialize<T, std::void_t<decltype(std::declval<T&>().Serialize(static_cast<ProbeArchive*>(nullptr)))>>
    : std::true_type {};

}  // namespace internal

/// A value to read an optional into: zero for Eigen types (their default is uninitialised).
template <class T>
T DefaultValue() {
  if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) return T::Zero();
  else return T{};
}

/// Where the value at a dotted key came from: a file line, or a command-line override.
struct KeyOrigin {
  int line{0};  ///< 1-based; 0 when unknown (e.g. a --set override)
};

/// Reads a struct from a YAML mapping, strictly.
class YamlReadArchive {
 public:
  /// `file` names the source in messages; `prefix` is the dotted path of `node`.
  YamlReadArchive(YAML::Node node, std::string file, std::string prefix,
                  std::vector<std::string>* errors, std::map<std::string, KeyOrigin>* origins)
      : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)),
        errors_(errors), origins_(origins) {}

  /// Reads `T` from the whole node (a mapping), then reports unknown keys.
  template <class T>
  void Accept(T* value) {
    if (!node_.IsMap()) {
      Error(node_, prefix_, "expected a mapping of keys");
      return;
    }
    value->Serialize(this);
    ReportUnknownKeys();
  }

  template <class T>
  void Visit(const char* name, T* value) {
    visited_.insert(name);
    const YAML::Node& constnode = node_;
    YAML::Node child = constnode[name];
    if (!child.IsDefined()) return;  // keep the documented default
    const std::string path = Join(prefix_, name);
    if (origins_ != nullptr) (*origins_)[path] = KeyOrigin{child.Mark().line >= 0 ? child.Mark().line + 1 : 0};
    Read(child, path, value);
  }

 private:
  static std::string Join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  void Error(const YAML::Node& at, const std::string& path, const std::string& what) {
    std::ostringstream os;
    if (at.Mark().is_null()) os << "--set ";  // a command-line override has no file line
    else os << file_ << ':' << at.Mark().line + 1 << ": ";
    os << (path.empty() ? std::string("(top level)") : path) << ": " << what;
    errors_->push_back(os.str());
  }
  static std::string Show(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a sequence";
    if (n.IsMap()) return "a mapping";
    return "null";
  }

  void ReportUnknownKeys() {
    std::string expected;
    for (const auto& k : visited_) expected += (expected.empty() ? "" : ", ") + k;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>("");
      if (visited_.count(key) == 0)
        Error(kv.first, Join(prefix_, key), "unknown key (expected one of: " + expected + ")");
    }
  }

  void Read(const YAML::Node& n, const std::string& path, double* v) {
    double parsed = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, parsed)) {
      Error(n, path, "got " + Show(n) + ", expected a number");
      return;
    }
    *v = parsed;
  }
  void Read(const YAML::Node& n, const std::string& path, bool* v) {
    bool parsed = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, parsed)) {
      Error(n, path, "got " + Show(n) + ", expected true or false");
      return;
    }
    *v = parsed;
  }
  void Read(const YAML::Node& n, const std::string& path, int* v) {
    int parsed = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, parsed)) {
      Error(n, path, "got " + Show(n) + ", expected an integer");
      return;
    }
    *v = parsed;
  }
  void Read(const YAML::Node& n, const std::string& path, std::string* v) {
    if (!n.IsScalar()) {
      Error(n, path, "got " + Show(n) + ", expected a string");
      return;
    }
    *v = n.Scalar();
  }
  /// Durations are written in seconds; `.inf` (or inf) is infinite.
  void Read(const YAML::Node& n, const std::string& path, Duration* v) {
    double seconds = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, seconds) || std::isnan(seconds)) {
      Error(n, path, "got " + Show(n) + ", expected a duration in seconds or .inf");
      return;
    }
    if (std::isinf(seconds) && seconds > 0) {
      *v = Duration::max();
    } else if (!(std::fabs(seconds) < 9.2e9)) {
      Error(n, path, "got " + Show(n) + ", expected a duration in seconds (|d| < 9.2e9) or .inf");
    } else {
      *v = DurationFromSeconds(seconds);
    }
  }
  template <class T>
  void Read(const YAML::Node& n, const std::string& path, std::optional<T>* v) {
    if (n.IsNull()) {
      v->reset();
      return;
    }
    T inner = v->has_value() ? **v : DefaultValue<T>();
    const std::size_t before = errors_->size();
    Read(n, path, &inner);
    if (errors_->size() == before) *v = inner;
  }
  void Read(const YAML::Node& n, const std::string& path, Eigen::Vector3d* v) {
    Eigen::Vector3d parsed;
    bool ok = n.IsSequence() && n.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) ok = n[i].IsScalar() && YAML::convert<double>::decode(n[i], parsed[i]);
    if (!ok) {
      Error(n, path, "got " + Show(n) + ", expected a list of three numbers");
      return;
    }
    *v = parsed;
  }
  template <class T>
  void Read(const YAML::Node& n, const std::string& path, std::vector<T>* v) {
    if (!n.IsSequence()) {
      Error(n, path, "got " + Show(n) + ", expected a list");
      return;
    }
    v->clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      T item{};
      Read(n[i], path + "[" + std::to_string(i) + "]", &item);
      v->push_back(std::move(item));
    }
  }
  template <class T>
  void Read(const YAML::Node& n, const std::string& path, std::map<std::string, T>* v) {
    if (!n.IsMap()) {
      Error(n, path, "got " + Show(n) + ", expected a mapping of names");
      return;
    }
    v->clear();
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>("");
      T item{};
      Read(kv.second, Join(path, key), &item);
      (*v)[key] = item;
    }
  }
  template <class T>
  std::enable_if_t<std::is_enum_v<T>> Read(const YAML::Node& n, const std::string& path, T* v) {
    const std::optional<T> parsed = n.IsScalar() ? ParseEnumName<T>(n.Scalar()) : std::nullopt;
    if (!parsed) {
      Error(n, path, "got " + Show(n) + ", expected " + EnumChoices<T>());
      return;
    }
    *v = *parsed;
  }
  template <class T>
  std::enable_if_t<internal::HasSerialize<T>::value> Read(const YAML::Node& n, const std::string& path, T* v) {
    YamlReadArchive nested(n, file_, path, errors_, origins_);
    nested.Accept(v);
  }

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::vector<std::string>* errors_;
  std::map<std::string, KeyOrigin>* origins_;
  std::set<std::string> visited_;
};

/// Writes a struct to a YAML node (the inverse of YamlReadArchive; unset optionals are
/// left out).
class YamlWriteArchive {
 public:
  template <class T>
  static YAML::Node Write(T& value) {
    YamlWriteArchive a;
    value.Serialize(&a);
    return a.node_;
  }

  template <class T>
  void Visit(const char* name, T* value) {
    std::optional<YAML::Node> n = ToNode(*value);
    if (n) node_[name] = *n;
  }

 private:
  static std::optional<YAML::Node> ToNode(double v) {
    if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
    std::ostringstream os;
    os.precision(17);
    os << v;
    return YAML::Node(os.str());
  }
  static std::optional<YAML::Node> ToNode(bool v) { return YAML::Node(v); }
  static std::optional<YAML::Node> ToNode(int v) { return YAML::Node(v); }
  static std::optional<YAML::Node> ToNode(const std::string& v) { return YAML::Node(v); }
  static std::optional<YAML::Node> ToNode(Duration d) {
    if (d == Duration::max()) return YAML::Node(".inf");
    std::ostringstream os;
    os.precision(17);
    os << ToSeconds(d);
    return YAML::Node(os.str());
  }
  template <class T>
  static std::optional<YAML::Node> ToNode(const std::optional<T>& v) {
    if (!v) return std::nullopt;
    return ToNode(*v);
  }
  static std::optional<YAML::Node> ToNode(const Eigen::Vector3d& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (int i = 0; i < 3; ++i) n.push_back(*ToNode(v[i]));
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
  }
  template <class T>
  static std::optional<YAML::Node> ToNode(const std::vector<T>& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& item : v) {
      std::optional<YAML::Node> child = ToNode(item);
      if (child) n.push_back(*child);
    }
    return n;
  }
  template <class T>
  static std::optional<YAML::Node> ToNode(const std::map<std::string, T>& v) {
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& [k, item] : v) {
      std::optional<YAML::Node> child = ToNode(item);
      if (child) n[k] = *child;
    }
    return n;
  }
  template <class T>
  static std::enable_if_t<std::is_enum_v<T>, std::optional<YAML::Node>> ToNode(const T& v) {
    return YAML::Node(std::string(NameOfEnum(v)));
  }
  template <class T>
  static std::enable_if_t<internal::HasSerialize<T>::value, std::optional<YAML::Node>> ToNode(const T& v) {
    T copy = v;
    YAML::Node n = Write(copy);
    if (!n.IsDefined() || n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    return n;
  }

  YAML::Node node_{YAML::NodeType::Map};
};

}  // namespace contactfusion
