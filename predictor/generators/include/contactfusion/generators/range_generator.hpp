#pragma once
/// @file
/// Range (depth camera) hypothesis generator (paper §V-D; multi-contact, Eq. 5): the depth
/// image is back-projected, cut to the workspace box, the points explained by the robot (its
/// sphere model plus a margin) are removed, and object points near the robot surface give
/// hypotheses there with p = λ² / (λ² + d²), d their distance to the robot, p ≤ 0.01 dropped.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "contactfusion/common/refusal.hpp"
#include "contactfusion/common/timestamp.hpp"
#include "contactfusion/fusion/types.hpp"
#include "contactfusion/generators/batch_builder.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/scene/sphere_model.hpp"

namespace contactfusion::generators {

/// A depth image: float metres along the optical axis, row-major from the top; 0 or NaN
/// marks an invalid pixel (predictor/generators/README.md "Input conventions").
struct DepthImage {
  Timestamp stamp;
  int width{0}, height{0};
  std::vector<float> depth;
};

struct RangeConfig {
  Eigen::Vector3d workspace_min{0.2, -0.7, 0.7};  ///< world box kept (m)
  Eigen::Vector3d workspace_max{1.3, 0.7, 1.8};
  double robot_margin{0.01};   ///< points this close to the robot's spheres are the robot (m)
  double near_distance{0.05};  ///< object points closer than this to the robot give hypotheses (m)
  double lambda{0.01};         ///< Eq. (5): distance at which p = 0.5 (m), the paper's value
  double drop{0.01};           ///< hypotheses with p ≤ drop are left out (the paper's value)
  int stride{1};               ///< use every stride-th pixel in each direction
  /// Also keep every scene_point_stride-th pixel (each direction) that is in the workspace and
  /// not the robot, near the robot or not: what the camera sees of the scene, for the
  /// predictor's object-pose posterior (scene_points()). 0: none.
  int scene_point_stride{4};
  /// The paper's object-motion cue: point-to-point ICP between consecutive clouds of the
  /// object points near the hand; motion along the hand's direction raises the likelihoods.
  bool object_motion{false};
  double motion_radius{0.15};     ///< object points this close to the robot enter the ICP (m)
  double motion_threshold{0.002};  ///< translation that counts as motion (m)
  double motion_boost{0.5};       ///< p ← 1 − (1 − p)(1 − boost) when the object moves with the hand
};

class RangeGenerator {
 public:
  /// `robot_spheres`: the whole robot's sphere model, moved by the caller to the image's
  /// configuration before Generate. @pre the robot config has a depth camera; both outlive
  /// the generator.
  RangeGenerator(const scene::Robot& robot, const scene::SphereModel* robot_spheres, const RangeConfig& config,
                 const fusion::VoxelGrid& grid);

  /// @return a reason (image size differs from the camera's, no camera), nothing emitted.
  /// `hand_velocity_W` (m/s), when known, lets the object-motion cue compare directions.
  std::optional<Refusal> Generate(const DepthImage& image, const scene::KinematicsData& data,
                                      fusion::HypothesisBatch* batch,
                                      const std::optional<Eigen::Vector3d>& hand_velocity_W = std::nullopt);

  /// Counts of the last image, for tests and logs.
  struct Stats {
    int valid{0}, in_workspace{0}, robot{0}, near_object{0};
    Eigen::Vector3d object_motion{Eigen::Vector3d::Zero()};  ///< ICP displacement of the object points (m)
    bool motion_boosted{false};
  };
  const Stats& stats() const { return stats_; }
  /// The last image's scene points (RangeConfig::scene_point_stride), world frame.
  const std::vector<Eigen::Vector3d>& scene_points() const { return scene_points_; }

 private:
  void MarkNearRobot(const scene::KinematicsData& data);

  const scene::Robot* robot_;
  const scene::SphereModel* spheres_;
  RangeConfig config_;
  BatchBuilder builder_;
  Stats stats_;
  // Coarse occupancy over the workspace box: cells within reach of some link's spheres.
  double cell_{0.02};
  Eigen::Vector3i dims_{0, 0, 0};
  std::vector<std::uint8_t> near_;
  std::vector<Eigen::Vector3d> previous_cloud_, cloud_;  // object points near the robot
  std::vector<Eigen::Vector3d> scene_points_;
};

/// Point-to-point ICP: the rigid transform taking `source` onto `target` (nearest neighbours
/// within `max_distance`, `iterations` rounds, Umeyama's closed form per round).
Eigen::Isometry3d IcpPointToPoint(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                                  double max_distance, int iterations);

}  // namespace contactfusion::generators
