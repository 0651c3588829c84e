#include "contactfusion/scene/sphere_model.hpp"

#include <gtest/gtest.h>

#include <random>

#include "contactfusion/common/error.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/urdf_loader.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

double UnionDistance(const std::vector<LinkSphere>& spheres, const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : spheres) d = std::min(d, (p - s.c_L).norm() - s.radius);
  return d;
}

// Random points on a primitive's surface, in its frame.
Eigen::Vector3d SurfacePoint(const Geometry& g, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  if (g.kind == Geometry::Kind::kBox) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const int axis = static_cast<int>(rng() % 3);
    p[axis] = u(rng) < 0 ? -1 : 1;
    return p.cwiseProduct(g.size / 2);
  }
  // cylinder: lateral, or a cap
  const double a = M_PI * u(rng);
  if (rng() % 3 == 0) {
    const double rho = g.radius * std::sqrt((u(rng) + 1) / 2);
    return {rho * std::cos(a), rho * std::sin(a), (u(rng) < 0 ? -1 : 1) * g.length / 2};
  }
  return {g.radius * std::cos(a), g.radius * std::sin(a), u(rng) * g.length / 2};
}

double PrimitiveSdf(const Geometry& g, const Eigen::Vector3d& p) {
  if (g.kind == Geometry::Kind::kBox) {
    const Eigen::Vector3d q = p.cwiseAbs() - g.size / 2;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
  const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - g.radius, std::abs(p.z()) - g.length / 2);
  return d.cwiseMax(0.0).norm() + std::min(std::max(d.x(), d.y()), 0.0);
}

// On every link of the built-in robot: the union stays within the shape and every surface
// point lies within max_deviation of it; interior points are inside the union.
TEST(SphereModelTest, BuiltinRobotWithinDeviationInsideAndCovered) {
  const Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  const SphereModel model(robot.model);
  const double deviation = model.spec().max_deviation;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t l = 0; l < robot.model.links().size(); ++l) {
    const auto& link = robot.model.links()[l];
    if (link.collisions.empty()) continue;
    const auto& spheres = model.spheres(static_cast<int>(l));
    ASSERT_FALSE(spheres.empty()) << link.name;
    // Signed distance to the link's union of shapes, in the link frame.
    auto sdf = [&](const Eigen::Vector3d& p_L) {
      double d = std::numeric_limits<double>::infinity();
      for (const auto& c : link.collisions) d = std::min(d, PrimitiveSdf(c.geometry, c.X_BS.inverse() * p_L));
      return d;
    };
    for (const auto& s : spheres) ASSERT_LE(sdf(s.c_L) + s.radius, 1e-9) << link.name << ": a sphere protrudes";
    double worst = 0;
    for (const auto& c : link.collisions) {
      for (int i = 0; i < 400; ++i) {
        const Eigen::Vector3d p_L = c.X_BS * SurfacePoint(c.geometry, rng);
        if (sdf(p_L) < -1e-9) continue;  // inside another shape of the link: not on its surface
        const double d = UnionDistance(spheres, p_L);
        worst = std::max(worst, d);
        ASSERT_GE(d, -1e-9) << link.name;
      }
      // Interior points (deeper than the deviation) are inside the union.
      const Eigen::AlignedBox3d box = c.geometry.Bounds();
      for (int i = 0, checked = 0; i < 4000 && checked < 200; ++i) {
        const Eigen::Vector3d p = box.center() + 0.5 * box.sizes().cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
        if (PrimitiveSdf(c.geometry, p) > -deviation) continue;
        ++checked;
        EXPECT_LT(UnionDistance(spheres, c.X_BS * p), 0.0) << link.name << " at " << p.transpose();
      }
    }
    EXPECT_LE(worst, deviation) << link.name;
  }
  std::printf("built-in robot: %zu spheres at %.1f mm deviation\n", model.num_spheres(), deviation * 1e3);
}

TEST(SphereModelTest, DistancesAndInteriorInTheWorld) {
  const Robot robot = predictor::LoadRobot(kSource + "/config/robots/builtin.yaml");
  SphereModel model(robot.model);
  KinematicsData d(robot.model);
  ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  model.Update(d);
  // The palm is a cylinder r = 4.5 cm, 7 cm tall, on the F/T frame: 2 cm off its side.
  const Eigen::Isometry3d& X_WP = d.X_WL[*robot.model.FindLink("palm")];
  const Eigen::Vector3d side = X_WP * Eigen::Vector3d(0.045 + 0.02, 0, 0.035);
  int link = -1;
  EXPECT_NEAR(model.SignedDistance(side, 0.1, &link), 0.02, model.spec().max_deviation);
  EXPECT_EQ(robot.model.links()[link].name, "palm");
  EXPECT_EQ(model.SignedDistance(side + X_WP.linear() * Eigen::Vector3d(1, 0, 0), 0.1), 0.1);  // capped
  const Eigen::Vector3d centre = X_WP * Eigen::Vector3d(0, 0, 0.035);
  EXPECT_LT(model.SignedDistance(centre), -0.02);
  EXPECT_TRUE(model.Contains(centre, 0.01));
  EXPECT_FALSE(model.Contains(side, 0.0));
  // Just inside the palm's side by 3 mm: inside the robot, but not its 5 mm-shrunk interior.
  const Eigen::Vector3d skin = X_WP * Eigen::Vector3d(0.045 - 0.003, 0, 0.035);
  EXPECT_TRUE(model.Contains(skin, 0.0)) << model.SignedDistance(skin);
  EXPECT_FALSE(model.Contains(skin, 0.005)) << model.SignedDistance(skin);
  std::vector<double> batch;
  model.SignedDistances({side, centre}, 0.1, &batch);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_NEAR(batch[0], 0.02, 0.005);
}

TEST(SphereModelTest, MeshLinksGetAShell) {
  CF_ROBOT_MODEL(path, "kuka_iiwa/model.urdf");
  const RobotModel iiwa = LoadUrdf(path);
  const SphereModel model(iiwa);
  KinematicsData d(iiwa);
  ForwardKinematics(iiwa, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(7), &d);
  for (int l = 0; l < static_cast<int>(iiwa.links().size()); ++l) EXPECT_FALSE(model.spheres(l).empty()) << l;
  // Mesh vertices lie on the surface: within the deviation of the shell.
  const auto& link = iiwa.links()[*iiwa.FindLink("lbr_iiwa_link_3")];
  const auto& mesh = *link.collisions[0].geometry.mesh;
  double worst = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 7)
    worst = std::max(worst, std::abs(UnionDistance(model.spheres(*iiwa.FindLink("lbr_iiwa_link_3")),
                                                   link.collisions[0].X_BS * mesh.vertices[i])));
  EXPECT_LE(worst, model.spec().max_deviation);
}

TEST(SphereModelTest, BadSpecIsAnError) {
  SphereModelSpec spec;
  spec.max_deviation = 0;
  EXPECT_THROWS_MESSAGE(SphereModel(RobotModel{}, spec), LoadError, "max_deviation: got 0");
}

}  // namespace
}  // namespace contactfusion::scene
