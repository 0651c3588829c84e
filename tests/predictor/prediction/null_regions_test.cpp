#include "contactfusion/prediction/null_regions.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "contactfusion/fusion/integrator.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"

namespace contactfusion::predictor {
namespace {

const scene::Robot& Robot() {
  static const scene::Robot robot = LoadRobot(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin.yaml");
  return robot;
}

TEST(NullRegionsTest, InsideTheRobotDropsHypothesesInTheIntegrator) {
  const scene::Robot& robot = Robot();
  scene::SphereModel spheres(robot.model);
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  spheres.Update(d);
  const Eigen::Isometry3d& X_WP = d.X_WL[*robot.model.FindLink("palm")];
  const Eigen::Vector3d inside = X_WP * Eigen::Vector3d(0, 0, 0.035), outside = X_WP * Eigen::Vector3d(0.08, 0, 0.035);
  auto region = std::make_shared<InsideRobotRegion>(&spheres, 0.005);
  EXPECT_TRUE(region->Contains(inside));
  EXPECT_FALSE(region->Contains(outside));
  fusion::IntegratorSpec spec;
  fusion::SourceSettings s;
  s.type = fusion::HypothesisType::kRegular;
  spec.sources["range"] = s;
  fusion::Integrator integrator(spec);
  integrator.SetNullRegion("inside_robot", region);
  fusion::HypothesisBatch batch;
  batch.source = *integrator.FindSource("range");
  batch.stamp = Timestamp(1);
  batch.hypotheses = {{inside, 0.9, std::nullopt}, {outside, 0.9, std::nullopt}};
  const auto r = integrator.Add(batch);
  EXPECT_EQ(r.rejected[fusion::RejectReason::kInNull], 1u);
  EXPECT_EQ(integrator.space().size(), 1u);
}

TEST(NullRegionsTest, SeenThroughSpaceInFrontOfTheMeasuredDepth) {
  scene::DepthCamera cam;
  cam.width = 320;
  cam.height = 240;
  cam.fx = cam.fy = 262.5;
  cam.cx = 159.5;
  cam.cy = 119.5;
  generators::DepthImage wall;
  wall.width = 320;
  wall.height = 240;
  wall.depth.assign(320 * 240, 1.0f);  // a wall 1 m in front of the camera
  wall.depth[120 * 320 + 160] = 0.0f;  // one invalid pixel
  SeenThroughRegion region(cam, 0.005);
  EXPECT_FALSE(region.Contains({0, 0, 0.5}));  // no image yet: nothing proven
  region.Update(wall, Eigen::Isometry3d::Identity());
  const double margin = 3 * SeenThroughRegion::AxialSigma(1.0) + 0.005;  // 3σ(1 m) + a voxel ≈ 12.6 mm
  EXPECT_TRUE(region.Contains({0.01, 0.01, 0.5}));
  EXPECT_TRUE(region.Contains({0.01, 0.01, 1.0 - margin - 0.001}));
  EXPECT_FALSE(region.Contains({0.01, 0.01, 1.0 - margin + 0.001}));  // within the noise of the wall
  EXPECT_FALSE(region.Contains({0.01, 0.01, 1.1}));  // behind the wall: unseen
  EXPECT_FALSE(region.Contains({0.0019, 0.0019, 0.5}));  // the invalid pixel proves nothing
  EXPECT_FALSE(region.Contains({5, 0, 0.5}));  // outside the image
  EXPECT_FALSE(region.Contains({0, 0, -0.5}));  // behind the camera
}

TEST(NullRegionsTest, VolumesInTheWorldAndOnALink) {
  const scene::Robot& robot = Robot();
  VolumeRegion region;
  VolumeRegion::Box base;
  base.X_FB.translation() = Eigen::Vector3d(0, 0, 0.02);
  base.half_extents = Eigen::Vector3d(0.2, 0.2, 0.05);
  region.Add(base);  // the torso's foot on the floor
  VolumeRegion::Sphere tool;
  tool.link = scene::LinkIndex(*robot.model.FindLink("palm"));
  tool.centre_F = Eigen::Vector3d(0, 0, 0.2);
  tool.radius = 0.03;
  region.Add(tool);
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  region.Update(d);
  EXPECT_TRUE(region.Contains({0.1, -0.1, 0.0}));
  EXPECT_FALSE(region.Contains({0.3, 0, 0.0}));
  const Eigen::Vector3d tool_W = d.X_WL[static_cast<std::size_t>(tool.link->value())] * tool.centre_F;
  EXPECT_TRUE(region.Contains(tool_W));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.model.num_positions());
  q[1] = 1.0;
  scene::ForwardKinematics(robot.model, robot.X_WB, q, &d);
  region.Update(d);
  EXPECT_FALSE(region.Contains(tool_W));  // the volume moved with the link
  EXPECT_TRUE(region.Contains(d.X_WL[static_cast<std::size_t>(tool.link->value())] * tool.centre_F));
}

// Cost per voxel tested (issue 5: ≤ 50 ns), measured here and printed; guarded loosely
// because CI machines are shared.
TEST(NullRegionsTest, CostPerVoxel) {
  const scene::Robot& robot = Robot();
  scene::SphereModel spheres(robot.model);
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  spheres.Update(d);
  InsideRobotRegion inside(&spheres, 0.005);
  SeenThroughRegion seen(*robot.depth_camera, 0.005);
  generators::DepthImage image;
  image.width = 320;
  image.height = 240;
  image.depth.assign(320 * 240, 1.2f);
  seen.Update(image, d.X_WL[robot.depth_camera->link] * robot.depth_camera->X_LC);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> x(0.3, 1.1), y(-0.5, 0.5), z(0.75, 1.4);
  std::vector<Eigen::Vector3d> points(20000);
  for (auto& p : points) p = {x(rng), y(rng), z(rng)};
  auto time = [&](const fusion::NullRegion& r) {
    int hits = 0;
    const auto a = std::chrono::steady_clock::now();
    for (int rep = 0; rep < 5; ++rep)
      for (const auto& p : points) hits += r.Contains(p);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - a).count() / (5.0 * points.size());
    return std::make_pair(ns, hits);
  };
  const auto [inside_ns, inside_hits] = time(inside);
  const auto [seen_ns, seen_hits] = time(seen);
  std::printf("null regions: inside robot %.1f ns/voxel (%d hits), seen through %.1f ns/voxel (%d hits)\n", inside_ns,
              inside_hits, seen_ns, seen_hits);
  EXPECT_LT(seen_ns, 200.0);
  EXPECT_LT(inside_ns, 1000.0);
}

}  // namespace
}  // namespace contactfusion::predictor
