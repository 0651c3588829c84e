#include "contactfusion/io/robot_config_yaml.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kBuiltin = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin.yaml";

TEST(RobotConfigYamlTest, BuiltinRobotComposesArmAndHandWithSensors) {
  const scene::Robot robot = LoadRobot(kBuiltin);
  const auto& m = robot.model;
  EXPECT_EQ(m.num_positions(), 14);  // 7 arm + spread + 3 proximal + 3 distal
  ASSERT_TRUE(robot.force_torque);
  EXPECT_EQ(m.links()[robot.force_torque->first].name, "ft_sensor");
  ASSERT_EQ(robot.tactile_pads.size(), 3u);
  EXPECT_EQ(robot.tactile_pads[0].rows * robot.tactile_pads[0].cols, 84);
  ASSERT_TRUE(robot.depth_camera);
  EXPECT_EQ(robot.depth_camera->width, 320);
  ASSERT_EQ(robot.compliant_joints.size(), 3u);
  EXPECT_DOUBLE_EQ(robot.compliant_joints[0].second, 0.5);
  // The palm sits on the F/T sensor frame; the pads face the palm's axis (inwards).
  scene::KinematicsData d(m);
  scene::ForwardKinematics(m, robot.X_WB, Eigen::VectorXd::Zero(m.num_positions()), &d);
  EXPECT_TRUE(d.X_WL[*m.FindLink("palm")].isApprox(d.X_WL[*m.FindLink("ft_sensor")]));
  const auto& pad = robot.tactile_pads[0];
  const Eigen::Vector3d normal_W = (d.X_WL[pad.link] * pad.X_LP).linear().col(2);
  const Eigen::Vector3d palm_axis_W = d.X_WL[*m.FindLink("palm")].linear().col(2);
  EXPECT_NEAR(normal_W.dot(palm_axis_W), 0.0, 1e-6);  // sideways, not along the palm axis
  // The 6 × 14 array at 3.4 mm fits on the distal phalanx (24 × 56 mm).
  const Eigen::Vector3d corner = pad.X_LP * pad.TaxelInPad(5, 13);
  EXPECT_LT(std::abs(corner.y()), 0.012);
  EXPECT_LT(corner.z(), 0.056);
  EXPECT_GT((pad.X_LP * pad.TaxelInPad(0, 0)).z(), 0.0);
}

TEST(RobotConfigYamlTest, BadConfigsNameKeyAndLink) {
  EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("r1.yaml", "robot:\n  urdfs: []\n")), LoadError,
                        "r1.yaml: invalid robot configuration:\n  urdfs: got none, expected at least one URDF");
  EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("r2.yaml", "robot:\n  urdf: x.urdf\n")), LoadError,
                        "r2.yaml:2: robot.urdf: unknown key");
  const std::string arm = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin/arm.urdf";
  const std::string hand = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin/hand.urdf";
  EXPECT_THROWS_MESSAGE(
      LoadRobot(test::WriteTempFile("r3.yaml", "robot:\n  urdfs:\n    - file: " + arm + "\n    - file: " + hand +
                                         "\n      attach_to: flange\n")),
      LoadError, "r3.yaml: urdfs\\[1\\].attach_to: composition: parent link 'flange' is not in robot");
  EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("r4.yaml", "robot:\n  urdfs:\n    - file: " + arm +
                                                           "\n  force_torque: {link: wrist}\n")),
                        LoadError, "r4.yaml: force_torque.link: link 'wrist' is not in the robot");
  EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("r5.yaml", "robot:\n  urdfs:\n    - file: missing.urdf\n")), LoadError,
                        "missing.urdf: cannot open the URDF file");
  EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("r6.yaml", "robot:\n  urdfs:\n    - file: " + arm +
                                                           "\n  tactile_pads:\n    - {link: torso, rows: 0, pitch: [1]}\n")),
                        LoadError, "r6.yaml:5: robot.tactile_pads\\[0\\].pitch: got a sequence, expected a number");
}

TEST(RobotConfigYamlTest, UrdfPathIsARobotToo) {
  CF_ROBOT_MODEL(path, "kuka_iiwa/model.urdf");
  const scene::Robot robot = LoadRobot(path);
  EXPECT_EQ(robot.model.num_positions(), 7);
  EXPECT_FALSE(robot.force_torque);
}

