// The shipped robot configs (config/robots/panda.yaml, iiwa_allegro.yaml) and their service
// files, on the third-party URDFs found through the package path, as a user with those robots
// runs them: loaded, inspected, and fed a push on the hand that comes out as a contact there.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kConfig = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/";
const std::vector<std::string> kPandaJoints{"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                            "panda_joint5", "panda_joint6", "panda_joint7"};
const std::vector<double> kPandaReady{0, -0.785, 0, -2.356, 0, 1.571, 0.785};

// The models folder is the package path: it holds franka_panda/, kuka_iiwa/, allegro_hand/.
#define CF_PACKAGE_PATH()                                  \
  CF_ROBOT_MODEL(models_readme, "README.md");              \
  setenv("CONTACTFUSION_PACKAGE_PATH", CONTACTFUSION_ROBOTS_DIR, 1)

// Readings of a still robot at `q`, F/T tared, then `force_L` (N, in the link frame) pushing
// at the surface point of `link` farthest along its z axis for 30 ms; the wrench as the
// environment exerts it on the hand, or its negative (`measured_by_sensor`). One codec line each.
std::string PushReadings(const scene::Robot& robot, const std::vector<std::string>& names, const std::vector<double>& q,
                         const std::string& link, const Eigen::Vector3d& force_L, bool measured_by_sensor,
                         Eigen::Vector3d* contact_W) {
  Eigen::VectorXd qv = Eigen::VectorXd::Zero(robot.model.num_positions());
  EXPECT_FALSE(scene::SetJointPositions(robot.model, names, q, &qv));
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, qv, &d);
  generators::HandModel hand(robot, 0.005);
  const int l = *robot.model.FindLink(link);
  scene::SurfacePoint tip = hand.samples(l).front();
  for (const auto& s : hand.samples(l))
    if (s.p_L.z() > tip.p_L.z()) tip = s;
  *contact_W = d.X_WL[l] * tip.p_L;
  const Eigen::Isometry3d X_WS = hand.SensorPose(d);
  const Eigen::Vector3d g = X_WS.linear().transpose() * (hand.total_mass() * Eigen::Vector3d(0, 0, -9.81));
  const Eigen::Vector3d gt = hand.CenterOfMassInSensor(d).cross(g);
  const Eigen::Vector3d f_S = X_WS.linear().transpose() * (d.X_WL[l].linear() * force_L);
  const Eigen::Vector3d t_S = (X_WS.inverse() * *contact_W).cross(f_S);
  const double sign = measured_by_sensor ? -1 : 1;
  auto joint_names = std::make_shared<const std::vector<std::string>>(names);
  std::string out;
  auto add = [&](const Reading& r) { out += FormatReading(r) + "\n"; };
  Reading j;
  j.kind = Reading::Kind::kJointState;
  j.joint_names = joint_names;
  j.joint_positions = q;
  j.stamp = Timestamp(1'000'000);
  add(j);
  Reading tare;
  tare.kind = Reading::Kind::kTare;
  tare.stamp = j.stamp;
  add(tare);
  for (int i = 1; i <= 40; ++i) {
    const Timestamp t((1 + i) * 1'000'000LL);
    j.stamp = Timestamp(t.ns() - 500'000);
    add(j);
    Reading w;
    w.kind = Reading::Kind::kWrench;
    w.stamp = w.wrench.stamp = t;
    const bool contact = i > 10;
    w.wrench.force_S = sign * (g + (contact ? f_S : Eigen::Vector3d::Zero()));
    w.wrench.torque_S = sign * (gt + (contact ? t_S : Eigen::Vector3d::Zero()));
    add(w);
  }
  return out;
}

// Replays `readings` through `service`; the last cycle's strongest contact.
std::optional<AttributedContact> Replay(PredictionService* service, const std::string& readings) {
  std::istringstream in(readings);
  std::string line;
  std::vector<CycleOutput> cycles;
  std::optional<AttributedContact> last;
  int n = 0;
  while (std::getline(in, line)) {
    const auto r = ParseReading(line, "push:" + std::to_string(++n), ".");
    if (!r) continue;
    EXPECT_FALSE(Deliver(*r, service)) << line;
    service->TakeCycles(&cycles);
    for (const auto& c : cycles) last = c.contacts.empty() ? std::nullopt : std::optional<AttributedContact>(c.contacts.front());
  }
  return last;
}

TEST(ShippedRobotsTest, PandaLoadsThroughThePackagePath) {
  CF_PACKAGE_PATH();
  const scene::Robot robot = LoadRobot(kConfig + "robots/panda.yaml");
  ASSERT_TRUE(robot.force_torque);
  EXPECT_EQ(robot.model.links()[robot.force_torque->first].name, "panda_link8");
  ASSERT_TRUE(robot.depth_camera);
  EXPECT_EQ(robot.depth_camera->link, -1);  // fixed in the world
  generators::HandModel hand(robot, 0.005);
  EXPECT_GT(hand.total_mass(), 0.5);  // the URDF's hand and fingers
  EXPECT_FALSE(hand.mass_from_config());
  // Without the package path the error names the URI and every place tried.
  unsetenv("CONTACTFUSION_PACKAGE_PATH");
  EXPECT_THROWS_MESSAGE(LoadRobot(kConfig + "robots/panda.yaml"), LoadError,
                        "panda.yaml: urdfs\\[0\\]\\.file: URDF 'package://franka_panda/panda.urdf' not found; tried:");
}

TEST(ShippedRobotsTest, PandaServiceReportsAPushOnTheFinger) {
  CF_PACKAGE_PATH();
  PredictionService service(LoadServiceSetup(kConfig + "panda_service.yaml"));
  Eigen::Vector3d contact_W;
  const std::string readings = PushReadings(service.mirror().robot(), kPandaJoints, kPandaReady, "panda_leftfinger",
                                            Eigen::Vector3d(0, -4, 0), false, &contact_W);
  const auto c = Replay(&service, readings);
  ASSERT_TRUE(c);
  ASSERT_TRUE(c->link);
  const std::string link = service.mirror().model().links()[static_cast<std::size_t>(c->link->value())].name;
  EXPECT_TRUE(link == "panda_leftfinger" || link == "panda_hand" || link == "panda_rightfinger") << link;
  EXPECT_LT((c->contact.centroid_W - contact_W).norm(), 0.03);
  // The shipped example of the README is exactly these readings.
  const std::string example = kConfig + "examples/panda_readings.jsonl";
  if (const char* regen = std::getenv("CONTACTFUSION_REGENERATE"); regen && std::string(regen) == "1")
    std::ofstream(example) << readings;
  std::ifstream in(example);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), readings) << "regenerate with CONTACTFUSION_REGENERATE=1 ./build/tests/io_tests --gtest_filter=ShippedRobotsTest.*";
}

