#include "contactfusion/generators/finger_pose_generator.hpp"

#include <cmath>

namespace contactfusion::generators {

FingerPoseGenerator::FingerPoseGenerator(const scene::Robot& robot, const FingerPoseConfig& config,
                                         const fusion::VoxelGrid& grid)
    : robot_(&robot), config_(config), builder_(grid) {
  for (const auto& [joint, stiffness] : robot.compliant_joints) {
    const scene::Joint& j = robot.model.joints()[joint];
    fingers_.push_back({joint, j.q_index, j.child_link, scene::SampleLinkSurface(robot.model, j.child_link, grid.voxel_size() / 2)});
  }
}

void FingerPoseGenerator::Reset(const scene::KinematicsData& data) {
  for (Finger& f : fingers_) f.reference = f.reference_sum = data.q[f.q_index];
  has_reference_ = true;
  reference_start_.reset();
  reference_readings_ = 1;
}

std::optional<Refusal> FingerPoseGenerator::Generate(Timestamp stamp, const scene::KinematicsData& data,
                                                         fusion::HypothesisBatch* batch) {
  batch->hypotheses.clear();
  batch->stamp = stamp;
  batch->type = fusion::HypothesisType::kRegular;
  if (!data.q.allFinite()) return Refusal{RefusalKind::kNotFinite, "nan: joint positions are not finite"};
  if (!has_reference_) Reset(data);
  if (!reference_start_) reference_start_ = stamp;
  if (stamp >= *reference_start_ && !Elapsed(*reference_start_, stamp, DurationFromSeconds(config_.reference_window))) {
    ++reference_readings_;
    for (Finger& f : fingers_) {
      f.reference_sum += data.q[f.q_index];
      f.reference = f.reference_sum / reference_readings_;
    }
  }
  for (const Finger& f : fingers_) {
    const double deflection = data.q[f.q_index] - f.reference;
    if (std::abs(deflection) < config_.deflection_threshold) continue;
    // A push −c n at p (into the surface) turns the joint by (p − o) × (−n) · a: it must have
    // the sign of the deflection.
    const scene::Joint& j = robot_->model.joints()[f.joint];
    const Eigen::Isometry3d& X_WC = data.X_WL[j.child_link];
    const Eigen::Vector3d axis_W = X_WC.linear() * j.axis;
    const Eigen::Vector3d origin_W = X_WC.translation();
    builder_.Clear();
    for (const auto& s : f.samples) {
      const Eigen::Vector3d p = X_WC * s.p_L, n = X_WC.linear() * s.n_L;
      if ((p - origin_W).cross(-n).dot(axis_W) * deflection <= 0) continue;
      builder_.Add(p, 1.0);
    }
    builder_.Build(/*single_contact=*/true, 0.0, &scratch_);  // Σ p = 1 for this finger
    batch->hypotheses.insert(batch->hypotheses.end(), scratch_.begin(), scratch_.end());
  }
  return std::nullopt;
}

}  // namespace contactfusion::generators
