#include "contactfusion/generators/range_generator.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "contactfusion/scene/collision_world.hpp"
#include "contactfusion/scene/object_config.hpp"
#include "contactfusion/scene/scene_renderer.hpp"
#include "predictor/generators/generator_test_helpers.hpp"

namespace contactfusion::generators {
namespace {

using test::BuiltinRobot;
using test::Centroid;
using test::ReadyPose;

// A depth image of the robot (and an optional plate) from the robot's own depth camera,
// rendered by ray casting: depth along the optical axis, 0 where nothing is hit.
DepthImage Depth(const scene::Robot& robot, const scene::KinematicsData& d, const std::vector<scene::SceneObject>& objects) {
  scene::RayCaster caster;
  caster.AddRobot(robot.model);
  caster.SetRobotPoses(d);
  for (const auto& o : objects) caster.AddObject(o.name, o.shapes, o.X_WO);
  const auto& cam = *robot.depth_camera;
  const Eigen::Isometry3d X_WC = d.X_WL[cam.link] * cam.X_LC;
  const scene::RenderView view = scene::CameraView(cam, X_WC);
  const scene::RenderResult r = scene::Render(caster, view);
  DepthImage image;
  image.width = cam.width;
  image.height = cam.height;
  image.depth = r.depth;
  return image;
}

class RangeGeneratorTest : public ::testing::Test {
 protected:
  RangeGeneratorTest() : data_(BuiltinRobot().model), spheres_(BuiltinRobot().model), grid_(0.005) {
    scene::ForwardKinematics(BuiltinRobot().model, BuiltinRobot().X_WB, ReadyPose(BuiltinRobot().model), &data_);
    spheres_.Update(data_);
  }
  scene::KinematicsData data_;
  scene::SphereModel spheres_;
  fusion::VoxelGrid grid_;
};

TEST_F(RangeGeneratorTest, PlaneTouchingAFingertipGivesHypothesesAtTheTouchOnly) {
  const scene::Robot& robot = BuiltinRobot();
  // A 6 × 6 × 1 cm plate whose face touches the tip of finger 1 distal phalanx.
  const int tip_link = *robot.model.FindLink("finger1_distal");
  const Eigen::Isometry3d& X_WT = data_.X_WL[tip_link];
  const Eigen::Vector3d tip = X_WT * Eigen::Vector3d(0, 0, 0.056);
  scene::SceneObject plate;
  plate.name = "plate";
  plate.shapes.push_back({scene::Geometry::Box({0.06, 0.06, 0.01}), Eigen::Isometry3d::Identity()});
  plate.X_WO = X_WT;
  plate.X_WO.translation() = tip + X_WT.linear().col(2) * 0.005;
  RangeGenerator gen(robot, &spheres_, {}, grid_);
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Depth(robot, data_, {plate}), data_, &batch));
  ASSERT_FALSE(batch.hypotheses.empty());
  EXPECT_GT(gen.stats().robot, 100);  // the hand seen by the camera is removed
  scene::CollisionWorld world(robot.model);
  world.SetRobotPoses(data_);
  for (const auto& h : batch.hypotheses) {
    EXPECT_LT((h.p_W - tip).norm(), 0.06) << "a hypothesis away from the touch";
    EXPECT_GT(world.DistanceToRobot(h.p_W), 0.002) << "a hypothesis on the robot";
  }
  EXPECT_LT((Centroid(batch) - tip).norm(), 0.04);
}

// The object-motion cue: the plate pushed 4 mm along the finger between two images.
TEST_F(RangeGeneratorTest, ObjectMovingWithTheHandRaisesLikelihoods) {
  const scene::Robot& robot = BuiltinRobot();
  const int tip_link = *robot.model.FindLink("finger1_distal");
  const Eigen::Isometry3d& X_WT = data_.X_WL[tip_link];
  const Eigen::Vector3d along = X_WT.linear().col(2);  // the finger's direction
  const Eigen::Vector3d tip = X_WT * Eigen::Vector3d(0, 0, 0.056);
  auto plate_at = [&](double offset) {
    scene::SceneObject plate;
    plate.name = "plate";
    plate.shapes.push_back({scene::Geometry::Box({0.06, 0.06, 0.01}), Eigen::Isometry3d::Identity()});
    plate.X_WO = X_WT;
    plate.X_WO.translation() = tip + along * (0.005 + offset);
    return std::vector<scene::SceneObject>{plate};
  };
  const DepthImage before = Depth(robot, data_, plate_at(0.0)), after = Depth(robot, data_, plate_at(0.004));
  RangeConfig with_cue;
  with_cue.object_motion = true;
  auto total = [](const fusion::HypothesisBatch& b) {
    double s = 0;
    for (const auto& h : b.hypotheses) s += h.likelihood;
    return s;
  };
  fusion::HypothesisBatch plain, pushed, pulled;
  RangeGenerator plain_gen(robot, &spheres_, {}, grid_);
  plain_gen.Generate(before, data_, &plain);
  ASSERT_FALSE(plain_gen.Generate(after, data_, &plain));
  RangeGenerator gen(robot, &spheres_, with_cue, grid_);
  gen.Generate(before, data_, &pushed, Eigen::Vector3d(0.02 * along));
  ASSERT_FALSE(gen.Generate(after, data_, &pushed, Eigen::Vector3d(0.02 * along)));
  EXPECT_NEAR(gen.stats().object_motion.dot(along), 0.004, 0.001);  // ICP recovers the push
  EXPECT_TRUE(gen.stats().motion_boosted);
  EXPECT_GT(total(pushed), 1.2 * total(plain));
  // The same object motion against the hand's direction raises nothing.
  RangeGenerator against(robot, &spheres_, with_cue, grid_);
  against.Generate(before, data_, &pulled, Eigen::Vector3d(-0.02 * along));
  ASSERT_FALSE(against.Generate(after, data_, &pulled, Eigen::Vector3d(-0.02 * along)));
  EXPECT_FALSE(against.stats().motion_boosted);
  EXPECT_DOUBLE_EQ(total(pulled), total(plain));
}

