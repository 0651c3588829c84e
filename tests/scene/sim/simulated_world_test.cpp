// SimulatedWorld: the compliant arm, the reaction wrench at the F/T sensor and ground truth
// contacts (predictor/validation/README.md "The world").
#include "contactfusion/sim/simulated_world.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/sim/inverse_kinematics.hpp"

namespace contactfusion::scene {
namespace {

const std::string kDir = CONTACTFUSION_SOURCE_DIR "/config/";

// The built-in robot with its hand pointing down over the box, fingers straight.
struct PressFixture : ::testing::Test {
  Robot robot = predictor::LoadRobot(kDir + "robots/builtin.yaml");
  std::vector<SceneObject> objects = predictor::LoadObjects(kDir + "scenes/builtin_objects.yaml");
  int palm = *robot.model.FindLink("palm");
  Eigen::Vector3d tool_L{0, 0, 0.218};  // between the straight fingertips
  Eigen::Vector3d top_W{0.62, 0.24, 0.95};  // the box's top face centre

  Eigen::VectorXd Ik(const Eigen::Vector3d& p_W, Eigen::VectorXd seed) {
    IkTarget t;
    t.link = palm;
    t.p_L = tool_L;
    t.p_W = p_W;
    t.R_WL = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();  // palm z down
    const IkResult r = SolveIk(robot.model, robot.X_WB, t, &seed);
    EXPECT_TRUE(r.converged) << r.position_error;
    return seed;
  }
};

Eigen::Vector3d HandWeightInSensor(const SimulatedWorld& w) {
  const auto& [link, X_LS] = *w.robot().force_torque;
  const Eigen::Isometry3d X_WS = w.kinematics().X_WL[link] * X_LS;
  return X_WS.linear().transpose() * Eigen::Vector3d(0, 0, -9.81 * w.hand_mass());
}

TEST_F(PressFixture, HoldsStillInFreeSpaceAndReadsTheHandWeight) {
  SimulatedWorld world(robot, objects);
  Eigen::VectorXd seed = Eigen::VectorXd::Zero(robot.model.num_positions());
  seed[1] = 0.5;
  seed[3] = 1.5;
  const Eigen::VectorXd q = Ik(top_W + Eigen::Vector3d(0, 0, 0.05), seed);
  world.Reset(q);
  world.SetStiffnessPoint(palm, tool_L);
  for (int i = 0; i < 500; ++i) world.Step();
  EXPECT_LT((world.q() - q).cwiseAbs().maxCoeff(), 2e-3) << "gravity compensation lets the arm sag";
  const Eigen::Vector3d expected = HandWeightInSensor(world);
  EXPECT_NEAR((world.SensorWrench().force - expected).norm(), 0, 0.02 * expected.norm());
  EXPECT_TRUE(world.Contacts().empty());
}

TEST_F(PressFixture, PressingOneCentimetreFollowsTheStiffnessAndTheReactionWrench) {
  SimulatedWorld world(robot, objects);
  Eigen::VectorXd seed = Eigen::VectorXd::Zero(robot.model.num_positions());
  seed[1] = 0.5;
  seed[3] = 1.5;
  const Eigen::VectorXd start = Ik(top_W + Eigen::Vector3d(0, 0, 0.02), seed);
  const Eigen::VectorXd end = Ik(top_W - Eigen::Vector3d(0, 0, 0.01), start);
  world.Reset(start);
  world.SetStiffnessPoint(palm, tool_L);
  const int move = 1500, hold = 1000;
  for (int i = 0; i < move + hold; ++i) {
    const double s = std::min(1.0, static_cast<double>(i) / move);
    world.SetTarget(start + s * (end - start));
    world.Step();
  }
  const std::vector<SimContact> contacts = world.Contacts();
  ASSERT_FALSE(contacts.empty());
  const SimWrench contact = world.ContactWrenchOnHand();
  const SimWrench reading = world.SensorWrench();
  const Eigen::Vector3d weight = HandWeightInSensor(world);
  // The F/T reads Σ contact impulses / dt + m g.
  EXPECT_LT((reading.force - (contact.force + weight)).norm(), 0.02 * (contact.force + weight).norm())
      << "reading " << reading.force.transpose() << " contacts " << contact.force.transpose() << " weight "
      << weight.transpose();
  // The force follows the stiffness: the set point is 1 cm below the surface. The tool
  // stops on the surface, so 500 N/m × (1 cm − what the fingers and the rest give).
  double tool_depth = top_W.z() - (world.kinematics().X_WL[palm] * tool_L).z();
  const double expected = 500 * (0.01 + tool_depth);
  EXPECT_NEAR(contact.force.norm(), expected, 0.2 * expected) << "tool below the top by " << tool_depth;
  std::cout << "press: contact force " << contact.force.norm() << " N, stiffness predicts " << expected << " N; reading "
            << reading.force.transpose() << " vs contacts + weight " << (contact.force + weight).transpose() << "\n";
}


// A 0.5 kg box free on the table, the robot far from it: Coulomb friction on a plane.
struct SlidingBoxFixture : ::testing::Test {
  Robot robot = predictor::LoadRobot(kDir + "robots/builtin.yaml");
  static constexpr double kMass = 0.5, kMu = 0.4, kG = 9.81;
  std::vector<SceneObject> objects;
  SimulatedWorldConfig config;
  SlidingBoxFixture() {
    const std::vector<SceneObject> scene = predictor::LoadObjects(kDir + "scenes/builtin_objects.yaml");
    objects.push_back(scene.front());  // the table, top at z = 0.75
    SceneObject box;
    box.name = "crate";
    box.shapes.push_back({Geometry::Box(Eigen::Vector3d(0.1, 0.1, 0.1)), Eigen::Isometry3d::Identity()});
    box.X_WO.translation() = Eigen::Vector3d(0.9, -0.3, 0.8);
    objects.push_back(box);
    config.dynamic_objects.push_back({"crate", kMass, kMu, 0.8});
  }
  // Steps `seconds` with `push` (N) on the box; returns its horizontal displacement.
  static double Run(SimulatedWorld* w, double seconds, const Eigen::Vector3d& push) {
    const Eigen::Vector3d start = w->ObjectPose(1).translation();
    for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.001)); ++i) {
      if (push.norm() > 0) w->PushObject(1, push);
      w->Step();
    }
    return (w->ObjectPose(1).translation() - start).head<2>().norm();
  }
};

