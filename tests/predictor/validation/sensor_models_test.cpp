// SensorModels: the contract's noise statistics (predictor/validation/README.md "Sensors"), within
// sampling error.
#include "contactfusion/validation/sensor_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/ray_caster.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kDir = CONTACTFUSION_SOURCE_DIR "/config/";

TEST(SensorModels, WrenchAndEncoderNoiseHaveTheContractsSigma) {
  const scene::Robot robot = LoadRobot(kDir + "robots/builtin.yaml");
  const auto objects = LoadObjects(kDir + "scenes/builtin_objects.yaml");
  scene::SimulatedWorld world(robot, objects);  // at rest at q = 0, out of contact
  SensorNoiseConfig config;
  config.force_bias_drift = 0;  // white noise alone first
  SensorModels sensors(world, config, 7);
  const scene::SimWrench truth = world.SensorWrench();
  const int n = 4000;
  double f2 = 0, t2 = 0, q2 = 0;
  std::vector<std::string> names;
  std::vector<double> q;
  for (int i = 0; i < n; ++i) {
    const generators::WrenchReading r = sensors.Wrench(Timestamp(i), 0.001);
    f2 += (r.force_S - truth.force).squaredNorm() / 3;
    t2 += (r.torque_S - truth.torque).squaredNorm() / 3;
    sensors.Encoders(&names, &q);
    for (int j = 0; j < robot.model.num_positions(); ++j) q2 += (q[j] - world.q()[j]) * (q[j] - world.q()[j]) / robot.model.num_positions();
  }
  // σ estimated from 12,000 samples: relative error ≈ 1/√(2·12000) ≈ 0.7 %; 5 % is generous.
  EXPECT_NEAR(std::sqrt(f2 / n), 0.2, 0.01);
  EXPECT_NEAR(std::sqrt(t2 / n), 0.01, 0.0005);
  EXPECT_NEAR(std::sqrt(q2 / n), 0.001, 0.00005);

  // The bias walk: after 1 s at 0.05 N/√s each axis has drifted with σ = 0.05 N.
  config.force_bias_drift = 0.05;
  config.force_sigma = 0;
  double b2 = 0;
  const int walks = 300;
  for (int w = 0; w < walks; ++w) {
    SensorModels drift(world, config, 100 + w);
    generators::WrenchReading r;
    for (int i = 0; i < 1000; ++i) r = drift.Wrench(Timestamp(i), 0.001);
    b2 += (r.force_S - truth.force).squaredNorm() / 3;
  }
  EXPECT_NEAR(std::sqrt(b2 / walks), 0.05, 0.005);
}

TEST(SensorModels, KinectModelsFollowNguyen2012) {
  EXPECT_NEAR(KinectAxialSigma(0.4), 0.0012, 1e-12);
  EXPECT_NEAR(KinectAxialSigma(1.4), 0.0012 + 0.0019, 1e-12);
  EXPECT_NEAR(KinectQuantisationStep(1.0), 2.85e-3, 1e-12);
  EXPECT_NEAR(KinectQuantisationStep(2.0), 4 * 2.85e-3, 1e-12);
}

TEST(SensorModels, DepthImageSeesTheSceneWithNoiseAndQuantisation) {
  const scene::Robot robot = LoadRobot(kDir + "robots/builtin.yaml");
  const auto objects = LoadObjects(kDir + "scenes/builtin_objects.yaml");
  scene::SimulatedWorld world(robot, objects);
  SensorModels sensors(world, {}, 3);
  const generators::DepthImage a = sensors.Depth(Timestamp(1)), b = sensors.Depth(Timestamp(2));
  ASSERT_EQ(a.depth.size(), 320u * 240u);
  int valid = 0, differ = 0;
  std::vector<float> band;
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    if (a.depth[i] <= 0 || b.depth[i] <= 0) continue;
    ++valid;
    band.push_back(a.depth[i]);
    if (a.depth[i] != b.depth[i]) ++differ;
  }
  EXPECT_GT(valid, 20000) << "the head camera sees the table and the objects";
  // Disparity quantisation: every depth is C / k for an integer disparity level k, so
  // neighbouring depths are 2.85e-3 z² apart.
  ASSERT_GT(band.size(), 1000u);
  const double C = 1.0 / 2.85e-3;
  for (float z : band) EXPECT_NEAR(C / z, std::round(C / z), 1e-3) << z << " m";
  EXPECT_NEAR(KinectQuantise(1.0) - KinectQuantise(1.0 - 2.85e-3), 2.85e-3, 2e-5);
}

