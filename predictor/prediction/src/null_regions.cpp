#include "contactfusion/prediction/null_regions.hpp"

#include <cmath>

namespace contactfusion::predictor {

void SeenThroughRegion::Update(const generators::DepthImage& image, const Eigen::Isometry3d& X_WC) {
  ++version_;
  X_CW_ = X_WC.inverse();
  width_ = image.width;
  height_ = image.height;
  threshold_.assign(image.depth.size(), 0.0f);
  for (std::size_t i = 0; i < image.depth.size(); ++i) {
    const float z = image.depth[i];
    if (!(z > 0.0f) || !std::isfinite(z)) continue;  // invalid pixel: proves nothing
    threshold_[i] = static_cast<float>(z - (3.0 * AxialSigma(z) + voxel_));
  }
}

bool SeenThroughRegion::Contains(const Eigen::Vector3d& p_W) const {
  if (threshold_.empty()) return false;
  const Eigen::Vector3d p = X_CW_ * p_W;
  if (p.z() <= 0) return false;
  const double u = camera_.fx * p.x() / p.z() + camera_.cx;
  const double v = camera_.fy * p.y() / p.z() + camera_.cy;
  const int x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(v));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
  const float t = threshold_[static_cast<std::size_t>(y) * width_ + x];
  return t > 0.0f && p.z() < t;
}

void VolumeRegion::Refresh(const scene::KinematicsData* data) {
  ++version_;
  for (auto& [box, X_BW] : boxes_) {
    const Eigen::Isometry3d X_WF = box.link && data ? data->X_WL[static_cast<std::size_t>(box.link->value())] : Eigen::Isometry3d::Identity();
    X_BW = (X_WF * box.X_FB).inverse();
  }
  for (auto& [sphere, c_W] : spheres_) {
    const Eigen::Isometry3d X_WF = sphere.link && data ? data->X_WL[static_cast<std::size_t>(sphere.link->value())] : Eigen::Isometry3d::Identity();
    c_W = X_WF * sphere.centre_F;
  }
}

bool VolumeRegion::Contains(const Eigen::Vector3d& p_W) const {
  for (const auto& [box, X_BW] : boxes_)
    if (((X_BW * p_W).cwiseAbs() - box.half_extents).maxCoeff() <= 0) return true;
  for (const auto& [sphere, c_W] : spheres_)
    if ((p_W - c_W).squaredNorm() <= sphere.radius * sphere.radius) return true;
  return false;
}

}  // namespace contactfusion::predictor
