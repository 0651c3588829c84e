#include "contactfusion/scene/object_sdf.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace contactfusion::scene
