#include "contactfusion/generators/range_generator.hpp"

#include <cmath>

#include "contactfusion/common/error.hpp"
#include "contactfusion/fusion/likelihood.hpp"

namespace contactfusion::generators {

RangeGenerator::RangeGenerator(const scene::Robot& robot, const scene::SphereModel* robot_spheres,
                               const RangeConfig& config, const fusion::VoxelGrid& grid)
    : robot_(&robot), spheres_(robot_spheres), config_(config), builder_(grid) {
  CF_THROW_UNLESS(robot.depth_camera.has_value(), "RangeGenerator: the robot config has no depth_camera");
  CF_THROW_UNLESS((config.workspace_max.array() > config.workspace_min.array()).all(),
                  "RangeGenerator: workspace_max must exceed workspace_min on every axis");
  CF_THROW_UNLESS(config.stride >= 1, "RangeGenerator: stride must be >= 1");
  dims_ = ((config.workspace_max - config.workspace_min) / cell_).array().ceil().cast<int>();
  near_.assign(static_cast<std::size_t>(dims_.prod()), 0);
}

// Marks the coarse cells that a link's sphere bounds (inflated by the near distance) reach,
// so most points far from the robot skip the sphere query.
void RangeGenerator::MarkNearRobot(const scene::KinematicsData& data) {
  std::fill(near_.begin(), near_.end(), 0);
  const double reach = config_.near_distance + config_.robot_margin;
  for (std::size_t l = 0; l < robot_->model.links().size(); ++l) {
    const auto& spheres = spheres_->spheres(static_cast<int>(l));
    if (spheres.empty()) continue;
    Eigen::AlignedBox3d box_L;
    for (const auto& s : spheres) {
      box_L.extend(s.c_L + Eigen::Vector3d::Constant(s.radius + reach));
      box_L.extend(s.c_L - Eigen::Vector3d::Constant(s.radius + reach));
    }
    Eigen::AlignedBox3d box_W;
    for (int c = 0; c < 8; ++c) box_W.extend(data.X_WL[l] * box_L.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    const Eigen::Vector3i lo = ((box_W.min() - config_.workspace_min) / cell_).array().floor().cast<int>().max(0);
    const Eigen::Vector3i hi = ((box_W.max() - config_.workspace_min) / cell_).array().floor().cast<int>().min(dims_.array() - 1);
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) near_[static_cast<std::size_t>((x * dims_.y() + y) * dims_.z() + z)] = 1;
  }
}

std::optional<std::string> RangeGenerator::Generate(const DepthImage& image, const scene::KinematicsData& data,
                                                    fusion::HypothesisBatch* batch) {
  batch->hypotheses.clear();
  batch->stamp = image.stamp;
  batch->type = fusion::HypothesisType::kRegular;
  stats_ = {};
  const scene::DepthCamera& cam = *robot_->depth_camera;
  if (image.width != cam.width || image.height != cam.height ||
      image.depth.size() != static_cast<std::size_t>(image.width) * image.height)
    return "image_size: got " + std::to_string(image.width) + "x" + std::to_string(image.height) + " with " +
           std::to_string(image.depth.size()) + " values, expected " + std::to_string(cam.width) + "x" +
           std::to_string(cam.height);
  const Eigen::Isometry3d X_WC = cam.link < 0 ? cam.X_LC : Eigen::Isometry3d(data.X_WL[cam.link] * cam.X_LC);
  MarkNearRobot(data);
  builder_.Clear();
  const Eigen::AlignedBox3d workspace(config_.workspace_min, config_.workspace_max);
  for (int v = 0; v < image.height; v += config_.stride)
    for (int u = 0; u < image.width; u += config_.stride) {
      const float z = image.depth[static_cast<std::size_t>(v) * image.width + u];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      ++stats_.valid;
      const Eigen::Vector3d p_C((u - cam.cx) * z / cam.fx, (v - cam.cy) * z / cam.fy, z);
      const Eigen::Vector3d p_W = X_WC * p_C;
      if (!workspace.contains(p_W)) continue;
      ++stats_.in_workspace;
      const Eigen::Vector3i c = ((p_W - config_.workspace_min) / cell_).array().floor().cast<int>().min(dims_.array() - 1);
      if (!near_[static_cast<std::size_t>((c.x() * dims_.y() + c.y()) * dims_.z() + c.z())]) continue;
      const double d = spheres_->SignedDistance(p_W, config_.near_distance);
      if (d <= config_.robot_margin) {
        ++stats_.robot;  // explained by the robot
        continue;
      }
      if (d >= config_.near_distance) continue;
      ++stats_.near_object;
      const double p = fusion::DistanceLikelihood(d, config_.lambda);
      if (fusion::KeepLikelihood(p, config_.drop)) builder_.Add(p_W, p);
    }
  builder_.Build(/*single_contact=*/false, config_.drop, &batch->hypotheses);
  return std::nullopt;
}

}  // namespace contactfusion::generators
