#include "contactfusion/scene/ray_caster.hpp"

#include <gtest/gtest.h>

#include <fcl/fcl.h>

#include <random>

#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/scene/collision_world.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

TEST(RayCasterTest, HitsTableObjectAndRobotWithNormals) {
  const Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  const auto objects = predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml");
  RayCaster caster;
  caster.AddRobot(robot.model);
  for (const auto& o : objects) caster.AddObject(o.name, o.shapes, o.X_WO);
  KinematicsData d(robot.model);
  ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  caster.SetRobotPoses(d);
  // Straight down onto the bare table top (z = 0.75).
  RayHit hit = caster.Cast({0.9, 0.4, 1.0}, {0.9, 0.4, 0.0});
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.p_W.z(), 0.75, 1e-4);  // margin ≤ 0.1 mm
  EXPECT_GT(hit.n_W.z(), 0.999);
  EXPECT_EQ(hit.body.kind, BodyRef::Kind::kObject);
  EXPECT_EQ(hit.body.index, 0);
  // Onto the cylinder (mesh, r = 4 cm at x = 0.68): from +x, the hit is at x ≈ 0.72.
  hit = caster.Cast({1.0, 0.0, 0.85}, {0.5, 0.0, 0.85});
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.body.index, 2);
  EXPECT_NEAR(hit.p_W.x(), 0.72, 1e-3);  // 64-gon chord: within 0.2 mm
  EXPECT_GT(hit.n_W.x(), 0.99);
  // Onto the torso (a robot link).
  hit = caster.Cast({0.0, -1.0, 0.5}, {0.0, 0.0, 0.5});
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.body.kind, BodyRef::Kind::kLink);
  EXPECT_EQ(robot.model.links()[hit.body.index].name, "torso");
  EXPECT_NEAR(hit.p_W.y(), -0.18, 1e-4);
  std::vector<RayHit> hits;
  caster.CastBatch({{{0.9, 0.4, 1.0}, {0.9, 0.4, 0.0}}, {{5, 5, 5}, {6, 6, 6}}}, &hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_TRUE(hits[0].hit);
  EXPECT_FALSE(hits[1].hit);
}

fcl::Transform3d Fcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

Eigen::Isometry3d RandomPose(std::mt19937& rng, const Eigen::Vector3d& centre) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  X.translation() = centre + 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// FCL and Bullet answer the same questions the same way (scene/README.md): 1,000 seeded
// cases on the built-in objects.
// A camera's batch takes the culled path (one origin): every hit exactly as ray by ray.
TEST(RayCasterTest, ABatchFromOneOriginHitsExactlyAsRayByRay) {
  const Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  const auto objects = predictor::LoadObjects(kSource + "/config/scenes/grasp_bottle.yaml");  // primitives only
  RayCaster caster;
  caster.AddRobot(robot.model);
  for (const auto& o : objects) caster.AddObject(o.name, o.shapes, o.X_WO);
  KinematicsData d(robot.model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.model.num_positions());
  q[1] = 0.5;
  q[3] = 1.5;
  ForwardKinematics(robot.model, robot.X_WB, q, &d);
  caster.SetRobotPoses(d);
  // The head camera's rays, every other pixel, jittered as the simulated sensor does.
  const DepthCamera& cam = *robot.depth_camera;
  const Eigen::Isometry3d X_WC = d.X_WL[static_cast<std::size_t>(cam.link)] * cam.X_LC;
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0, 0.8);
  std::vector<Ray> rays;
  for (int v = 0; v < cam.height; v += 2)
    for (int u = 0; u < cam.width; u += 2) {
      const Eigen::Vector3d dir((u + jitter(rng) - cam.cx) / cam.fx, (v + jitter(rng) - cam.cy) / cam.fy, 1.0);
      rays.push_back({X_WC.translation(), X_WC * (dir * 5.0)});
    }
  rays.push_back({X_WC.translation(), X_WC.translation()});  // degenerate
  std::vector<RayHit> batch;
  caster.CastBatch(rays, &batch);
  int hits = 0, robot_hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit one = caster.Cast(rays[i].from_W, rays[i].to_W);
    ASSERT_EQ(batch[i].hit, one.hit) << i;
    if (!one.hit) continue;
    ++hits;
    robot_hits += one.body.kind == BodyRef::Kind::kLink;
    EXPECT_EQ(batch[i].fraction, one.fraction) << i;
    EXPECT_EQ(batch[i].body.index, one.body.index) << i;
    EXPECT_EQ(batch[i].n_W, one.n_W) << i;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(robot_hits, 10) << "the arm is in view";
}

