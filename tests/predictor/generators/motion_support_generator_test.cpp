#include "contactfusion/generators/motion_support_generator.hpp"

#include <gtest/gtest.h>

#include <random>

#include "predictor/generators/generator_test_helpers.hpp"

namespace contactfusion::generators {
namespace {

using test::BuiltinRobot;
using test::Centroid;
using test::ReadyPose;

// Feeds 60 ms of joint states at 1 kHz moving joint1 at `rate` rad/s, with encoder noise.
fusion::HypothesisBatch FeedMotion(MotionSupportGenerator* gen, double rate, Eigen::Vector3d* hand_velocity) {
  const scene::Robot& robot = BuiltinRobot();
  std::mt19937 rng(3);
  std::normal_distribution<double> encoder(0.0, 0.001);  // the validation's encoder noise
  const Eigen::VectorXd q0 = ReadyPose(robot.model);
  for (int i = 0; i <= 60; ++i) {
    Eigen::VectorXd q = q0;
    q[0] += rate * i * 1e-3;
    for (int j = 0; j < q.size(); ++j) q[j] += encoder(rng);
    EXPECT_FALSE(gen->AddJointState(Timestamp(i * 1000000LL), q));
  }
  EXPECT_NEAR(gen->Velocity()[0], rate, 0.15 * std::abs(rate) + 0.02);  // least squares beats noise
  scene::KinematicsData a(robot.model), b(robot.model);
  Eigen::VectorXd q = q0;
  q[0] += rate * 0.06;
  scene::ForwardKinematics(robot.model, robot.X_WB, q, &a);
  q[0] += rate * 0.01;
  scene::ForwardKinematics(robot.model, robot.X_WB, q, &b);
  const int palm = *robot.model.FindLink("palm");
  *hand_velocity = (b.X_WL[palm].translation() - a.X_WL[palm].translation()) / 0.01;
  fusion::HypothesisBatch batch;
  gen->Generate(&batch);
  return batch;
}

TEST(MotionSupportGeneratorTest, StraightMotionGivesSupportOnTheLeadingSurface) {
  HandModel hand(BuiltinRobot(), 0.0025);
  const fusion::VoxelGrid grid(0.005);
  MotionSupportGenerator forward_gen(&hand, {}, grid), backward_gen(&hand, {}, grid);
  Eigen::Vector3d v_forward, v_backward;
  const auto forward = FeedMotion(&forward_gen, 0.2, &v_forward);
  const auto backward = FeedMotion(&backward_gen, -0.2, &v_backward);
  ASSERT_FALSE(forward.hypotheses.empty());
  ASSERT_FALSE(backward.hypotheses.empty());
  EXPECT_EQ(forward.type, fusion::HypothesisType::kSupport);
  for (const auto& h : forward.hypotheses) EXPECT_DOUBLE_EQ(h.likelihood, 0.3);  // binary (Eq. 3)
  // The two sets sit on opposite sides of the hand, each ahead along its own motion.
  const Eigen::Vector3d dir = v_forward.normalized();
  EXPECT_GT((Centroid(forward) - Centroid(backward)).dot(dir), 0.02);
  EXPECT_LT(dir.dot(v_backward.normalized()), -0.99);
}

TEST(MotionSupportGeneratorTest, NoMotionNoSupportAndBadStatesRefused) {
  HandModel hand(BuiltinRobot(), 0.0025);
  MotionSupportGenerator gen(&hand, {}, fusion::VoxelGrid(0.005));
  const Eigen::VectorXd q = ReadyPose(BuiltinRobot().model);
  for (int i = 0; i < 50; ++i) ASSERT_FALSE(gen.AddJointState(Timestamp(i * 1000000LL), q));
  fusion::HypothesisBatch batch;
  gen.Generate(&batch);
  EXPECT_TRUE(batch.hypotheses.empty());
  EXPECT_TRUE(gen.AddJointState(Timestamp(10), q));                          // stale
  EXPECT_TRUE(gen.AddJointState(Timestamp(1000000000), Eigen::VectorXd(3)));  // wrong size
  Eigen::VectorXd bad = q;
  bad[2] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(gen.AddJointState(Timestamp(1000000001), bad));
  const auto unknown = gen.AddJointState(Timestamp(1000000002), {"elbow"}, {0.1});
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->detail, "unknown joint 'elbow'");
  EXPECT_EQ(unknown->kind, RefusalKind::kUnknownName);
  EXPECT_FALSE(gen.AddJointState(Timestamp(1000000003), {"joint1"}, {0.1}));
}

}  // namespace
}  // namespace contactfusion::generators
