#pragma once
/// @file
/// What the generators know about the hand: the links beyond the wrist F/T sensor, their
/// surface samples, a hand-only sphere model and ray caster, mass and centre of mass.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "contactfusion/scene/kinematics.hpp"
#include "contactfusion/scene/ray_caster.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/scene/sphere_model.hpp"
#include "contactfusion/scene/surface_samples.hpp"

namespace contactfusion::generators {

class HandModel {
 public:
  /// The hand = the links distal to the F/T sensor's link (the sensor link itself excluded).
  /// `sample_spacing`: surface sample spacing (m), e.g. the voxel size.
  /// @throws LoadError if the robot has no F/T sensor or the hand has no geometry.
  HandModel(const scene::Robot& robot, double sample_spacing);

  const scene::Robot& robot() const { return *robot_; }
  const std::vector<int>& links() const { return links_; }
  bool IsHandLink(int link) const { return link >= 0 && link < static_cast<int>(is_hand_.size()) && is_hand_[link]; }
  /// Surface samples of a hand link (its frame).
  const std::vector<scene::SurfacePoint>& samples(int link) const { return samples_.at(link); }
  /// kg: the robot config's hand_mass, else the URDF inertials of the hand's links.
  double total_mass() const { return mass_; }
  /// True when mass and centre of mass come from the robot config, not the URDF.
  bool mass_from_config() const { return robot_->hand_mass.has_value(); }

  /// Moves the hand's sphere model and ray caster to `data`. Not thread-safe.
  void Update(const scene::KinematicsData& data);
  const scene::SphereModel& spheres() const { return *spheres_; }
  const scene::RayCaster& caster() const { return *caster_; }

  /// Pose of the F/T sensor frame S in the world.
  Eigen::Isometry3d SensorPose(const scene::KinematicsData& data) const;
  /// Centre of mass of the hand in S (m), at the configuration of `data`.
  Eigen::Vector3d CenterOfMassInSensor(const scene::KinematicsData& data) const;
  /// World-frame bounds of the hand's surface samples at `data`.
  Eigen::AlignedBox3d Bounds(const scene::KinematicsData& data) const;

 private:
  const scene::Robot* robot_;
  int sensor_link_;
  Eigen::Isometry3d X_LS_;
  std::vector<int> links_;
  std::vector<bool> is_hand_;
  std::vector<std::vector<scene::SurfacePoint>> samples_;
  double mass_{0};
  std::unique_ptr<scene::SphereModel> spheres_;
  std::unique_ptr<scene::RayCaster> caster_;
};

}  // namespace contactfusion::generators
