#include "contactfusion/fusion/space_export.hpp"

#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "fusion/fusion_test_helpers.hpp"
#include "test_utils.hpp"

namespace contactfusion::fusion {
namespace {

using test::Cell;

HypothesisSpace MakeSpace() {
  HypothesisSpace space{HypothesisSpaceSpec{}};
  auto put = [&](const Eigen::Vector3d& p, double l, HypothesisType t) {
    Entry e;
    e.source = SourceId(1);
    e.likelihood = l;
    e.type = t;
    space.FindOrInsert(*space.grid().KeyOf(p)).entries.push_back(e);
  };
  put(Cell(0, 0, 0), 0.8, HypothesisType::kRegular);   // occupied
  put(Cell(1, 0, 0), 0.05, HypothesisType::kRegular);  // evidenced, below t_low: unknown in .bt
  put(Cell(2, 0, 0), 0.9, HypothesisType::kSupport);   // invisible
  put(Cell(3, 0, 0), 1.0, HypothesisType::kNull);      // free
  return space;
}

std::string TempPath(const std::string& name) { return ::testing::TempDir() + name; }

TEST(SpaceExportTest, BinaryTreeHasDesignSemantics) {
  const HypothesisSpace space = MakeSpace();
  const std::string path = TempPath("space.bt");
  WriteOctomap(space, 0.1, path);
  octomap::OcTree tree(path);
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.005);
  auto node = [&](int i) { return tree.search(space.grid().KeyOf(Cell(i, 0, 0))->ToOcTreeKey()); };
  ASSERT_NE(node(0), nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(node(0)));
  EXPECT_EQ(node(1), nullptr);
  EXPECT_EQ(node(2), nullptr);
  ASSERT_NE(node(3), nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(node(3)));
  std::remove(path.c_str());
}

TEST(SpaceExportTest, FullTreeStoresLogOddsOfLikelihood) {
  const HypothesisSpace space = MakeSpace();
  const std::string path = TempPath("space.ot");
  WriteOctomap(space, 0.1, path);
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
  ASSERT_NE(read, nullptr);
  auto* tree = dynamic_cast<octomap::OcTree*>(read.get());
  ASSERT_NE(tree, nullptr);
  auto value = [&](int i) -> double {
    const auto* n = tree->search(space.grid().KeyOf(Cell(i, 0, 0))->ToOcTreeKey());
    return n == nullptr ? std::nan("") : n->getLogOdds();
  };
  EXPECT_NEAR(value(0), std::log(0.8 / 0.2), 1e-5);
  EXPECT_NEAR(value(1), std::log(0.05 / 0.95), 1e-5);
  EXPECT_TRUE(std::isnan(value(2)));                    // Support only: not exported
  EXPECT_NEAR(value(3), std::log(0.001 / 0.999), 1e-4);  // Null: H = 0, clamped
  std::remove(path.c_str());
}

TEST(SpaceExportTest, PlyListsEvidencedVoxelsWithLikelihood) {
  const HypothesisSpace space = MakeSpace();
  const std::string path = TempPath("space.ply");
  WritePly(space, path);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("element vertex 2\n"), std::string::npos);
  EXPECT_NE(text.find("property double likelihood"), std::string::npos);
  EXPECT_NE(text.find(" 0.80000000000000004\n"), std::string::npos);
  std::remove(path.c_str());
}

TEST(SpaceExportTest, BadExtensionNamesThePath) {
  EXPECT_THROWS_MESSAGE(WriteOctomap(MakeSpace(), 0.1, "/tmp/space.txt"), LoadError, "/tmp/space.txt: expected");
}

}  // namespace
}  // namespace contactfusion::fusion