TEST_F(SlidingBoxFixture, APushMovesTheBoxAsItsMassAndFrictionSay) {
  SimulatedWorld world(robot, objects, config);
  ASSERT_TRUE(world.IsDynamic(1));
  ASSERT_FALSE(world.IsDynamic(0));
  Run(&world, 0.3, Eigen::Vector3d::Zero());  // settles on the table
  EXPECT_NEAR(world.ObjectPose(1).translation().z(), 0.8, 1e-3) << "rests on the table top";
  // Below the friction limit μ m g = 1.96 N: it stays.
  EXPECT_LT(Run(&world, 0.3, Eigen::Vector3d(0.8 * kMu * kMass * kG, 0, 0)), 1e-3);
  // Beyond it: a = (F − μ m g) / m, so after t the speed is a t and the way a t² / 2.
  const double F = 4.0, t = 0.2, a = (F - kMu * kMass * kG) / kMass;
  const double way = Run(&world, t, Eigen::Vector3d(0, F, 0));
  EXPECT_NEAR(world.ObjectVelocity(1).y(), a * t, 0.05 * a * t);
  EXPECT_NEAR(way, a * t * t / 2, 0.05 * a * t * t / 2);
  // Let go, it slides to rest decelerating at μ g: v² / (2 μ g) further.
  const double v = world.ObjectVelocity(1).norm();
  const double further = Run(&world, 1.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(further, v * v / (2 * kMu * kG), 0.05 * v * v / (2 * kMu * kG));
  EXPECT_LT(world.ObjectVelocity(1).norm(), 1e-3);
  EXPECT_NEAR(world.ObjectPose(1).linear().col(2).z(), 1.0, 1e-4) << "slides without tipping";
}

TEST_F(SlidingBoxFixture, BadDynamicObjectsAreErrorsNamingThem) {
  auto expect_error = [&](const DynamicObjectConfig& d, const std::string& words) {
    SimulatedWorldConfig c;
    c.dynamic_objects.push_back(d);
    try {
      SimulatedWorld world(robot, objects, c);
      ADD_FAILURE() << "accepted " << d.name;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_error({"mug", 0.5, 0.5, 0.5}, "'mug' is not one of the objects");
  expect_error({"table", 0.5, 0.5, 0.5}, "'table' is an environment object");
  expect_error({"crate", 0.0, 0.5, 0.5}, "mass must be > 0");
  expect_error({"crate", 0.5, std::nan(""), 0.5}, "friction must be > 0");
  expect_error({"crate", 0.5, 0.5, -1}, "grip_friction must be > 0");
}

}  // namespace
}  // namespace contactfusion::scene
