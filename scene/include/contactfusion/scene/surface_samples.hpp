#pragma once
/// @file
/// Points on a link's collision surface with their outward normals, in the link frame, at a
/// chosen spacing: where generators put hypotheses "on the hand surface".

#include <Eigen/Core>

#include <vector>

#include "contactfusion/scene/robot_model.hpp"

namespace contactfusion::scene {

struct SurfacePoint {
  Eigen::Vector3d p_L{Eigen::Vector3d::Zero()};
  Eigen::Vector3d n_L{Eigen::Vector3d::UnitZ()};  ///< outward unit normal
};

/// Samples every collision shape of `link` with at most `spacing` between neighbours (m).
/// Meshes: triangle grids, normals from the winding. Points inside another shape of the
/// same link are dropped (they are not on the link's surface).
std::vector<SurfacePoint> SampleLinkSurface(const RobotModel& model, int link, double spacing);

/// Links in the subtree rooted at `link` (it included), e.g. the hand beyond the F/T sensor.
std::vector<int> Subtree(const RobotModel& model, int link);

}  // namespace contactfusion::scene
