#pragma once
/// @file
/// The immutable description of a robot: a kinematic tree of links and joints with their
/// collision and visual geometry (the Model half of Pinocchio's Model/Data split; the
/// state lives in KinematicsData). Built from one URDF or from several composed.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "contactfusion/scene/geometry.hpp"

namespace contactfusion::scene {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };
const char* JointTypeName(JointType type);

/// A joint that follows another: q = multiplier · q_master + offset.
struct Mimic {
  int master{-1};  ///< index of the joint it follows (an independent joint)
  double multiplier{1.0};
  double offset{0.0};
};

struct Joint {
  std::string name;
  JointType type{JointType::kFixed};
  int parent_link{-1};
  int child_link{-1};
  /// Pose of the joint frame J in the parent link frame P; at q = 0 the child frame is J.
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};  ///< unit, in J
  bool limited{false};
  double lower{0}, upper{0};  ///< rad or m, when limited
  double velocity{0}, effort{0};
  std::optional<Mimic> mimic;
  /// Index in the configuration vector q; −1 for fixed and mimic joints.
  int q_index{-1};
};

struct Link {
  std::string name;
  int parent_joint{-1};  ///< −1 for the root
  std::vector<int> child_joints;
  std::vector<PlacedGeometry> collisions;  ///< X_BS: shape in the link frame
  std::vector<PlacedGeometry> visuals;
  double mass{0.0};                          ///< kg
  Eigen::Vector3d com_L{Eigen::Vector3d::Zero()};  ///< centre of mass in the link frame (m)
};

class RobotModel {
 public:
  RobotModel() = default;

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  /// Joints in topological order: a joint comes after the joint of its parent link.
  const std::vector<Joint>& joints() const { return joints_; }
  int root_link() const { return root_; }

  std::optional<int> FindLink(const std::string& name) const;
  std::optional<int> FindJoint(const std::string& name) const;

  /// Size of the configuration vector q (independent, movable joints).
  int num_positions() const { return static_cast<int>(position_joints_.size()); }
  /// The joint behind each entry of q.
  const std::vector<int>& position_joints() const { return position_joints_; }
  /// The names behind each entry of q.
  std::vector<std::string> PositionNames() const;

  /// Adds `child`'s whole tree with its root fixed to `parent_link` at X_PC (pose of the
  /// child's root in the parent link), through a fixed joint named `joint_name`.
  /// @throws LoadError if the parent link is missing or a link or joint name clashes.
  void Attach(const RobotModel& child, const std::string& parent_link, const Eigen::Isometry3d& X_PC,
              const std::string& joint_name);

  /// Builder API (used by the URDF loader): adds a link / joint; Finalize() orders the tree,
  /// assigns q indices and resolves mimics. @throws LoadError on a malformed tree.
  int AddLink(Link link);
  int AddJoint(Joint joint);
  void SetName(std::string name) { name_ = std::move(name); }
  /// Records that joint `joint` mimics the joint named `master` (resolved in Finalize).
  void SetMimic(int joint, const std::string& master, double multiplier, double offset);
  void Finalize(const std::string& context);
  /// Moves a joint's origin in its parent link (e.g. a calibration error).
  void SetJointOrigin(int joint, const Eigen::Isometry3d& X_PJ) { joints_.at(static_cast<std::size_t>(joint)).X_PJ = X_PJ; }

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<std::string> mimic_masters_;  // per joint, the mimic master's name until Finalize
  std::vector<int> position_joints_;
  int root_{-1};
};

}  // namespace contactfusion::scene
