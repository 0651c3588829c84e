#include "contactfusion/fusion/voxel_key.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <limits>
#include <random>

namespace contactfusion::fusion {
namespace {

// The grid must be bit-identical to OctoMap's, so OctoMap's key and ray tools apply.
TEST(VoxelGridTest, MatchesOcTreeKeysAndCentres) {
  std::mt19937 rng(7);
  for (double res : {0.005, 0.01, 0.0037}) {
    VoxelGrid grid(res);
    octomap::OcTree tree(res);
    std::uniform_real_distribution<double> u(-50.0 * res * 100, 50.0 * res * 100);
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      octomap::OcTreeKey expected;
      ASSERT_TRUE(tree.coordToKeyChecked(p.x(), p.y(), p.z(), expected));
      const auto key = grid.KeyOf(p);
      ASSERT_TRUE(key.has_value());
      EXPECT_EQ(key->ToOcTreeKey(), expected);
      const Eigen::Vector3d c = grid.CenterOf(*key);
      for (int a = 0; a < 3; ++a) EXPECT_EQ(c[a], tree.keyToCoord(expected[a]));
    }
  }
}

TEST(VoxelGridTest, RejectsNonFiniteAndOutOfRange) {
  VoxelGrid grid(0.005);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(grid.KeyOf({nan, 0, 0}));
  EXPECT_FALSE(grid.KeyOf({0, inf, 0}));
  EXPECT_FALSE(grid.KeyOf({0, 0, 1e300}));
  // The tree spans ±32768 voxels: 163.84 m at 5 mm.
  EXPECT_TRUE(grid.KeyOf({163.8, 0, 0}));
  EXPECT_FALSE(grid.KeyOf({163.85, 0, 0}));
  EXPECT_TRUE(grid.KeyOf({-163.84, 0, 0}));
  EXPECT_FALSE(grid.KeyOf({-163.841, 0, 0}));
}

TEST(VoxelKeyTest, PackRoundTripAndOrder) {
  VoxelKey a;
  a.k[0] = 1;
  a.k[1] = 65535;
  a.k[2] = 3;
  EXPECT_EQ(VoxelKey::FromPacked(a.Packed()), a);
  VoxelKey b = a;
  b.k[0] = 2;
  b.k[1] = 0;
  EXPECT_LT(a, b);  // x key dominates the order
}

}  // namespace
}  // namespace contactfusion::fusion
