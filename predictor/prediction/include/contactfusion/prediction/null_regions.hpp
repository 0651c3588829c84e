#pragma once
/// @file
/// Null regions from the scene (fusion/README.md "Null"): where the mirror proves contact impossible
/// or benign. Each is a fusion::NullRegion predicate, applied by the integrator to incoming
/// and stored entries without materialising voxels.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "contactfusion/fusion/null_region.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/scene/indices.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/scene/sphere_model.hpp"

namespace contactfusion::predictor {

/// Inside the robot's links: the sphere model shrunk by `margin` (m).
class InsideRobotRegion final : public fusion::NullRegion {
 public:
  /// @pre `spheres` outlives the region and is moved by its owner (SphereModel::Update),
  /// who calls Moved() whenever stored entries should be re-checked against the new pose.
  InsideRobotRegion(const scene::SphereModel* spheres, double margin) : spheres_(spheres), margin_(margin) {}
  bool Contains(const Eigen::Vector3d& p_W) const override { return spheres_->Contains(p_W, margin_); }
  std::uint64_t version() const override { return version_; }
  void Moved() { ++version_; }

 private:
  const scene::SphereModel* spheres_;
  double margin_;
  std::uint64_t version_{0};
};

/// Space the latest depth image sees through: a point projected into the image lies in
/// front of the measured depth by more than 3σ(z) + one voxel, with the Kinect-v1 axial
/// model σ(z) = 0.0012 + 0.0019 (z − 0.4)² (the depth camera model of predictor/validation/README.md).
class SeenThroughRegion final : public fusion::NullRegion {
 public:
  SeenThroughRegion(const scene::DepthCamera& camera, double voxel_size) : camera_(camera), voxel_(voxel_size) {}
  /// The image and the camera pose it was taken from (world frame).
  void Update(const generators::DepthImage& image, const Eigen::Isometry3d& X_WC);
  bool Contains(const Eigen::Vector3d& p_W) const override;
  std::uint64_t version() const override { return version_; }
  static double AxialSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

 private:
  scene::DepthCamera camera_;
  double voxel_;
  Eigen::Isometry3d X_CW_{Eigen::Isometry3d::Identity()};
  std::vector<float> threshold_;  // per pixel: measured depth − (3σ + voxel); 0 = never
  int width_{0}, height_{0};
  std::uint64_t version_{0};
};

/// Configured volumes for permanent, benign contacts (e.g. the robot base on the table):
/// boxes and spheres in the world or in a link frame (moved by Update).
class VolumeRegion final : public fusion::NullRegion {
 public:
  struct Box {
    std::optional<scene::LinkIndex> link;  ///< none: world frame
    Eigen::Isometry3d X_FB{Eigen::Isometry3d::Identity()};  ///< box centre pose in its frame
    Eigen::Vector3d half_extents{Eigen::Vector3d::Zero()};
  };
  struct Sphere {
    std::optional<scene::LinkIndex> link;  ///< none: world frame
    Eigen::Vector3d centre_F{Eigen::Vector3d::Zero()};
    double radius{0};
  };
  void Add(const Box& box) { boxes_.push_back({box, Eigen::Isometry3d::Identity()}); Refresh(nullptr); }
  void Add(const Sphere& sphere) { spheres_.push_back({sphere, Eigen::Vector3d::Zero()}); Refresh(nullptr); }
  /// Moves link-frame volumes to the poses of `data`.
  void Update(const scene::KinematicsData& data) { Refresh(&data); }
  bool Contains(const Eigen::Vector3d& p_W) const override;
  std::uint64_t version() const override { return version_; }

 private:
  void Refresh(const scene::KinematicsData* data);
  std::uint64_t version_{0};
  std::vector<std::pair<Box, Eigen::Isometry3d>> boxes_;   // with X_BW
  std::vector<std::pair<Sphere, Eigen::Vector3d>> spheres_;  // with the centre in W
};

}  // namespace contactfusion::predictor
