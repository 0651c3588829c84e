#pragma once
/// @file
/// The expensive half of a depth image (range hypotheses, Eq. 5: some milliseconds per image),
/// split from the cheap half so a server can compute it on another thread while the 1 kHz
/// cycles go on. It has its own range generator and robot spheres, placed with the kinematics
/// handed in (a copy taken where the image entered the stream), so it shares nothing mutable
/// with the fusion thread. One image at a time, in stream order.

#include <memory>
#include <optional>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/sphere_model.hpp"

namespace contactfusion::predictor {

/// An image's range hypotheses, ready to hand to the service (PredictionService::CommitDepth).
struct PreparedDepth {
  fusion::HypothesisBatch batch;
  std::vector<Eigen::Vector3d> scene_points;  ///< the camera's points of the scene (world)
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};  ///< the camera where the image was taken
  std::optional<Refusal> refusal;             ///< the image was refused: nothing else is set
};

class DepthPreparer {
 public:
  /// @pre `robot` (with a depth camera) outlives the preparer.
  DepthPreparer(const scene::Robot& robot, const generators::RangeConfig& config, const fusion::VoxelGrid& grid);
  /// Into `out` (its storage reused). Thread-compatible: one call at a time; reads nothing of
  /// the service.
  void Prepare(const generators::DepthImage& image, const scene::KinematicsData& kinematics, PreparedDepth* out);

 private:
  const scene::Robot* robot_;
  scene::SphereModel spheres_;
  generators::RangeGenerator range_;
};

}  // namespace contactfusion::predictor