// A camera with some intrinsics left out is an error naming each missing key: it never takes
// another camera's values. A camera fixed in the world has no link.
TEST(RobotConfigYamlTest, CameraIntrinsicsAreRequiredAndACameraMayBeFixedInTheWorld) {
  const std::string arm = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin/arm.urdf";
  const std::string partial = test::WriteTempFile(
      "partial.yaml", "robot:\n  urdfs: [{file: " + arm + "}]\n  depth_camera: {link: head_camera, width: 640, height: 480, fx: 525}\n");
  EXPECT_THROWS_MESSAGE(LoadRobot(partial), LoadError, "depth_camera.fy: got missing(.|\n)*depth_camera.cx: got missing(.|\n)*depth_camera.cy: got missing");
  const std::string outside = test::WriteTempFile(
      "outside.yaml", "robot:\n  urdfs: [{file: " + arm + "}]\n  depth_camera: {width: 64, height: 48, fx: 50, fy: 50, cx: 80, cy: 24}\n");
  EXPECT_THROWS_MESSAGE(LoadRobot(outside), LoadError, "depth_camera.cx: got 80, expected the principal point in pixels, within the width");
  const std::string world = test::WriteTempFile(
      "world.yaml", "robot:\n  urdfs: [{file: " + arm + "}]\n  depth_camera: {pose: {xyz: [1.5, 0, 1.2], rpy: [0, 0.5, 3.14]},"
                    " width: 64, height: 48, fx: 50, fy: 50, cx: 31.5, cy: 23.5}\n");
  const scene::Robot robot = LoadRobot(world);
  ASSERT_TRUE(robot.depth_camera);
  EXPECT_EQ(robot.depth_camera->link, -1);  // fixed in the world: X_LC is its world pose
  EXPECT_NEAR(robot.depth_camera->X_LC.translation().x(), 1.5, 1e-12);
  EXPECT_EQ(robot.depth_camera->hand_eye_sigma, 0.0);  // left out: the kinematics and the camera agree
}

// The hand–eye σ is a length: a negative one, or one of a metre and more, is named.
TEST(RobotConfigYamlTest, TheHandEyeSigmaIsReadAndABadOneNamed) {
  const std::string arm = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin/arm.urdf";
  const std::string camera = "  depth_camera: {link: head_camera, width: 64, height: 48, fx: 50, fy: 50, cx: 31.5, cy: 23.5, hand_eye_sigma: ";
  const scene::Robot robot = LoadRobot(test::WriteTempFile("he.yaml", "robot:\n  urdfs: [{file: " + arm + "}]\n" + camera + "0.004}\n"));
  ASSERT_TRUE(robot.depth_camera);
  EXPECT_EQ(robot.depth_camera->hand_eye_sigma, 0.004);
  for (const char* bad : {"-0.001", "2"})
    EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("he_bad.yaml", "robot:\n  urdfs: [{file: " + arm + "}]\n" + camera + bad + "}\n")),
                          LoadError, std::string("depth_camera.hand_eye_sigma: got ") + bad);
}

// So is the joint origins' σ; left out, the origins are exact.
TEST(RobotConfigYamlTest, TheJointOriginSigmaIsReadAndABadOneNamed) {
  const std::string arm = "robot:\n  urdfs: [{file: " + std::string(CONTACTFUSION_SOURCE_DIR) + "/config/robots/builtin/arm.urdf}]\n";
  EXPECT_EQ(LoadRobot(test::WriteTempFile("jo0.yaml", arm)).joint_origin_sigma, 0.0);
  EXPECT_EQ(LoadRobot(test::WriteTempFile("jo.yaml", arm + "  joint_origin_sigma: 0.00115\n")).joint_origin_sigma, 0.00115);
  for (const char* bad : {"-0.001", "2", ".nan"})
    EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("jo_bad.yaml", arm + "  joint_origin_sigma: " + bad + "\n")), LoadError,
                          "joint_origin_sigma: got ");
}

}  // namespace
}  // namespace contactfusion::predictor