// No depth where the surface is seen at more than 75° incidence (the projector's pattern is
// lost): checked per pixel against an exact cast of the same ray (no lateral jitter here).
TEST(SensorModels, DepthIsInvalidBeyondTheMaximumIncidence) {
  const scene::Robot robot = LoadRobot(kDir + "robots/builtin.yaml");
  const auto objects = LoadObjects(kDir + "scenes/builtin_objects.yaml");
  scene::SimulatedWorld world(robot, objects);
  SensorNoiseConfig still;
  still.depth_lateral_px = 0;
  SensorModels sensors(world, still, 5);
  const generators::DepthImage image = sensors.Depth(Timestamp(1));
  scene::RayCaster caster;
  caster.AddRobot(robot.model);
  for (const scene::SceneObject& o : objects) caster.AddObject(o.name, o.shapes, o.X_WO);
  caster.SetRobotPoses(world.kinematics());
  const scene::DepthCamera& cam = *robot.depth_camera;
  const Eigen::Isometry3d X_WC = world.kinematics().X_WL[cam.link] * cam.X_LC;
  int grazing = 0, grazing_valid = 0, facing = 0, facing_valid = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dir_W = X_WC.linear() * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const scene::RayHit h = caster.Cast(X_WC.translation(), X_WC.translation() + 5.0 * dir_W);
      if (!h.hit) continue;
      const double incidence = std::acos(std::clamp(-dir_W.normalized().dot(h.n_W), -1.0, 1.0)) * 180 / M_PI;
      const bool valid = image.depth[static_cast<std::size_t>(v * cam.width + u)] > 0;
      if (incidence > 76) {
        ++grazing;
        grazing_valid += valid;
      } else if (incidence < 74) {
        ++facing;
        facing_valid += valid;
      }
    }
  EXPECT_GT(grazing, 100) << "object sides and the cylinder's silhouette are seen grazing";
  EXPECT_EQ(grazing_valid, 0);
  EXPECT_GT(facing, 20000);
  EXPECT_EQ(facing_valid, facing);
}

// Lateral noise (0.8 px σ of the ray jitter): between two images of a still scene, pixels at
// silhouettes flip between the object and what lies behind it; without it only the axial
// noise (millimetres) differs.
TEST(SensorModels, LateralJitterFlipsPixelsAtSilhouettes) {
  const scene::Robot robot = LoadRobot(kDir + "robots/builtin.yaml");
  const auto objects = LoadObjects(kDir + "scenes/builtin_objects.yaml");
  scene::SimulatedWorld world(robot, objects);
  auto flips = [&](double lateral_px) {
    SensorNoiseConfig c;
    c.depth_lateral_px = lateral_px;
    SensorModels sensors(world, c, 9);
    const generators::DepthImage a = sensors.Depth(Timestamp(1)), b = sensors.Depth(Timestamp(2));
    int n = 0;
    for (std::size_t i = 0; i < a.depth.size(); ++i)
      if (a.depth[i] > 0 && b.depth[i] > 0 && std::abs(a.depth[i] - b.depth[i]) > 0.05) ++n;  // 5 cm: not axial noise
    return n;
  };
  const int without = flips(0.0), with = flips(0.8);
  EXPECT_EQ(without, 0);
  EXPECT_GT(with, 100) << "the silhouettes of three objects, a few hundred pixels long";
  std::printf("pixels flipping by > 5 cm between two images: %d with 0.8 px jitter, %d without\n", with, without);
}

}  // namespace
}  // namespace contactfusion::predictor
