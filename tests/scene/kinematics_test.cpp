#include "contactfusion/scene/kinematics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <limits>
#include <random>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/urdf_loader.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

UrdfOptions NoEnv() { return UrdfOptions{{}, false, false, {}}; }

// The URDF chain against Franka's published DH parameters (fk_reference.json).
TEST(KinematicsTest, PandaMatchesDhReference) {
  CF_ROBOT_MODEL(urdf, "franka_panda/panda.urdf");
  CF_ROBOT_MODEL(ref_path, "franka_panda/fk_reference.json");
  const RobotModel panda = LoadUrdf(urdf, NoEnv());
  std::ifstream in(ref_path);
  const nlohmann::json ref = nlohmann::json::parse(in);
  KinematicsData data(panda);
  const int flange = *panda.FindLink("panda_link8");
  ASSERT_GE(ref["configurations"].size(), 5u);
  for (const auto& c : ref["configurations"]) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(panda.num_positions());
    const auto names = ref["joint_names"].get<std::vector<std::string>>();
    ASSERT_FALSE(SetJointPositions(panda, names, c["q"].get<std::vector<double>>(), &q));
    ForwardKinematics(panda, Eigen::Isometry3d::Identity(), q, &data);
    const Eigen::Isometry3d& X = data.X_WL[flange];
    for (int i = 0; i < 3; ++i) {
      // 1e-9: the reference is exact DH; the URDF writes π/2 as 1.57079632679 (≈1e-11 off).
      EXPECT_NEAR(X.translation()[i], c["flange_position"][i].get<double>(), 1e-9) << c["name"];
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(X.linear()(i, k), c["flange_rotation"][i][k].get<double>(), 1e-9) << c["name"];
    }
  }
}

// The Jacobian against central differences of forward kinematics, with a mimic joint.
TEST(KinematicsTest, PointJacobianMatchesFiniteDifferences) {
  CF_ROBOT_MODEL(urdf, "franka_panda/panda.urdf");
  const RobotModel panda = LoadUrdf(urdf, NoEnv());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  KinematicsData data(panda), plus(panda), minus(panda);
  const int finger = *panda.FindLink("panda_rightfinger");  // moved by the mimic joint
  const Eigen::Vector3d p_L(0.01, -0.02, 0.03);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q(panda.num_positions());
    for (int i = 0; i < q.size(); ++i) q[i] = u(rng);
    q[7] = 0.02;
    ForwardKinematics(panda, Eigen::Isometry3d::Identity(), q, &data);
    const auto J = PointJacobian(panda, data, finger, p_L);
    const double h = 1e-6;
    for (int i = 0; i < q.size(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      ForwardKinematics(panda, Eigen::Isometry3d::Identity(), qp, &plus);
      ForwardKinematics(panda, Eigen::Isometry3d::Identity(), qm, &minus);
      const Eigen::Vector3d v = (plus.X_WL[finger] * p_L - minus.X_WL[finger] * p_L) / (2 * h);
      const Eigen::Matrix3d dR = (plus.X_WL[finger].linear() - minus.X_WL[finger].linear()) / (2 * h);
      const Eigen::Matrix3d W = dR * data.X_WL[finger].linear().transpose();  // skew(ω)
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      // 1e-7: central differences with h = 1e-6 are accurate to O(h²) plus rounding ~1e-10/h.
      const Eigen::Vector3d linear = J.block<3, 1>(0, i);
      EXPECT_LT((linear - v).norm(), 1e-7) << i;
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-7) << i;
    }
  }
}

