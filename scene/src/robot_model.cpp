#include "contactfusion/scene/robot_model.hpp"

#include <map>
#include <queue>
#include <set>

#include "contactfusion/common/error.hpp"

namespace contactfusion::scene {

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

std::optional<int> RobotModel::FindLink(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> RobotModel::FindJoint(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::vector<std::string> RobotModel::PositionNames() const {
  std::vector<std::string> names;
  for (int j : position_joints_) names.push_back(joints_[j].name);
  return names;
}

int RobotModel::AddLink(Link link) {
  links_.push_back(std::move(link));
  return static_cast<int>(links_.size()) - 1;
}

int RobotModel::AddJoint(Joint joint) {
  joints_.push_back(std::move(joint));
  mimic_masters_.emplace_back();
  return static_cast<int>(joints_.size()) - 1;
}

void RobotModel::SetMimic(int joint, const std::string& master, double multiplier, double offset) {
  mimic_masters_[joint] = master;
  joints_[joint].mimic = Mimic{-1, multiplier, offset};
}

void RobotModel::Finalize(const std::string& context) {
  CF_THROW_UNLESS(!links_.empty(), context, ": the robot has no links");
  std::map<std::string, int> link_names, joint_names;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    CF_THROW_UNLESS(link_names.emplace(links_[i].name, static_cast<int>(i)).second, context, ": link '",
                    links_[i].name, "' is defined twice");
    links_[i].parent_joint = -1;
    links_[i].child_joints.clear();
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    CF_THROW_UNLESS(joint_names.emplace(joint.name, static_cast<int>(j)).second, context, ": joint '", joint.name,
                    "' is defined twice");
    CF_THROW_UNLESS(joint.parent_link >= 0 && joint.child_link >= 0, context, ": joint '", joint.name,
                    "' has no parent or child link");
    CF_THROW_UNLESS(links_[joint.child_link].parent_joint < 0, context, ": link '", links_[joint.child_link].name,
                    "' has two parent joints");
    links_[joint.child_link].parent_joint = static_cast<int>(j);
  }
  std::vector<int> roots;
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].parent_joint < 0) roots.push_back(static_cast<int>(i));
  CF_THROW_UNLESS(roots.size() == 1, context, ": expected one root link, found ", roots.size());

  // Topological order of joints (breadth first from the root), remapping indices.
  std::vector<std::vector<int>> children(links_.size());
  for (std::size_t j = 0; j < joints_.size(); ++j) children[joints_[j].parent_link].push_back(static_cast<int>(j));
  std::vector<int> order;
  std::queue<int> frontier;
  frontier.push(roots[0]);
  while (!frontier.empty()) {
    const int link = frontier.front();
    frontier.pop();
    for (int j : children[link]) {
      order.push_back(j);
      frontier.push(joints_[j].child_link);
    }
  }
  CF_THROW_UNLESS(order.size() == joints_.size(), context, ": the joints do not form one tree (a cycle?)");
  std::vector<Joint> ordered;
  std::vector<std::string> masters;
  for (int j : order) {
    ordered.push_back(joints_[j]);
    masters.push_back(mimic_masters_[j]);
  }
  joints_ = std::move(ordered);
  mimic_masters_ = std::move(masters);
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    links_[joints_[j].child_link].parent_joint = static_cast<int>(j);
    links_[joints_[j].parent_link].child_joints.push_back(static_cast<int>(j));
  }
  root_ = roots[0];

  // Mimics: resolve masters (following chains to an independent joint), then q indices.
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!joints_[j].mimic) continue;
    auto it = std::find_if(joints_.begin(), joints_.end(), [&](const Joint& o) { return o.name == mimic_masters_[j]; });
    CF_THROW_UNLESS(it != joints_.end(), context, ": joint '", joints_[j].name, "' mimics unknown joint '",
                    mimic_masters_[j], "'");
    joints_[j].mimic->master = static_cast<int>(it - joints_.begin());
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!joints_[j].mimic) continue;
    std::set<int> seen{static_cast<int>(j)};
    Mimic m = *joints_[j].mimic;
    while (joints_[m.master].mimic) {
      CF_THROW_UNLESS(seen.insert(m.master).second, context, ": mimic joints form a cycle at '", joints_[j].name, "'");
      const Mimic& next = *joints_[m.master].mimic;
      m = Mimic{next.master, m.multiplier * next.multiplier, m.multiplier * next.offset + m.offset};
    }
    CF_THROW_UNLESS(joints_[m.master].type != JointType::kFixed, context, ": joint '", joints_[j].name,
                    "' mimics a fixed joint");
    joints_[j].mimic = m;
  }
  position_joints_.clear();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    Joint& joint = joints_[j];
    joint.q_index = -1;
    if (joint.type == JointType::kFixed || joint.mimic) continue;
    joint.q_index = static_cast<int>(position_joints_.size());
    position_joints_.push_back(static_cast<int>(j));
  }
}

void RobotModel::Attach(const RobotModel& child, const std::string& parent_link, const Eigen::Isometry3d& X_PC,
                        const std::string& joint_name) {
  const std::optional<int> parent = FindLink(parent_link);
  if (!parent) {
    std::string names;
    for (const auto& l : links_) names += (names.empty() ? "" : ", ") + l.name;
    CF_THROW_UNLESS(false, "composition: parent link '", parent_link, "' is not in robot '", name_,
                    "' (links: ", names, ")");
  }
  const int link_offset = static_cast<int>(links_.size());
  for (const Link& l : child.links()) {
    CF_THROW_UNLESS(!FindLink(l.name), "composition: link '", l.name, "' of '", child.name(), "' already exists in '",
                    name_, "'");
    Link copy = l;
    AddLink(std::move(copy));
  }
  for (std::size_t j = 0; j < child.joints().size(); ++j) {
    Joint copy = child.joints()[j];
    CF_THROW_UNLESS(!FindJoint(copy.name), "composition: joint '", copy.name, "' of '", child.name(),
                    "' already exists in '", name_, "'");
    copy.parent_link += link_offset;
    copy.child_link += link_offset;
    const int index = AddJoint(copy);
    if (copy.mimic) SetMimic(index, child.joints()[copy.mimic->master].name, copy.mimic->multiplier, copy.mimic->offset);
  }
  CF_THROW_UNLESS(!FindJoint(joint_name), "composition: joint '", joint_name, "' already exists in '", name_, "'");
  Joint fixed;
  fixed.name = joint_name;
  fixed.type = JointType::kFixed;
  fixed.parent_link = *parent;
  fixed.child_link = link_offset + child.root_link();
  fixed.X_PJ = X_PC;
  AddJoint(fixed);
  Finalize("composition of '" + child.name() + "' on '" + name_ + "'");
}

}  // namespace contactfusion::scene
