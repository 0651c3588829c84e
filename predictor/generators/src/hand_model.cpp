#include "contactfusion/generators/hand_model.hpp"

#include "contactfusion/common/error.hpp"

namespace contactfusion::generators {

HandModel::HandModel(const scene::Robot& robot, double sample_spacing) : robot_(&robot) {
  CF_THROW_UNLESS(robot.force_torque.has_value(), "HandModel: the robot config has no force_torque sensor");
  sensor_link_ = robot.force_torque->first;
  X_LS_ = robot.force_torque->second;
  const scene::RobotModel& m = robot.model;
  is_hand_.assign(m.links().size(), false);
  samples_.resize(m.links().size());
  for (int l : scene::Subtree(m, sensor_link_)) {
    if (l == sensor_link_) continue;
    links_.push_back(l);
    is_hand_[l] = true;
    samples_[l] = scene::SampleLinkSurface(m, l, sample_spacing);
    mass_ += m.links()[l].mass;
  }
  if (robot.hand_mass) mass_ = *robot.hand_mass;  // the config overrides the URDF inertials
  std::size_t total = 0;
  for (int l : links_) total += samples_[l].size();
  CF_THROW_UNLESS(total > 0, "HandModel: the links beyond '", m.links()[sensor_link_].name, "' have no collision geometry");
  spheres_ = std::make_unique<scene::SphereModel>(m, links_);
  caster_ = std::make_unique<scene::RayCaster>();
  caster_->AddRobot(m, /*visual=*/false, &links_);
}

void HandModel::Update(const scene::KinematicsData& data) {
  spheres_->Update(data);
  caster_->SetRobotPoses(data);
}

Eigen::Isometry3d HandModel::SensorPose(const scene::KinematicsData& data) const { return data.X_WL[sensor_link_] * X_LS_; }

Eigen::Vector3d HandModel::CenterOfMassInSensor(const scene::KinematicsData& data) const {
  if (robot_->hand_mass) return robot_->hand_com_S.value_or(Eigen::Vector3d::Zero());
  if (mass_ <= 0) return Eigen::Vector3d::Zero();
  Eigen::Vector3d c_W = Eigen::Vector3d::Zero();
  for (int l : links_) c_W += robot_->model.links()[l].mass * (data.X_WL[l] * robot_->model.links()[l].com_L);
  return SensorPose(data).inverse() * Eigen::Vector3d(c_W / mass_);
}

Eigen::AlignedBox3d HandModel::Bounds(const scene::KinematicsData& data) const {
  Eigen::AlignedBox3d box;
  for (int l : links_)
    for (const auto& s : samples_[l]) box.extend(data.X_WL[l] * s.p_L);
  return box;
}

}  // namespace contactfusion::generators
