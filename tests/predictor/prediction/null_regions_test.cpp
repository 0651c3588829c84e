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

// Both robot regions answer over a whole workspace of points (their cost per voxel is measured
// by contactfusion_generators_bench, BM_Null*: timings belong in benchmarks, not tests).
TEST(NullRegionsTest, AnswerOverTheWorkspace) {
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
  auto hits = [&](const fusion::NullRegion& r) {
    int n = 0;
    for (const auto& p : points) n += r.Contains(p);
    return n;
  };
  // A wall of depth 1.2 m: the camera sees through the space in front of it, not behind it.
  const int seen_hits = hits(seen);
  EXPECT_GT(seen_hits, 0);
  EXPECT_LT(seen_hits, static_cast<int>(points.size()));
  // The arm at rest is outside this box of points; the palm's own centre is inside it.
  EXPECT_LT(hits(inside), static_cast<int>(points.size()) / 2);
  EXPECT_TRUE(inside.Contains(d.X_WL[static_cast<std::size_t>(*robot.model.FindLink("palm"))] * Eigen::Vector3d(0, 0, 0.02)));
}

}  // namespace
}  // namespace contactfusion::predictor
