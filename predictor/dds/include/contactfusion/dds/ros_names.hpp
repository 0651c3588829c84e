#pragma once
/// @file
/// ROS 2 names on DDS (what rmw_cyclonedds does): the ROS topic /ns/name is DDS topic
/// rt/ns/name; a service /ns/name is the pair rq/ns/nameRequest, rr/ns/nameReply.

#include <map>
#include <string>

namespace contactfusion::dds {

/// "/", or "/a/b" (no trailing slash). @throws std::invalid_argument saying what is wrong with
/// `ns` (ROS names: letters, digits, '_' and '/', no empty token, no token starting with a digit).
std::string NormalizeNamespace(const std::string& ns);

/// The absolute ROS name of `name` under `ns`: `name` itself when it starts with '/'.
/// @throws std::invalid_argument for an invalid name.
std::string ResolveName(const std::string& ns, const std::string& name);

/// Remappings FROM:=TO (FROM a relative name the program uses, TO any name) applied before
/// resolving: the name a user's robot publishes under.
class Remappings {
 public:
  /// @throws std::invalid_argument for a rule that is not FROM:=TO with valid names.
  void Add(const std::string& rule);
  /// The absolute ROS name for the program's relative `name` under `ns`.
  std::string Resolve(const std::string& ns, const std::string& name) const;
  const std::map<std::string, std::string>& rules() const { return rules_; }

 private:
  std::map<std::string, std::string> rules_;
};

inline std::string TopicName(const std::string& ros_name) { return "rt" + ros_name; }
inline std::string RequestTopicName(const std::string& ros_name) { return "rq" + ros_name + "Request"; }
inline std::string ReplyTopicName(const std::string& ros_name) { return "rr" + ros_name + "Reply"; }

}  // namespace contactfusion::dds
