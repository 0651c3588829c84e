#include "contactfusion/generators/finger_pose_generator.hpp"

#include <gtest/gtest.h>

#include "predictor/generators/generator_test_helpers.hpp"

namespace contactfusion::generators {
namespace {

using test::BuiltinRobot;
using test::ReadyPose;
using test::Sum;

TEST(FingerPoseGeneratorTest, DeflectionPutsHypothesesOnThatPhalanxOnThePushedSide) {
  const scene::Robot& robot = BuiltinRobot();
  const fusion::VoxelGrid grid(0.005);
  FingerPoseGenerator gen(robot, {}, grid);
  scene::KinematicsData data(robot.model);
  const Eigen::VectorXd q0 = ReadyPose(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, q0, &data);
  gen.Reset(data);
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Timestamp(1), data, &batch));
  EXPECT_TRUE(batch.hypotheses.empty());  // no deflection, no hypotheses

  const int joint = *robot.model.FindJoint("finger2_distal_joint");
  const int link = *robot.model.FindLink("finger2_distal");
  for (double deflection : {-0.1, 0.1}) {
    Eigen::VectorXd q = q0;
    q[robot.model.joints()[joint].q_index] += deflection;
    scene::ForwardKinematics(robot.model, robot.X_WB, q, &data);
    ASSERT_FALSE(gen.Generate(Timestamp(2), data, &batch));
    ASSERT_FALSE(batch.hypotheses.empty());
    EXPECT_NEAR(Sum(batch), 1.0, 1e-12);
    Eigen::Vector3d centroid_L = Eigen::Vector3d::Zero();
    scene::SphereModel phalanx(robot.model, std::vector<int>{link});
    std::vector<int> others;  // the links of the other two fingers
    for (const char* name : {"finger1_knuckle", "finger1_proximal", "finger1_distal", "finger3_knuckle",
                             "finger3_proximal", "finger3_distal"})
      others.push_back(*robot.model.FindLink(name));
    scene::SphereModel other_fingers(robot.model, others);
    phalanx.Update(data);
    other_fingers.Update(data);
    for (const auto& h : batch.hypotheses) {
      // Every voxel lies on the deflected phalanx: its centre within half a voxel diagonal
      // (4.3 mm) plus the sphere model's 5 mm of the surface, and clear of the other fingers.
      EXPECT_LT(std::abs(phalanx.SignedDistance(h.p_W, 0.05)), 0.0094);
      EXPECT_GT(other_fingers.SignedDistance(h.p_W, 0.05), 0.01);
      centroid_L += h.likelihood * (data.X_WL[link].inverse() * h.p_W);
    }
    // Opening (−) comes from a push on the inner pad side (−x of the phalanx), closing (+)
    // from one on the outer side.
    if (deflection < 0) {
      EXPECT_LT(centroid_L.x(), -0.004);
    } else {
      EXPECT_GT(centroid_L.x(), 0.004);
    }
  }
}

// Without a Reset, the first state is the reference: curled fingers are not a contact.
TEST(FingerPoseGeneratorTest, FirstStateIsTheReferenceUntilReset) {
  const scene::Robot& robot = BuiltinRobot();
  FingerPoseGenerator gen(robot, {}, fusion::VoxelGrid(0.005));
  scene::KinematicsData data(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, ReadyPose(robot.model), &data);  // distal joints at 0.3 rad
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Timestamp(1), data, &batch));
  EXPECT_TRUE(batch.hypotheses.empty());
}

TEST(FingerPoseGeneratorTest, NonFiniteJointsAreRejected) {
  const scene::Robot& robot = BuiltinRobot();
  FingerPoseGenerator gen(robot, {}, fusion::VoxelGrid(0.005));
  scene::KinematicsData data(robot.model);
  gen.Reset(data);
  data.q[0] = std::numeric_limits<double>::quiet_NaN();
  fusion::HypothesisBatch batch;
  EXPECT_TRUE(gen.Generate(Timestamp(1), data, &batch));
  EXPECT_TRUE(batch.hypotheses.empty());
}

// The reference is the mean of the readings over reference_window after Reset: one noisy
// first reading would shift every later deflection by its noise.
TEST(FingerPoseGeneratorTest, TheReferenceIsTheMeanOfTheReadingsOfItsWindow) {
  const scene::Robot& robot = BuiltinRobot();
  const fusion::VoxelGrid grid(0.005);
  const int q_index = robot.model.joints()[*robot.model.FindJoint("finger2_distal_joint")].q_index;
  const Eigen::VectorXd q0 = ReadyPose(robot.model);
  scene::KinematicsData data(robot.model);
  auto reading = [&](double offset) {
    Eigen::VectorXd q = q0;
    q[q_index] += offset;
    scene::ForwardKinematics(robot.model, robot.X_WB, q, &data);
    return data;
  };
  for (double window : {0.0, 0.1}) {
    FingerPoseConfig config;
    config.deflection_threshold = 0.0025;
    config.reference_window = window;
    FingerPoseGenerator gen(robot, config, grid);
    gen.Reset(reading(0.003));  // the first reading 3 mrad off (3σ of a 1 mrad encoder)
    fusion::HypothesisBatch batch;
    for (int ms = 0; ms < 100; ++ms) ASSERT_FALSE(gen.Generate(Timestamp(ms * 1'000'000LL), reading(ms % 2 ? 0.001 : -0.001), &batch));
    ASSERT_FALSE(gen.Generate(Timestamp(150'000'000), reading(0.0), &batch));  // at rest: q0
    EXPECT_EQ(batch.hypotheses.empty(), window > 0) << window;  // first reading alone: 3 mrad "deflected"
    ASSERT_FALSE(gen.Generate(Timestamp(151'000'000), reading(0.004), &batch));
    EXPECT_EQ(!batch.hypotheses.empty(), window > 0) << window;  // 4 mrad: +1 mrad from the first reading
    // Readings after the window leave the reference alone: a held deflection stays one.
    for (int ms = 152; ms < 400; ++ms) ASSERT_FALSE(gen.Generate(Timestamp(ms * 1'000'000LL), reading(0.004), &batch));
    EXPECT_EQ(!batch.hypotheses.empty(), window > 0) << window;
  }
}

}  // namespace
}  // namespace contactfusion::generators