TEST(IcpTest, RecoversARigidMotion) {
  std::vector<Eigen::Vector3d> source;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) source.emplace_back(0.005 * i, 0.005 * j, 0.02 * std::sin(0.3 * i) * std::cos(0.2 * j));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.003, -0.002, 0.004);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(X * p);
  const Eigen::Isometry3d found = IcpPointToPoint(source, target, 0.02, 30);
  EXPECT_LT((found.translation() - X.translation()).norm(), 2e-4);
  EXPECT_LT(Eigen::AngleAxisd(found.linear().transpose() * X.linear()).angle(), 5e-3);
}

TEST_F(RangeGeneratorTest, RobotAloneGivesNothing) {
  RangeGenerator gen(BuiltinRobot(), &spheres_, {}, grid_);
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Depth(BuiltinRobot(), data_, {}), data_, &batch));
  EXPECT_TRUE(batch.hypotheses.empty());
  EXPECT_GT(gen.stats().robot, 100);
}

// Scene points: every 2nd pixel (here) that is not the robot, near the hand or far from it — the
// plate touching the fingertip and a second plate 20 cm away, which gives no hypothesis.
TEST_F(RangeGeneratorTest, ScenePointsAreWhatTheCameraSeesThatIsNotTheRobot) {
  const scene::Robot& robot = BuiltinRobot();
  const int tip_link = *robot.model.FindLink("finger1_distal");
  const Eigen::Isometry3d& X_WT = data_.X_WL[tip_link];
  const Eigen::Vector3d tip = X_WT * Eigen::Vector3d(0, 0, 0.056);
  scene::SceneObject near, far;
  near.name = "near";
  near.shapes.push_back({scene::Geometry::Box({0.06, 0.06, 0.01}), Eigen::Isometry3d::Identity()});
  near.X_WO = X_WT;
  near.X_WO.translation() = tip + X_WT.linear().col(2) * 0.005;
  far = near;
  far.name = "far";
  far.X_WO.translation() = tip + X_WT.linear().col(2) * 0.2;
  RangeConfig config;
  config.scene_point_stride = 2;  // the near plate is small and half hidden by the hand
  RangeGenerator gen(robot, &spheres_, config, grid_);
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Depth(robot, data_, {near, far}), data_, &batch));
  scene::CollisionWorld world(robot.model);
  world.SetRobotPoses(data_);
  int on_near = 0, on_far = 0;
  for (const Eigen::Vector3d& p : gen.scene_points()) {
    EXPECT_GT(world.DistanceToRobot(p), 0.002) << "a scene point on the robot";
    const Eigen::Vector3d in_near = near.X_WO.inverse() * p, in_far = far.X_WO.inverse() * p;
    on_near += (in_near.cwiseAbs().array() <= Eigen::Array3d(0.031, 0.031, 0.006)).all();
    on_far += (in_far.cwiseAbs().array() <= Eigen::Array3d(0.031, 0.031, 0.006)).all();
  }
  EXPECT_GT(on_near, 3);
  EXPECT_GT(on_far, 3) << "far from the robot, no hypothesis, but seen";
  EXPECT_EQ(on_near + on_far, static_cast<int>(gen.scene_points().size())) << "nothing else is in view";
  for (const auto& h : batch.hypotheses) EXPECT_LT((h.p_W - tip).norm(), 0.06) << "the far plate gives no hypothesis";
  RangeConfig off;
  off.scene_point_stride = 0;
  RangeGenerator none(robot, &spheres_, off, grid_);
  ASSERT_FALSE(none.Generate(Depth(robot, data_, {near, far}), data_, &batch));
  EXPECT_TRUE(none.scene_points().empty());
}

TEST_F(RangeGeneratorTest, ImageSizeMismatchIsRejected) {
  RangeGenerator gen(BuiltinRobot(), &spheres_, {}, grid_);
  DepthImage image;
  image.width = 160;
  image.height = 120;
  image.depth.assign(160 * 120, 1.0f);
  fusion::HypothesisBatch batch;
  const auto why = gen.Generate(image, data_, &batch);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("image_size: got 160x120"), std::string::npos) << why->detail;
  EXPECT_TRUE(batch.hypotheses.empty());
}

}  // namespace
}  // namespace contactfusion::generators
