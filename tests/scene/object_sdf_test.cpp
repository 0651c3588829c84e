#include "contactfusion/scene/object_sdf.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "contactfusion/scene/mesh_loader.hpp"

namespace contactfusion::scene {
namespace {

TEST(ObjectSdfTest, SignedDistanceAndGradientOfTheBoxMesh) {
  const std::string src = CONTACTFUSION_SOURCE_DIR;
  const ObjectSdf sdf({{Geometry::Mesh(LoadMesh(src + "/meshes/box.stl")), Eigen::Isometry3d::Identity()}}, 0.005, 0.03);
  // The box is 8 × 12 × 20 cm with its base at z = 0. Trilinear interpolation of exact
  // samples: within a few mm of the true distance (1 mm on faces, more near edges).
  EXPECT_NEAR(sdf.Distance({0, 0, 0.1}), -0.04, 3e-3);  // on the interior ridge interpolation undershoots
  EXPECT_NEAR(sdf.Distance({0.06, 0, 0.1}), 0.02, 1e-3);
  EXPECT_NEAR(sdf.Distance({0, -0.075, 0.05}), 0.015, 1e-3);
  EXPECT_NEAR(sdf.Distance({0, 0, 0.21}), 0.01, 1e-3);
  Eigen::Vector3d g;
  sdf.Distance({0.055, 0.01, 0.1}, &g);
  EXPECT_GT(g.normalized().x(), 0.99);
  EXPECT_GT(sdf.Distance({0.5, 0, 0.1}), 0.4);  // beyond the grid: a lower bound, still far
}

// The shipped sprayer is six closed parts merged into one mesh (meshes/generate_builtin.py),
// several sharing a face: the nozzle's back against the head, the body's top against the
// shoulder's base. Its sign must be that of the union of those parts everywhere (one ray per
// point, its first hits one after another, made a beam 6 cm "deep" out of the back of the head
// and holes 1 cm deep inside the shoulder).
bool InsideSprayer(const Eigen::Vector3d& p) {
  const double x = p.x(), y = p.y(), z = p.z(), r = std::hypot(x, y);
  auto frustum = [&](double r0, double r1, double z0, double z1) { return z > z0 && z < z1 && r < r0 + (r1 - r0) * (z - z0) / (z1 - z0); };
  auto box = [&](Eigen::Vector3d lo, Eigen::Vector3d hi) { return (p.array() > lo.array()).all() && (p.array() < hi.array()).all(); };
  return frustum(0.045, 0.045, 0, 0.15) || frustum(0.045, 0.016, 0.15, 0.175) || frustum(0.015, 0.015, 0.175, 0.205) ||
         box({-0.02, -0.015, 0.205}, {0.055, 0.015, 0.245}) || (x > 0.055 && x < 0.067 && std::hypot(y, z - 0.235) < 0.006) ||
         box({0.030, -0.008, 0.165}, {0.042, 0.008, 0.205});
}

TEST(ObjectSdfTest, TheSignOfAMeshOfPartsSharingFacesIsThatOfTheirUnion) {
  const std::string src = CONTACTFUSION_SOURCE_DIR;
  const ObjectSdf sdf({{Geometry::Mesh(LoadMesh(src + "/meshes/sprayer.dae")), Eigen::Isometry3d::Identity()}}, 0.005, 0.04);
  int points = 0, wrong = 0;
  double worst = 0;
  for (double x = -0.085; x < 0.107; x += 0.0025)
    for (double y = -0.085; y < 0.085; y += 0.0025)
      for (double z = -0.04; z < 0.285; z += 0.0025) {
        const double d = sdf.Distance({x, y, z});
        ++points;
        if (std::abs(d) < 0.004) continue;  // at the surface interpolation decides, not the sign
        if ((d < 0) != InsideSprayer({x, y, z})) {
          ++wrong;
          worst = std::max(worst, std::abs(d));
        }
      }
  EXPECT_GT(points, 500000);
  EXPECT_EQ(wrong, 0) << "worst |d| of a wrongly signed point: " << worst << " m";
}

// The shipped carton is its box and its gable roof, two closed parts merged, the roof's base
// face on the box's top face (meshes/generate_other_objects.py). Inside the roof the depth is
// the distance to its slopes, not to that buried face (it was: 3 mm deep where it is 13, the
// gradient pointing down into the box).
TEST(ObjectSdfTest, TheDepthIsToTheUnionsSurfaceNotToAFaceBuriedInIt) {
  const std::string src = CONTACTFUSION_SOURCE_DIR;
  const ObjectSdf sdf({{Geometry::Mesh(LoadMesh(src + "/meshes/carton.stl")), Eigen::Isometry3d::Identity()}}, 0.005, 0.03);
  // The carton is convex (7 × 9 cm, 20 cm to the eaves, 22 to the ridge along y), so inside
  // it the signed distance is the largest of its face planes' signed distances.
  const Eigen::Vector2d slope = Eigen::Vector2d(0.02, 0.035).normalized();  // the +x roof's normal in (x, z)
  auto exact = [&](const Eigen::Vector3d& p) {
    const double roof = std::max(slope.dot(Eigen::Vector2d(p.x(), p.z() - 0.22)), slope.dot(Eigen::Vector2d(-p.x(), p.z() - 0.22)));
    return std::max({std::abs(p.x()) - 0.035, std::abs(p.y()) - 0.045, -p.z(), roof});
  };
  int points = 0;
  for (double x = -0.025; x <= 0.025; x += 0.005)
    for (double z = 0.196; z <= 0.212; z += 0.002) {
      const Eigen::Vector3d p(x, 0.01, z);
      if (std::abs(x) < 0.008 || exact(p) > -0.002) continue;  // the ridge's crease: interpolation rounds it
      ++points;
      Eigen::Vector3d g;
      EXPECT_NEAR(sdf.Distance(p, &g), exact(p), 1.5e-3) << "at " << p.transpose();
      EXPECT_GT(g.z(), 0.3) << "at " << p.transpose() << ": the gradient points into the box";
    }
  EXPECT_GT(points, 30);
}

TEST(ObjectSdfTest, PrimitivesAreSignedExactly) {
  // A 10 cm cube and a cylinder (r 2 cm, 20 cm long) overlapping it by 1 cm along x.
  const ObjectSdf sdf({{Geometry::Box({0.1, 0.1, 0.1}), Eigen::Isometry3d::Identity()},
                       {Geometry::Cylinder(0.02, 0.2), Eigen::Isometry3d(Eigen::Translation3d(0.06, 0, 0))}},
                      0.005, 0.03);
  EXPECT_NEAR(sdf.Distance({0, 0, 0}), -0.05, 3e-3);     // its own depth (was a ray's to the cylinder)
  EXPECT_NEAR(sdf.Distance({0.06, 0, 0.07}), -0.02, 4e-3);  // on the cylinder's axis (a ridge: interpolation undershoots)
  EXPECT_LT(sdf.Distance({0.045, 0, 0}), 0);             // where the two overlap: inside, not even parity
  EXPECT_GT(sdf.Distance({0.06, 0.03, 0.09}), 0);        // beside the cylinder
  EXPECT_NEAR(sdf.Distance({-0.02, 0, 0.07}), 0.02, 1e-3);  // above the cube
}

}  // namespace
}  // namespace contactfusion::scene
