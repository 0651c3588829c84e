#pragma once
/// @file
/// The hand's weight as the force-torque sensor sees it, estimated from still poses (as
/// wholeBodyDynamics does at start-up): at rest and out of contact the sensor reads
/// f = m g_S + b_f and τ = c × (m g_S) + b_τ, with g_S gravity in the sensor frame, m the
/// hand's mass, c its centre of mass in S and b the sensor's offsets. Linear least squares in
/// (m, b_f), then in (c, b_τ); three or more differently oriented poses determine all ten.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace contactfusion::generators {

/// One still pose: the sensor's orientation in the world and the mean wrench read there.
struct StillPose {
  Eigen::Matrix3d R_WS{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d force_S{Eigen::Vector3d::Zero()};   ///< N, as the driver reports it (applied to the hand)
  Eigen::Vector3d torque_S{Eigen::Vector3d::Zero()};  ///< N·m
};

struct HandInertiaEstimate {
  double mass{0};                                   ///< kg
  Eigen::Vector3d com_S{Eigen::Vector3d::Zero()};   ///< m, in S
  Eigen::Vector3d force_offset{Eigen::Vector3d::Zero()};   ///< N
  Eigen::Vector3d torque_offset{Eigen::Vector3d::Zero()};  ///< N·m
  double force_rms{0}, torque_rms{0};               ///< residuals over the poses (N, N·m)
};

/// @return the estimate, or the reason it is not determined (fewer than three poses, or their
///         gravity directions do not span enough of space). `gravity_W` in m/s².
std::optional<HandInertiaEstimate> EstimateHandInertia(const std::vector<StillPose>& poses, std::string* why,
                                                      const Eigen::Vector3d& gravity_W = Eigen::Vector3d(0, 0, -9.81));

}  // namespace contactfusion::generators