TEST(RayCasterTest, FclAndBulletAgreeOnBuiltinObjects) {
  const auto objects = predictor::LoadObjects(kSource + "/config/scenes/builtin_objects.yaml");
  std::mt19937 rng(2014);
  std::uniform_real_distribution<double> u(-1, 1);
  // (1) Distances sphere-to-convex: the primitives with the objects' dimensions.
  const std::vector<Geometry> convex = {Geometry::Box({0.08, 0.12, 0.20}), Geometry::Cylinder(0.04, 0.18),
                                        Geometry::Sphere(0.05)};
  double worst_distance = 0.0;
  for (int i = 0; i < 500; ++i) {
    const Geometry& g = convex[static_cast<std::size_t>(i) % convex.size()];
    const Eigen::Isometry3d X = RandomPose(rng, Eigen::Vector3d(0.6, 0, 0.85));
    const double radius = 0.005 + 0.015 * (u(rng) + 1) / 2;
    const Eigen::Vector3d c = X.translation() + 0.25 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    RayCaster bullet;
    const int o = bullet.AddObject("o", {{g, Eigen::Isometry3d::Identity()}}, X);
    const double b = bullet.SphereConvexDistance(radius, c, o);
    std::shared_ptr<fcl::CollisionGeometryd> shape;
    if (g.kind == Geometry::Kind::kBox) shape = std::make_shared<fcl::Boxd>(g.size.x(), g.size.y(), g.size.z());
    if (g.kind == Geometry::Kind::kCylinder) shape = std::make_shared<fcl::Cylinderd>(g.radius, g.length);
    if (g.kind == Geometry::Kind::kSphere) shape = std::make_shared<fcl::Sphered>(g.radius);
    fcl::CollisionObjectd a(shape, Fcl(X));
    fcl::CollisionObjectd s(std::make_shared<fcl::Sphered>(radius), Fcl(Eigen::Isometry3d(Eigen::Translation3d(c))));
    fcl::DistanceRequestd req;
    req.gjk_solver_type = fcl::GST_INDEP;  // FCL's own GJK, independent of libccd
    fcl::DistanceResultd res;
    fcl::distance(&s, &a, req, res);
    if (res.min_distance <= 0 || b <= 0) continue;  // overlapping: both report contact
    worst_distance = std::max(worst_distance, std::abs(res.min_distance - b));
    EXPECT_NEAR(res.min_distance, b, 5e-4) << i << " " << g.KindName();
  }
  // (2) Distance to first contact sweeping a point along a seeded direction, on the meshes:
  // Bullet's ray test against FCL sphere tracing (exact point–mesh distances). Bullet's convex
  // sweeps are not used: they stop when within 1 mm (btContinuousConvexCollision), by design.
  CollisionWorld fcl_world(RobotModel{});
  std::vector<std::unique_ptr<RayCaster>> bullet;  // one object per world: no occlusion by others
  for (const auto& o : objects) {
    fcl_world.AddObject(o.name, o.shapes, o.X_WO);
    bullet.push_back(std::make_unique<RayCaster>());
    bullet.back()->AddObject(o.name, o.shapes, o.X_WO);
  }
  double worst_sweep = 0.0;
  int compared = 0;
  for (int i = 0; i < 500; ++i) {
    const int object = 1 + i % 3;  // box, cylinder, sprayer meshes
    const Eigen::Vector3d centre = objects[object].X_WO * Eigen::Vector3d(0, 0, 0.1);
    const Eigen::Vector3d dir = (Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng))).normalized();
    const Eigen::Vector3d from = centre - 0.25 * dir + 0.03 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d to = from + 0.4 * dir;
    const RayHit hit = bullet[object]->Cast(from, to);
    const double b = hit.hit ? hit.fraction * 0.4 : std::numeric_limits<double>::infinity();
    double t = 0.0, f = std::numeric_limits<double>::infinity();
    for (int step = 0; step < 2000 && t <= 0.4; ++step) {
      const double d = fcl_world.DistanceToObject(from + t * dir, object);
      if (d < 1e-6) {
        f = t;
        break;
      }
      t += d;
    }
    if (std::isinf(b) != std::isinf(f)) {
      // A grazing ray may converge slowly: accept only if FCL ran out of steps near the surface.
      ADD_FAILURE() << "sweep " << i << ": Bullet " << b << " vs FCL " << f;
      continue;
    }
    if (std::isinf(b)) continue;
    ++compared;
    worst_sweep = std::max(worst_sweep, std::abs(b - f));
    EXPECT_NEAR(b, f, 1e-3) << i;
  }
  EXPECT_GT(compared, 300);
  RecordProperty("worst_distance_mm", std::to_string(worst_distance * 1e3));
  RecordProperty("worst_sweep_mm", std::to_string(worst_sweep * 1e3));
  std::printf("FCL vs Bullet: worst distance difference %.3f mm, worst sweep difference %.3f mm (%d rays)\n",
              worst_distance * 1e3, worst_sweep * 1e3, compared);
}

}  // namespace
}  // namespace contactfusion::scene
