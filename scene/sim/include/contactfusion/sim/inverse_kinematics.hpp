#pragma once
/// @file
/// Pose inverse kinematics by damped least squares on the project's own Jacobian: a point
/// of a link to a position and the link to an orientation, moving only the chosen joints.
/// Used by the validation's guarded moves; a robot's own planner would replace it.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "contactfusion/scene/kinematics.hpp"

namespace contactfusion::scene {

struct IkTarget {
  int link{-1};
  Eigen::Vector3d p_L{Eigen::Vector3d::Zero()};  ///< the point of `link` to place
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< where
  Eigen::Matrix3d R_WL{Eigen::Matrix3d::Identity()};  ///< the link's orientation
};

struct IkResult {
  bool converged{false};
  double position_error{0};     ///< m
  double orientation_error{0};  ///< rad
  int iterations{0};
};

/// Solves from `q` (in: seed, out: solution, within joint limits), moving only the joints
/// whose q entries are true in `movable` (all when empty).
IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& X_WB, const IkTarget& target, Eigen::VectorXd* q,
                 const std::vector<bool>& movable = {}, int max_iterations = 200, double tolerance = 1e-4);

}  // namespace contactfusion::scene
