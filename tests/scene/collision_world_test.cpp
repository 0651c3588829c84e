#include "contactfusion/scene/collision_world.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "contactfusion/common/error.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/urdf_loader.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

// A two-link "robot" whose single link is a 10 cm cube at the origin, for exact checks.
RobotModel CubeRobot() {
  return ParseUrdf(R"(<robot name="cube"><link name="base"/><link name="cube">
      <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
      <joint name="slide" type="prismatic"><parent link="base"/><child link="cube"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)",
                   "/", "cube.urdf");
}

TEST(CollisionWorldTest, DistancesAndPointToSurfaceAreExactOnPrimitives) {
  const RobotModel robot = CubeRobot();
  CollisionWorld world(robot);
  KinematicsData d(robot);
  ForwardKinematics(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1), &d);
  world.SetRobotPoses(d);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.2, 0, 0);
  const int sphere = world.AddObject("ball", {{Geometry::Sphere(0.05), Eigen::Isometry3d::Identity()}}, X);
  const int cube = *robot.FindLink("cube");
  // 0.2 − 0.05 (cube half) − 0.05 (radius) = 0.1 m; 1e-6: GJK's tolerance on primitives.
  EXPECT_NEAR(world.LinkObjectDistance(cube, sphere).distance, 0.1, 1e-6);
  EXPECT_NEAR(world.DistanceToRobot(Eigen::Vector3d(0, 0, 0.08)), 0.03, 1e-6);
  EXPECT_EQ(world.DistanceToRobot(Eigen::Vector3d(0.01, 0, 0)), 0.0);  // inside
  EXPECT_NEAR(world.DistanceToObject(Eigen::Vector3d(0.2, 0, 0.1), sphere), 0.05, 1e-6);
  // With a cut-off: exact within it, and beyond it only a bound that is itself beyond it
  // (the ball's box is 0.05 m from (0.2, 0, 0.1); the surface 0.05 m too, along z).
  EXPECT_NEAR(world.DistanceToObject(Eigen::Vector3d(0.2, 0, 0.1), sphere, 0.06), 0.05, 1e-6);
  const Eigen::Vector3d corner(0.35, 0.15, 0.15);  // box distance √3·0.1, surface √3·0.15 − 0.05
  EXPECT_NEAR(world.DistanceToObject(corner, sphere), std::sqrt(3.0) * 0.15 - 0.05, 1e-6);
  EXPECT_GT(world.DistanceToObject(corner, sphere, 0.1), 0.1);
  EXPECT_NEAR(world.DistanceToObject(corner, sphere, 0.25), std::sqrt(3.0) * 0.15 - 0.05, 1e-6);
  ContactResult contacts;
  world.RobotContacts({}, &contacts);
  EXPECT_TRUE(contacts.contacts.empty());
  // Slide the cube 1 cm into the ball.
  ForwardKinematics(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Constant(1, 0.11), &d);
  world.SetRobotPoses(d);
  world.RobotContacts({}, &contacts);
  ASSERT_FALSE(contacts.contacts.empty());
  const ContactPoint& c = contacts.contacts[0];
  EXPECT_EQ(c.link, cube);
  EXPECT_EQ(c.object, sphere);
  EXPECT_NEAR(c.depth, 0.01, 1e-4);
  EXPECT_GT(c.n_W.dot(Eigen::Vector3d(-1, 0, 0)), 0.99);  // from the ball towards the cube
  EXPECT_NEAR(c.p_W.x(), 0.155, 0.006);
  EXPECT_EQ(world.LinkObjectDistance(cube, sphere).distance, 0.0);
}

TEST(CollisionWorldTest, SelfCollisionSkipsAdjacentAndAllowedPairs) {
  const RobotModel robot = ParseUrdf(R"(<robot name="chain"><link name="a"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
      <link name="b"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
      <link name="c"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0"/></joint>
      <joint name="bc" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0.05 0 0"/></joint></robot>)",
                                     "/", "chain.urdf");
  CollisionWorld world(robot);
  KinematicsData d(robot);
  ForwardKinematics(robot, Eigen::Isometry3d::Identity(), Eigen::VectorXd(0), &d);
  world.SetRobotPoses(d);
  const int a = *robot.FindLink("a"), c = *robot.FindLink("c");
  auto hits = world.SelfCollisions();
  ASSERT_EQ(hits.size(), 1u);  // a–b and b–c are adjacent; a–c overlap
  EXPECT_EQ(hits[0], std::make_pair(std::min(a, c), std::max(a, c)));
  world.AllowSelfCollision(c, a);
  EXPECT_TRUE(world.SelfCollisions().empty());
}

TEST(CollisionWorldTest, BuiltinRobotTouchesTheCylinder) {
  const Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  const auto objects = predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml");
  ASSERT_EQ(objects.size(), 4u);
  CollisionWorld world(robot.model);
  for (const auto& o : objects) world.AddObject(o.name, o.shapes, o.X_WO, o.environment);
  EXPECT_TRUE(world.is_environment(0));
  KinematicsData d(robot.model);
  ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  world.SetRobotPoses(d);
  ContactResult contacts;
  world.RobotContacts({}, &contacts);
  EXPECT_TRUE(contacts.contacts.empty());  // the zero pose points the arm up, clear of everything
  // Put the cylinder where the hand is: every contact involves a hand link and the cylinder.
  const Eigen::Vector3d palm = d.X_WL[*robot.model.FindLink("palm")].translation();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = palm + Eigen::Vector3d(0, 0, -0.05);
  world.SetObjectPose(2, X);
  world.RobotContacts({}, &contacts);
  ASSERT_FALSE(contacts.contacts.empty());
  for (const auto& c : contacts.contacts) {
    EXPECT_EQ(c.object, 2);
    EXPECT_GE(c.depth, 0.0);
  }
  const auto distances = world.Distances();
  EXPECT_EQ(distances.size(), 4u * static_cast<std::size_t>(std::count_if(
                                        robot.model.links().begin(), robot.model.links().end(),
                                        [](const Link& l) { return !l.collisions.empty(); })));
}

TEST(CollisionWorldTest, EmptyObjectIsAnError) {
  const RobotModel robot = CubeRobot();
  CollisionWorld world(robot);
  EXPECT_THROWS_MESSAGE(world.AddObject("ghost", {}, Eigen::Isometry3d::Identity()), LoadError,
                        "object 'ghost' has no shapes");
}

}  // namespace
}  // namespace contactfusion::scene
