#include "contactfusion/fusion/hypothesis_space.hpp"

#include <gtest/gtest.h>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::fusion {
namespace {

Entry MakeEntry(std::uint32_t source, HypothesisType type, double p) {
  Entry e;
  e.source = SourceId(source);
  e.type = type;
  e.likelihood = p;
  return e;
}

TEST(HypothesisSpaceTest, RejectsBadVoxelSize) {
  HypothesisSpaceSpec spec;
  spec.voxel_size = -1;
  EXPECT_THROWS_MESSAGE(HypothesisSpace{spec}, LoadError, "voxel_size: got -1");
}

TEST(HypothesisSpaceTest, InsertFindEraseReusesStorage) {
  HypothesisSpace space(HypothesisSpaceSpec{});
  const VoxelKey a = *space.grid().KeyOf({0.01, 0.02, 0.03});
  const VoxelKey b = *space.grid().KeyOf({-0.01, 0.02, 0.03});
  space.FindOrInsert(a).entries.push_back(MakeEntry(1, HypothesisType::kRegular, 0.5));
  space.FindOrInsert(b);
  EXPECT_EQ(space.size(), 2u);
  EXPECT_EQ(space.Find(a)->entries.size(), 1u);
  space.Erase(a);
  EXPECT_EQ(space.Find(a), nullptr);
  Voxel& again = space.FindOrInsert(a);
  EXPECT_TRUE(again.entries.empty());  // a reused slot starts empty
  std::vector<VoxelKey> keys;
  space.SortedKeys(&keys);
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_LT(keys[0], keys[1]);
}

// Eq. (1) over evidenced voxels only; Null wins; Support alone has no likelihood.
TEST(VoxelTest, LikelihoodFollowsEvidenceRules) {
  Voxel v;
  v.entries = {MakeEntry(1, HypothesisType::kSupport, 0.5)};
  EXPECT_FALSE(v.IsEvidenced());
  EXPECT_EQ(v.Likelihood(), 0.0);
  EXPECT_EQ(v.ShownType(), HypothesisType::kSupport);
  v.entries.push_back(MakeEntry(2, HypothesisType::kRegular, 0.5));
  EXPECT_TRUE(v.IsEvidenced());
  EXPECT_DOUBLE_EQ(v.Likelihood(), 0.75);  // Support raises Regular evidence
  EXPECT_EQ(v.ShownType(), HypothesisType::kRegular);
  v.entries.push_back(MakeEntry(3, HypothesisType::kNull, 1.0));
  EXPECT_EQ(v.Likelihood(), 0.0);
  EXPECT_EQ(v.ShownType(), HypothesisType::kNull);
}

TEST(VoxelTest, ForceIsLikelihoodWeightedOverRegularEntries) {
  Voxel v;
  Entry a = MakeEntry(1, HypothesisType::kRegular, 0.5);
  a.SetForce(Eigen::Vector3d(2, 0, 0));
  Entry b = MakeEntry(2, HypothesisType::kRegular, 0.25);
  b.SetForce(Eigen::Vector3d(0, 4, 0));
  Entry s = MakeEntry(3, HypothesisType::kSupport, 0.9);
  s.SetForce(Eigen::Vector3d(0, 0, 100));  // Support carries no force evidence
  Entry none = MakeEntry(4, HypothesisType::kRegular, 0.9);  // no force: not in the average
  v.entries = {a, b, s, none};
  const auto f = v.Force();
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->x(), 1.0 / 0.75, 1e-12);
  EXPECT_NEAR(f->y(), 1.0 / 0.75, 1e-12);
  EXPECT_EQ(f->z(), 0.0);
}

TEST(HypothesisSpaceTest, DescribeHasEveryPaperField) {
  HypothesisSpace space(HypothesisSpaceSpec{});
  const VoxelKey k = *space.grid().KeyOf({0.001, 0.001, 0.001});
  Voxel& v = space.FindOrInsert(k);
  Entry a = MakeEntry(1, HypothesisType::kRegular, 0.5);
  a.stamp = Timestamp(10);
  a.SetForce(Eigen::Vector3d(0, 0, -3));
  Entry b = MakeEntry(2, HypothesisType::kSupport, 0.5);
  b.stamp = Timestamp(20);
  v.entries = {a, b};
  const ContactHypothesis h = space.Describe(v);
  EXPECT_TRUE(h.p_W.isApprox(Eigen::Vector3d(0.0025, 0.0025, 0.0025)));
  ASSERT_EQ(h.likelihoods.size(), 2u);
  EXPECT_EQ(h.stamp, Timestamp(20));
  EXPECT_EQ(h.type, HypothesisType::kRegular);
  EXPECT_DOUBLE_EQ(h.fused_likelihood, 0.75);
  EXPECT_DOUBLE_EQ(h.force_magnitude(), 3.0);
  EXPECT_TRUE(h.force_direction().isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_EQ(h.sources(), (std::vector<SourceId>{SourceId(1), SourceId(2)}));
}

}  // namespace
}  // namespace contactfusion::fusion
