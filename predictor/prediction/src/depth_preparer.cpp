#include "contactfusion/prediction/depth_preparer.hpp"

namespace contactfusion::predictor {

DepthPreparer::DepthPreparer(const scene::Robot& robot, const generators::RangeConfig& config, const fusion::VoxelGrid& grid)
    : robot_(&robot), spheres_(robot.model), range_(robot, &spheres_, config, grid) {}

void DepthPreparer::Prepare(const generators::DepthImage& image, const scene::KinematicsData& kinematics, PreparedDepth* out) {
  out->refusal.reset();
  spheres_.Update(kinematics);
  if (auto e = range_.Generate(image, kinematics, &out->batch)) {
    out->refusal = std::move(e);
    return;
  }
  out->scene_points = range_.scene_points();
  const scene::DepthCamera& cam = *robot_->depth_camera;
  out->X_WC = cam.link < 0 ? cam.X_LC : Eigen::Isometry3d(kinematics.X_WL[cam.link] * cam.X_LC);
}

}  // namespace contactfusion::predictor