// A driver that reports what the sensor measures (the opposite sign) gives the same contact
// once the config says so.
TEST(ShippedRobotsTest, WrenchConventionMeasuredBySensor) {
  CF_PACKAGE_PATH();
  const std::string robot_yaml = test::WriteTempFile(
      "panda_measured.yaml", "robot:\n  urdfs: [{file: package://franka_panda/panda.urdf}]\n  base_pose: {xyz: [0.2, 0, 0.75], rpy: [0, 0, 0]}\n"
                             "  force_torque: {link: panda_link8, wrench: measured_by_sensor}\n");
  const std::string service_yaml = test::WriteTempFile(
      "panda_measured_service.yaml", "robot: " + robot_yaml + "\nfusion: " + kConfig + "service_fusion.yaml\nsimulator: off\nsources: [ft]\n");
  PredictionService service(LoadServiceSetup(service_yaml));
  Eigen::Vector3d contact_W;
  const auto c = Replay(&service, PushReadings(service.mirror().robot(), kPandaJoints, kPandaReady, "panda_leftfinger",
                                               Eigen::Vector3d(0, -4, 0), true, &contact_W));
  ASSERT_TRUE(c);
  EXPECT_LT((c->contact.centroid_W - contact_W).norm(), 0.03);
}

// hand_mass / hand_com replace the URDF inertials; joint_map renames a driver's joints and
// ignore_joints skips the ones the model lacks; any other unknown joint is refused.
TEST(ShippedRobotsTest, HandMassOverrideJointMapAndIgnoredJoints) {
  CF_PACKAGE_PATH();
  std::string yaml = "robot:\n  urdfs: [{file: package://franka_panda/panda.urdf}]\n"
                     "  force_torque: {link: panda_link8, hand_mass: 0.9, hand_com: [0, 0, 0.05]}\n  joint_map: {";
  for (int i = 1; i <= 7; ++i) yaml += std::string(i > 1 ? ", " : "") + "fr3_joint" + std::to_string(i) + ": panda_joint" + std::to_string(i);
  yaml += "}\n  ignore_joints: [fr3_gripper]\n";
  const std::string robot_yaml = test::WriteTempFile("fr3.yaml", yaml);
  const scene::Robot robot = LoadRobot(robot_yaml);
  generators::HandModel hand(robot, 0.005);
  EXPECT_DOUBLE_EQ(hand.total_mass(), 0.9);
  EXPECT_TRUE(hand.mass_from_config());
  const std::string service_yaml = test::WriteTempFile(
      "fr3_service.yaml", "robot: " + robot_yaml + "\nfusion: " + kConfig + "service_fusion.yaml\nsimulator: off\n");
  PredictionService service(LoadServiceSetup(service_yaml));
  std::vector<std::string> names{"fr3_gripper"};
  std::vector<double> q{0.04};
  for (int i = 1; i <= 7; ++i) {
    names.push_back("fr3_joint" + std::to_string(i));
    q.push_back(kPandaReady[static_cast<std::size_t>(i - 1)]);
  }
  EXPECT_FALSE(service.OnJointState(Timestamp(1), names, q));
  EXPECT_NEAR(service.mirror().kinematics().q[3], -2.356, 1e-12);
  const auto refused = service.OnJointState(Timestamp(2), {"fr3_elbow"}, {0.1});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->detail, "unknown joint 'fr3_elbow'");
  EXPECT_THROWS_MESSAGE(LoadRobot(test::WriteTempFile("bad_map.yaml", "robot:\n  urdfs: [{file: package://franka_panda/panda.urdf}]\n"
                                                                      "  joint_map: {a: panda_elbow}\n")),
                        LoadError, "joint_map.a: 'panda_elbow' is not a movable joint of the robot");
}

TEST(ShippedRobotsTest, IiwaWithAllegroServiceReportsAPushOnTheHand) {
  CF_PACKAGE_PATH();
  PredictionService service(LoadServiceSetup(kConfig + "iiwa_allegro_service.yaml"));
  const std::vector<std::string> names{"lbr_iiwa_joint_2", "lbr_iiwa_joint_4", "lbr_iiwa_joint_6"};
  const std::vector<double> q{0.6, -1.2, 0.5};
  Eigen::Vector3d contact_W;
  const auto c = Replay(&service, PushReadings(service.mirror().robot(), names, q, "link_3.0_tip", Eigen::Vector3d(0, 0, -4),
                                               false, &contact_W));
  ASSERT_TRUE(c);
  EXPECT_LT((c->contact.centroid_W - contact_W).norm(), 0.03);
}

}  // namespace
}  // namespace contactfusion::predictor
