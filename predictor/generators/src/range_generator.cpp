#include "contactfusion/generators/range_generator.hpp"

#include <cmath>
#include <unordered_map>

#include <Eigen/Geometry>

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
  const double reach =
      (config_.object_motion ? std::max(config_.near_distance, config_.motion_radius) : config_.near_distance) +
      config_.robot_margin;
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

Eigen::Isometry3d IcpPointToPoint(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                                  double max_distance, int iterations) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (source.size() < 3 || target.size() < 3) return X;
  // Target points in a hash grid of cell max_distance: neighbours are in the 27 cells around.
  const double h = max_distance;
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto key = [&](const Eigen::Vector3i& c) {
    return (std::uint64_t(std::uint32_t(c.x() + (1 << 20))) << 42) | (std::uint64_t(std::uint32_t(c.y() + (1 << 20))) << 21) |
           std::uint64_t(std::uint32_t(c.z() + (1 << 20)));
  };
  for (int i = 0; i < static_cast<int>(target.size()); ++i)
    grid[key((target[i] / h).array().floor().cast<int>())].push_back(i);
  for (int it = 0; it < iterations; ++it) {
    std::vector<Eigen::Vector3d> a, b;
    for (const auto& p : source) {
      const Eigen::Vector3d q = X * p;
      const Eigen::Vector3i c = (q / h).array().floor().cast<int>();
      double best = max_distance * max_distance;
      int match = -1;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto cell = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
            if (cell == grid.end()) continue;
            for (int j : cell->second) {
              const double d2 = (target[j] - q).squaredNorm();
              if (d2 < best) {
                best = d2;
                match = j;
              }
            }
          }
      if (match < 0) continue;
      a.push_back(q);
      b.push_back(target[match]);
    }
    if (a.size() < 3) break;
    Eigen::Matrix3Xd A(3, a.size()), B(3, b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      A.col(static_cast<Eigen::Index>(i)) = a[i];
      B.col(static_cast<Eigen::Index>(i)) = b[i];
    }
    const Eigen::Matrix4d step = Eigen::umeyama(A, B, /*with_scaling=*/false);
    X = Eigen::Isometry3d(step) * X;
    if (step.topRightCorner<3, 1>().norm() < 1e-6) break;
  }
  return X;
}

std::optional<Refusal> RangeGenerator::Generate(const DepthImage& image, const scene::KinematicsData& data,
                                                    fusion::HypothesisBatch* batch,
                                                    const std::optional<Eigen::Vector3d>& hand_velocity_W) {
  batch->hypotheses.clear();
  batch->stamp = image.stamp;
  batch->type = fusion::HypothesisType::kRegular;
  stats_ = {};
  const scene::DepthCamera& cam = *robot_->depth_camera;
  if (image.width != cam.width || image.height != cam.height ||
      image.depth.size() != static_cast<std::size_t>(image.width) * image.height)
    return Refusal{RefusalKind::kWrongSize, "image_size: got " + std::to_string(image.width) + "x" + std::to_string(image.height) + " with " +
           std::to_string(image.depth.size()) + " values, expected " + std::to_string(cam.width) + "x" +
           std::to_string(cam.height)};
  const Eigen::Isometry3d X_WC = cam.link < 0 ? cam.X_LC : Eigen::Isometry3d(data.X_WL[cam.link] * cam.X_LC);
  MarkNearRobot(data);
  builder_.Clear();
  cloud_.clear();
  scene_points_.clear();
  const int scene_stride = config_.scene_point_stride;
  const double query_reach = config_.object_motion ? std::max(config_.near_distance, config_.motion_radius) : config_.near_distance;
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
      const bool scene_point = scene_stride > 0 && u % scene_stride == 0 && v % scene_stride == 0;
      const Eigen::Vector3i c = ((p_W - config_.workspace_min) / cell_).array().floor().cast<int>().min(dims_.array() - 1);
      if (!near_[static_cast<std::size_t>((c.x() * dims_.y() + c.y()) * dims_.z() + c.z())]) {
        if (scene_point) scene_points_.push_back(p_W);  // far from the robot: not the robot
        continue;
      }
      const double d = spheres_->SignedDistance(p_W, query_reach);
      if (d <= config_.robot_margin) {
        ++stats_.robot;  // explained by the robot
        continue;
      }
      if (scene_point) scene_points_.push_back(p_W);
      if (config_.object_motion && d < config_.motion_radius) cloud_.push_back(p_W);
      if (d >= config_.near_distance) continue;
      ++stats_.near_object;
      const double p = fusion::DistanceLikelihood(d, config_.lambda);
      if (fusion::KeepLikelihood(p, config_.drop)) builder_.Add(p_W, p);
    }
  builder_.Build(/*single_contact=*/false, config_.drop, &batch->hypotheses);
  if (config_.object_motion) {
    // The object-motion cue: did the object points near the hand move along the hand?
    if (!previous_cloud_.empty() && !cloud_.empty()) {
      const Eigen::Isometry3d X = IcpPointToPoint(previous_cloud_, cloud_, 0.02, 15);
      // The object's displacement is that of its points' centroid (X's translation is the
      // world origin's, which a small rotation makes large).
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& p : previous_cloud_) c += p;
      c /= static_cast<double>(previous_cloud_.size());
      const Eigen::Vector3d motion = X * c - c;
      stats_.object_motion = motion;
      const double moved = motion.norm();
      const bool along_hand = hand_velocity_W && hand_velocity_W->norm() > 0 &&
                              motion.dot(hand_velocity_W->normalized()) > std::cos(M_PI / 4) * moved;
      if (moved >= config_.motion_threshold && along_hand) {
        stats_.motion_boosted = true;
        for (auto& h : batch->hypotheses) h.likelihood = 1.0 - (1.0 - h.likelihood) * (1.0 - config_.motion_boost);
      }
    }
    previous_cloud_.swap(cloud_);
  }
  return std::nullopt;
}

}  // namespace contactfusion::generators