// The joint-origin Jacobian against the model with its origins moved: exact (a translation of
// an origin turns no frame), and blind to the joints off the link's path.
TEST(KinematicsTest, JointOriginJacobianIsHowOriginErrorsMoveALink) {
  CF_ROBOT_MODEL(urdf, "franka_panda/panda.urdf");
  const RobotModel panda = LoadUrdf(urdf, NoEnv());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), mm(-0.002, 0.002);
  const int finger = *panda.FindLink("panda_rightfinger");
  const int left = *panda.FindLink("panda_leftfinger");
  const Eigen::Vector3d p_L(0.01, -0.02, 0.03);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(panda.num_positions());
    for (int i = 0; i < q.size(); ++i) q[i] = u(rng);
    q[7] = 0.02;
    RobotModel moved = panda;
    Eigen::VectorXd t(3 * panda.joints().size());
    for (std::size_t j = 0; j < panda.joints().size(); ++j) {
      Eigen::Isometry3d X = panda.joints()[j].X_PJ;
      t.segment<3>(3 * j) = Eigen::Vector3d(mm(rng), mm(rng), mm(rng));
      X.translation() += t.segment<3>(3 * j);
      moved.SetJointOrigin(static_cast<int>(j), X);
    }
    KinematicsData data(panda), after(moved);
    ForwardKinematics(panda, Eigen::Isometry3d::Identity(), q, &data);
    ForwardKinematics(moved, Eigen::Isometry3d::Identity(), q, &after);
    const Eigen::Matrix<double, 3, Eigen::Dynamic> J = JointOriginJacobian(panda, data, finger);
    ASSERT_EQ(J.cols(), t.size());
    EXPECT_LT((after.X_WL[finger] * p_L - data.X_WL[finger] * p_L - J * t).norm(), 1e-12) << trial;
    EXPECT_LT((JointOriginDisplacement(panda, data, finger, t) - J * t).norm(), 1e-15) << trial;
    // The left finger's own joint is not on the right finger's path, and the reverse.
    const int left_joint = panda.links()[left].parent_joint;
    EXPECT_TRUE((J.block<3, 3>(0, 3 * left_joint).isZero())) << trial;
    EXPECT_FALSE((JointOriginJacobian(panda, data, left).block<3, 3>(0, 3 * left_joint).isZero())) << trial;
  }
  KinematicsData data(panda);
  ForwardKinematics(panda, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(panda.num_positions()), &data);
  EXPECT_TRUE(JointOriginJacobian(panda, data, -1).isZero());  // the world moves with no origin
  EXPECT_TRUE(JointOriginDisplacement(panda, data, -1, Eigen::VectorXd::Ones(3 * static_cast<int>(panda.joints().size()))).isZero());
}

TEST(KinematicsTest, RejectsUnknownJointNaNAndMimic) {
  CF_ROBOT_MODEL(urdf, "franka_panda/panda.urdf");
  const RobotModel panda = LoadUrdf(urdf, NoEnv());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(panda.num_positions(), 0.5);
  const Eigen::VectorXd before = q;
  auto e = SetJointPositions(panda, {"panda_joint1", "elbow"}, {0.1, 0.2}, &q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->detail, "unknown joint 'elbow'");
  EXPECT_EQ(e->kind, RefusalKind::kUnknownName);
  e = SetJointPositions(panda, {"panda_joint2"}, {std::numeric_limits<double>::quiet_NaN()}, &q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->detail, "joint 'panda_joint2': value is not finite");
  e = SetJointPositions(panda, {"panda_finger_joint2"}, {0.01}, &q);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, RefusalKind::kInvalid);
  e = SetJointPositions(panda, {"panda_joint1"}, {}, &q);
  EXPECT_EQ(e->kind, RefusalKind::kWrongSize);
  EXPECT_EQ(q, before);  // nothing written on refusal
  EXPECT_FALSE(SetJointPositions(panda, {"panda_joint3"}, {-0.7}, &q));
  EXPECT_EQ(q[panda.joints()[*panda.FindJoint("panda_joint3")].q_index], -0.7);
}

