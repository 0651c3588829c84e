#pragma once
/// @file
/// Forward kinematics and point Jacobians of a RobotModel (the Data half of Model/Data).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

/// The state computed by ForwardKinematics; sized once for its model, reused per call.
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);
  Eigen::VectorXd q;                   ///< configuration (dim model.num_positions())
  std::vector<double> joint_value;     ///< per joint, mimics resolved (rad or m; 0 for fixed)
  std::vector<Eigen::Isometry3d> X_WL;  ///< pose of each link in the world
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};  ///< base (root link) pose
};

/// Writes named joint positions into q (others keep their value). Never throws.
/// A value beyond a limited joint's limits by more than kJointLimitTolerance is refused.
/// @return the first problem found (unknown_name, invalid for a joint without its own position,
///         not_finite, out_of_range, wrong_size), with q unchanged; std::nullopt on success.
/// How far (rad or m) a joint state may lie beyond a joint's limits before it is refused: an
/// encoder at a hard stop reads slightly past it.
inline constexpr double kJointLimitTolerance = 0.02;

std::optional<Refusal> SetJointPositions(const RobotModel& model, const std::vector<std::string>& names,
                                                 const std::vector<double>& values, Eigen::VectorXd* q);

/// Computes every link pose for configuration `q` and base pose X_WB. O(links).
/// @pre q.size() == model.num_positions() and q is finite.
void ForwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q,
                       KinematicsData* data);

/// The geometric Jacobian of point P fixed in link `link` (p_LP in the link frame, m):
/// rows 0–2 map q̇ to P's linear velocity, rows 3–5 to the link's angular velocity, both in
/// the world frame; columns follow q (mimic joints add to their master's column).
/// @pre ForwardKinematics ran on `data`.
Eigen::Matrix<double, 6, Eigen::Dynamic> PointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                                                       const Eigen::Vector3d& p_LP);

/// How every point of link `link` (−1: the world) moves with the translations of the joint
/// origins X_PJ, each in its parent link's frame: 3 columns per joint, in joint order — the
/// parent link's world rotation for a joint on the path from the root to `link`, 0 for any
/// other. Exact, not a linearisation: a translation turns no frame. What an error in the
/// model's joint origins does to where the kinematics put the link, at this configuration.
/// @pre ForwardKinematics ran on `data`.
Eigen::Matrix<double, 3, Eigen::Dynamic> JointOriginJacobian(const RobotModel& model, const KinematicsData& data, int link);
/// JointOriginJacobian(model, data, link) · t without forming the Jacobian (no allocation: for
/// the 1 kHz cycle): where the joint origins' translations t (3 per joint) move the link.
/// @pre t.size() == 3 · joints.
Eigen::Vector3d JointOriginDisplacement(const RobotModel& model, const KinematicsData& data, int link, const Eigen::VectorXd& t);

/// Moves `q` into the joint limits (revolute, prismatic); continuous joints are free.
void ClampToLimits(const RobotModel& model, Eigen::VectorXd* q);

}  // namespace contactfusion::scene
