#include "contactfusion/cli/calibrate_ft_command.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "contactfusion/generators/hand_calibration.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kRobot = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin.yaml";

// Still poses of the built-in arm, each held 100 ms at 1 kHz: the wrench of a hand of `mass`
// with its centre of mass at `com_S`, plus sensor offsets and the validation's noise.
std::string StillPoses(double mass, const Eigen::Vector3d& com_S, const std::vector<std::vector<double>>& postures) {
  const scene::Robot robot = LoadRobot(kRobot);
  generators::HandModel hand(robot, 0.01);
  std::mt19937 rng(7);
  std::normal_distribution<double> nf(0, 0.2), nt(0, 0.01);
  const Eigen::Vector3d bias_f(0.8, -0.3, 1.5), bias_t(0.02, 0.01, -0.03);
  const std::vector<std::string> names{"joint2", "joint4", "joint6", "joint7"};
  auto joint_names = std::make_shared<const std::vector<std::string>>(names);
  std::string out;
  std::int64_t t = 0;
  for (const auto& q : postures) {
    Eigen::VectorXd qv = Eigen::VectorXd::Zero(robot.model.num_positions());
    scene::SetJointPositions(robot.model, names, q, &qv);
    scene::KinematicsData d(robot.model);
    scene::ForwardKinematics(robot.model, robot.X_WB, qv, &d);
    const Eigen::Vector3d g_S = hand.SensorPose(d).linear().transpose() * Eigen::Vector3d(0, 0, -9.81 * mass);
    for (int i = 0; i < 100; ++i) {
      t += 1'000'000;
      Reading j;
      j.kind = Reading::Kind::kJointState;
      j.stamp = Timestamp(t);
      j.joint_names = joint_names;
      j.joint_positions = q;
      out += FormatReading(j) + "\n";
      Reading w;
      w.kind = Reading::Kind::kWrench;
      w.stamp = w.wrench.stamp = Timestamp(t + 500'000);
      w.wrench.force_S = g_S + bias_f + Eigen::Vector3d(nf(rng), nf(rng), nf(rng));
      w.wrench.torque_S = com_S.cross(g_S) + bias_t + Eigen::Vector3d(nt(rng), nt(rng), nt(rng));
      out += FormatReading(w) + "\n";
    }
  }
  return out;
}

double Value(const std::string& text, const std::string& key) {
  const auto at = text.find("\n" + key + ": ");
  return at == std::string::npos ? -1 : std::stod(text.substr(at + key.size() + 3));
}

TEST(CalibrateFtCommandTest, RecoversMassAndCentreOfMassFromStillPoses) {
  const std::string readings = StillPoses(0.9, Eigen::Vector3d(0.01, -0.005, 0.06),
                                          {{0.75, 1.45, 0.4, 0.6}, {0.2, 0.5, 1.2, -0.8}, {1.2, 1.9, -0.6, 1.5}, {0.0, 0.9, 1.5, 0.0}});
  CalibrateFtOptions o;
  o.input = "-";
  o.robot = kRobot;
  std::istringstream in(readings);
  std::ostringstream out, err;
  ASSERT_EQ(RunCalibrateFt(o, in, out, err), 0) << err.str();
  EXPECT_NEAR(Value(out.str(), "hand_mass"), 0.9, 0.01) << out.str();  // 0.2 N noise over 400 samples
  EXPECT_NE(out.str().find("4 still poses"), std::string::npos) << out.str();
  const std::string text = out.str();
  const auto at = text.find("hand_com: [");
  ASSERT_NE(at, std::string::npos);
  std::istringstream com(text.substr(at + 11));
  double x = 0, y = 0, z = 0;
  char comma = 0;
  com >> x >> comma >> y >> comma >> z;
  EXPECT_LT((Eigen::Vector3d(x, y, z) - Eigen::Vector3d(0.01, -0.005, 0.06)).norm(), 0.003) << text;
  std::string why;
  const auto poses_one_orientation = std::vector<generators::StillPose>(3);
  EXPECT_FALSE(generators::EstimateHandInertia(poses_one_orientation, &why));
  EXPECT_NE(why.find("clearly different orientations"), std::string::npos) << why;
}

TEST(CalibrateFtCommandTest, TooFewStillPosesIsAnErrorWithTheReason) {
  CalibrateFtOptions o;
  o.input = "-";
  o.robot = kRobot;
  std::istringstream in(StillPoses(1.0, Eigen::Vector3d::Zero(), {{0.75, 1.45, 0.4, 0.6}, {0.2, 0.5, 1.2, -0.8}}));
  std::ostringstream out, err;
  EXPECT_EQ(RunCalibrateFt(o, in, out, err), 2);
  EXPECT_NE(err.str().find("2 still poses (held for at least 50 wrenches): need at least 3 still poses"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace contactfusion::predictor