// An Allegro hand composed on the iiwa flange: one tree whose fingertips follow both.
TEST(KinematicsTest, ComposedIiwaAllegroFingertipsFollowArmAndHand) {
  CF_ROBOT_MODEL(iiwa_path, "kuka_iiwa/model.urdf");
  CF_ROBOT_MODEL(hand_path, "allegro_hand/allegro_hand_description_right.urdf");
  RobotModel robot = LoadUrdf(iiwa_path, NoEnv());
  const RobotModel hand = LoadUrdf(hand_path, NoEnv());
  Eigen::Isometry3d X_FH = Eigen::Isometry3d::Identity();
  X_FH.translation() = Eigen::Vector3d(0, 0, 0.05);
  robot.Attach(hand, "lbr_iiwa_link_7", X_FH, "flange_to_hand");
  EXPECT_EQ(robot.num_positions(), 7 + 16);
  EXPECT_EQ(robot.links().size(), 8u + 21u);
  const int tip = *robot.FindLink("link_3.0_tip");
  const int flange = *robot.FindLink("lbr_iiwa_link_7");

  KinematicsData d(robot), d_arm(robot), d_hand(robot);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.num_positions());
  ForwardKinematics(robot, Eigen::Isometry3d::Identity(), q, &d);
  // Moving an arm joint moves the fingertip rigidly with the flange.
  Eigen::VectorXd q_arm = q;
  ASSERT_FALSE(SetJointPositions(robot, {"lbr_iiwa_joint_2"}, {0.4}, &q_arm));
  ForwardKinematics(robot, Eigen::Isometry3d::Identity(), q_arm, &d_arm);
  const Eigen::Isometry3d X_FT0 = d.X_WL[flange].inverse() * d.X_WL[tip];
  const Eigen::Isometry3d X_FT1 = d_arm.X_WL[flange].inverse() * d_arm.X_WL[tip];
  EXPECT_TRUE(X_FT0.isApprox(X_FT1, 1e-12));
  EXPECT_GT((d.X_WL[tip].translation() - d_arm.X_WL[tip].translation()).norm(), 0.05);
  // Moving a finger joint moves the fingertip relative to the flange.
  Eigen::VectorXd q_hand = q;
  ASSERT_FALSE(SetJointPositions(robot, {"joint_1.0"}, {0.8}, &q_hand));
  ForwardKinematics(robot, Eigen::Isometry3d::Identity(), q_hand, &d_hand);
  EXPECT_GT((d_hand.X_WL[tip].translation() - d.X_WL[tip].translation()).norm(), 0.02);
  EXPECT_TRUE(d_hand.X_WL[flange].isApprox(d.X_WL[flange], 1e-15));
  // The hand's root sits at the offset on the flange.
  const Eigen::Isometry3d X_WH = d.X_WL[*robot.FindLink("base_link")];
  EXPECT_TRUE(X_WH.isApprox(d.X_WL[flange] * X_FH, 1e-12));
}

TEST(KinematicsTest, CompositionErrorsNameTheMissingLink) {
  CF_ROBOT_MODEL(iiwa_path, "kuka_iiwa/model.urdf");
  CF_ROBOT_MODEL(hand_path, "allegro_hand/allegro_hand_description_right.urdf");
  RobotModel robot = LoadUrdf(iiwa_path, NoEnv());
  const RobotModel hand = LoadUrdf(hand_path, NoEnv());
  EXPECT_THROWS_MESSAGE(robot.Attach(hand, "tool0", Eigen::Isometry3d::Identity(), "j"), LoadError,
                        "composition: parent link 'tool0' is not in robot 'lbr_iiwa' \\(links: .*lbr_iiwa_link_7");
  robot.Attach(hand, "lbr_iiwa_link_7", Eigen::Isometry3d::Identity(), "j");
  EXPECT_THROWS_MESSAGE(robot.Attach(hand, "lbr_iiwa_link_7", Eigen::Isometry3d::Identity(), "j2"), LoadError,
                        "link 'base_link' of 'allegro_hand_right' already exists");
}

}  // namespace
}  // namespace contactfusion::scene
