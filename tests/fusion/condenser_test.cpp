#include "contactfusion/fusion/condenser.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fusion/fusion_test_helpers.hpp"

namespace contactfusion::fusion {
namespace {

using test::Cell;

// A space filled directly: each cell gets one Regular entry of source 1 with likelihood p.
struct SpaceBuilder {
  HypothesisSpace space{HypothesisSpaceSpec{}};
  void Put(const Eigen::Vector3d& p_W, double p, HypothesisType type = HypothesisType::kRegular,
           std::uint32_t source = 1) {
    Voxel& v = space.FindOrInsert(*space.grid().KeyOf(p_W));
    Entry e;
    e.source = SourceId(source);
    e.likelihood = p;
    e.type = type;
    v.entries.push_back(e);
  }
};

std::vector<Contact> CondenseAll(const CondenserSpec& spec, const HypothesisSpace& space) {
  CondenseScratch scratch;
  std::vector<Contact> contacts;
  Condense(spec, space, &scratch, &contacts);
  return contacts;
}

TEST(CondenserTest, ThresholdGivesOneContactPerVoxelAboveHigh) {
  SpaceBuilder b;
  b.Put(Cell(0, 0, 0), 0.9);
  b.Put(Cell(1, 0, 0), 0.6);   // exactly t_high: kept
  b.Put(Cell(2, 0, 0), 0.59);  // below
  CondenserSpec spec;
  spec.method = CondenseMethod::kThreshold;
  const auto contacts = CondenseAll(spec, b.space);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_TRUE(contacts[0].centroid_W.isApprox(Cell(0, 0, 0)));  // sorted by total first
  for (const auto& c : contacts) {
    EXPECT_EQ(c.sigma_m, 0.0);
    EXPECT_EQ(c.voxel_count, 1u);
  }
}

TEST(CondenserTest, ClusterSeparatesBlobsThreeCentimetresApart) {
  SpaceBuilder b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      b.Put(Cell(i, j, 0), 0.5);
      b.Put(Cell(i + 6, j, 0), 0.4);  // 6 voxels = 3 cm further along x
    }
  const auto contacts = CondenseAll(CondenserSpec{}, b.space);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[0].voxel_count, 9u);
  EXPECT_TRUE(contacts[0].centroid_W.isApprox(Cell(1, 1, 0), 1e-12));
  EXPECT_TRUE(contacts[1].centroid_W.isApprox(Cell(7, 1, 0), 1e-12));
  EXPECT_NEAR(contacts[0].total_likelihood, 4.5, 1e-12);
}

// Faces and edges connect (≤ 1.5 voxel sizes); corners alone do not.
TEST(CondenserTest, ClusterKeepsConnectedBlobWholeEdgesYesCornersNo) {
  SpaceBuilder b;
  // An L-shaped chain: face, face, then an edge step.
  b.Put(Cell(0, 0, 0), 0.5);
  b.Put(Cell(1, 0, 0), 0.5);
  b.Put(Cell(2, 0, 0), 0.5);
  b.Put(Cell(3, 1, 0), 0.5);  // edge neighbour of (2,0,0)
  b.Put(Cell(4, 2, 1), 0.5);  // corner neighbour of (3,1,0): separate
  const auto contacts = CondenseAll(CondenserSpec{}, b.space);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[0].voxel_count, 4u);
  EXPECT_EQ(contacts[1].voxel_count, 1u);
  CondenserSpec corners;
  corners.connect_distance = 1.8;  // √3 ≈ 1.73: corners connect too
  EXPECT_EQ(CondenseAll(corners, b.space).size(), 1u);
}

// σ = √(Σ w‖x − c‖² / Σ w), c = Σ w x / Σ w, w = H.
TEST(CondenserTest, SigmaAndCentroidExactForKnownCluster) {
  SpaceBuilder b;
  b.Put(Cell(0, 0, 0), 0.75);
  b.Put(Cell(1, 0, 0), 0.25);
  const auto contacts = CondenseAll(CondenserSpec{}, b.space);
  ASSERT_EQ(contacts.size(), 1u);
  const double d = 0.005;
  EXPECT_NEAR(contacts[0].centroid_W.x(), Cell(0, 0, 0).x() + 0.25 * d, 1e-15);
  EXPECT_NEAR(contacts[0].sigma_m, d * std::sqrt(0.75 * 0.0625 + 0.25 * 0.5625), 1e-15);
  EXPECT_DOUBLE_EQ(contacts[0].peak_likelihood, 0.75);
  EXPECT_DOUBLE_EQ(contacts[0].total_likelihood, 1.0);
}

TEST(CondenserTest, BelowLowSupportOnlyAndNullVoxelsAreInvisible) {
  SpaceBuilder b;
  b.Put(Cell(0, 0, 0), 0.5);
  b.Put(Cell(1, 0, 0), 0.05);                            // below t_low: not a bridge
  b.Put(Cell(2, 0, 0), 0.9, HypothesisType::kSupport);   // Support only: invisible
  b.Put(Cell(3, 0, 0), 1.0, HypothesisType::kNull);      // Null: H = 0
  b.Put(Cell(4, 0, 0), 0.5);
  const auto contacts = CondenseAll(CondenserSpec{}, b.space);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[0].voxel_count, 1u);
  EXPECT_EQ(contacts[1].voxel_count, 1u);
}

TEST(CondenserTest, CarriesSourcesAndWeightedForce) {
  SpaceBuilder b;
  b.Put(Cell(0, 0, 0), 0.5, HypothesisType::kRegular, 3);
  b.Put(Cell(0, 0, 0), 0.5, HypothesisType::kSupport, 1);
  b.Put(Cell(1, 0, 0), 0.5, HypothesisType::kRegular, 2);
  Voxel* v = b.space.FindMutable(*b.space.grid().KeyOf(Cell(0, 0, 0)));
  v->entries[0].SetForce(Eigen::Vector3d(0, 0, 4));
  const auto contacts = CondenseAll(CondenserSpec{}, b.space);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].sources, (std::vector<SourceId>{SourceId(1), SourceId(2), SourceId(3)}));
  ASSERT_TRUE(contacts[0].f_W);
  EXPECT_TRUE(contacts[0].f_W->isApprox(Eigen::Vector3d(0, 0, 4)));
}

// Sorted by total likelihood (highest first), then centroid: independent of storage order.
TEST(CondenserTest, OutputOrderIsIndependentOfInsertionOrder) {
  SpaceBuilder forward, backward;
  std::vector<std::pair<Eigen::Vector3d, double>> cells;
  for (int i = 0; i < 20; ++i) cells.push_back({Cell(i * 3, i % 4, -i), 0.2 + 0.01 * (i % 5)});
  for (const auto& [p, l] : cells) forward.Put(p, l);
  for (auto it = cells.rbegin(); it != cells.rend(); ++it) backward.Put(it->first, it->second);
  const auto a = CondenseAll(CondenserSpec{}, forward.space);
  const auto b = CondenseAll(CondenserSpec{}, backward.space);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centroid_W, b[i].centroid_W);
    if (i > 0) {
      EXPECT_GE(a[i - 1].total_likelihood, a[i].total_likelihood);
    }
  }
}

// Far-apart contacts take the hash-index path instead of the dense grid; same rules.
TEST(CondenserTest, WidelySpreadSelectionClustersTheSame) {
  SpaceBuilder b;
  for (const auto& base : {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(2000, 2000, 2000)}) {
    b.Put(Cell(base.x(), base.y(), base.z()), 0.5);
    b.Put(Cell(base.x() + 1, base.y() + 1, base.z()), 0.5);      // edge: connected
    b.Put(Cell(base.x() + 3, base.y() + 2, base.z() + 1), 0.5);  // 2 voxels off: separate
  }
  const auto contacts = CondenseAll(CondenserSpec{}, b.space);
  ASSERT_EQ(contacts.size(), 4u);
  EXPECT_EQ(contacts[0].voxel_count, 2u);
  EXPECT_EQ(contacts[1].voxel_count, 2u);
  EXPECT_TRUE(contacts[0].centroid_W.isApprox((Cell(0, 0, 0) + Cell(1, 1, 0)) / 2));
}

TEST(CondenserTest, ValidateNamesBadKeys) {
  CondenserSpec spec;
  spec.t_low = 0;
  spec.connect_distance = 0.5;
  const auto problems = Validate(spec);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].path, "t_low");
  EXPECT_EQ(problems[1].path, "connect_distance");
}

}  // namespace
}  // namespace contactfusion::fusion

namespace contactfusion::fusion {
namespace {

// peak_fraction: a weak broad tail no longer drags the centroid; 0 keeps the paper's
// Σ H x / Σ H over the whole cluster.
TEST(CondenserTest, PeakFractionTakesTheCentroidWhereTheEvidencePeaks) {
  SpaceBuilder b;
  b.Put(Cell(0, 0, 0), 0.9);
  b.Put(Cell(1, 0, 0), 0.9);
  for (int i = 2; i < 10; ++i) b.Put(Cell(i, 0, 0), 0.2);  // a tail along +x, connected
  CondenserSpec spec;
  spec.t_low = 0.1;
  auto contacts = CondenseAll(spec, b.space);
  ASSERT_EQ(contacts.size(), 1u);
  const double paper = (0.9 * Cell(0, 0, 0).x() + 0.9 * Cell(1, 0, 0).x() +
                        [&] { double s = 0; for (int i = 2; i < 10; ++i) s += 0.2 * Cell(i, 0, 0).x(); return s; }()) /
                       (1.8 + 8 * 0.2);
  EXPECT_NEAR(contacts[0].centroid_W.x(), paper, 1e-12);
  spec.peak_fraction = 0.5;
  contacts = CondenseAll(spec, b.space);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].centroid_W.x(), 0.5 * (Cell(0, 0, 0).x() + Cell(1, 0, 0).x()), 1e-12);
  EXPECT_NEAR(contacts[0].sigma_m, 0.5 * (Cell(1, 0, 0).x() - Cell(0, 0, 0).x()), 1e-12);
  EXPECT_EQ(contacts[0].voxel_count, 10u) << "the tail still belongs to the contact";
  EXPECT_NEAR(contacts[0].total_likelihood, 1.8 + 8 * 0.2, 1e-12);
  spec.peak_fraction = 1.0;
  EXPECT_FALSE(Validate(spec).empty()) << "peak_fraction must be below 1";
}

// split: two peaks joined by a weak bridge (two fingers on one object, the surface between
// them seen by the camera) are two contacts, each at its own peak, with the bridge's voxels
// shared out to the nearer peak; without split they are one centroid between the fingers.
TEST(CondenserTest, SplitSeparatesPeaksJoinedByAValley) {
  SpaceBuilder b;
  for (int i = 0; i < 2; ++i) b.Put(Cell(i, 0, 0), 0.8);       // peak A
  for (int i = 2; i < 9; ++i) b.Put(Cell(i, 0, 0), 0.2);       // valley, below 0.5 × 0.8
  for (int i = 9; i < 12; ++i) b.Put(Cell(i, 0, 0), 0.6);      // peak B, above 0.5 × 0.8
  CondenserSpec spec;
  spec.t_low = 0.1;
  spec.peak_fraction = 0.5;
  auto contacts = CondenseAll(spec, b.space);
  ASSERT_EQ(contacts.size(), 1u) << "without split, one cluster";
  spec.split = true;
  contacts = CondenseAll(spec, b.space);
  ASSERT_EQ(contacts.size(), 2u);
  // The valley is shared by distance: 2–4 are nearer A, 6–8 nearer B, and 5, reached by both
  // in the same round, goes to the side met first in key order (A).
  const Contact& a = contacts[0].centroid_W.x() < contacts[1].centroid_W.x() ? contacts[0] : contacts[1];
  const Contact& c = &a == &contacts[0] ? contacts[1] : contacts[0];
  EXPECT_NEAR(a.centroid_W.x(), 0.5 * (Cell(0, 0, 0).x() + Cell(1, 0, 0).x()), 1e-12);
  EXPECT_NEAR(c.centroid_W.x(), Cell(10, 0, 0).x(), 1e-12);
  EXPECT_EQ(a.voxel_count + c.voxel_count, 12u) << "every voxel belongs to one contact";
  EXPECT_EQ(a.voxel_count, 6u);
  EXPECT_EQ(c.voxel_count, 6u);
  EXPECT_NEAR(a.total_likelihood, 1.6 + 4 * 0.2, 1e-12);
  EXPECT_NEAR(c.total_likelihood, 1.8 + 3 * 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(a.peak_likelihood, 0.8);
  EXPECT_DOUBLE_EQ(c.peak_likelihood, 0.6);
  // A peak below the floor is not a contact of its own: it stays in the tail.
  SpaceBuilder weak;
  for (int i = 0; i < 2; ++i) weak.Put(Cell(i, 0, 0), 0.8);
  for (int i = 2; i < 9; ++i) weak.Put(Cell(i, 0, 0), 0.2);
  for (int i = 9; i < 12; ++i) weak.Put(Cell(i, 0, 0), 0.35);  // < 0.4
  contacts = CondenseAll(spec, weak.space);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].voxel_count, 12u);
  // With peak_fraction 0 every voxel is core: split changes nothing.
  spec.peak_fraction = 0.0;
  const auto whole = CondenseAll(spec, b.space);
  spec.split = false;
  const auto paper = CondenseAll(spec, b.space);
  ASSERT_EQ(whole.size(), 1u);
  ASSERT_EQ(paper.size(), 1u);
  EXPECT_EQ(whole[0].centroid_W, paper[0].centroid_W);
}

// Split keeps the output independent of how the space was filled, and allocation-free reuse
// of the scratch gives the same contacts as a fresh one.
TEST(CondenserTest, SplitIsDeterministicAndReusesItsScratch) {
  SpaceBuilder forward, backward;
  std::vector<std::pair<Eigen::Vector3d, double>> cells;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j) cells.push_back({Cell(i, j, 0), (i < 3 || i > 8) ? 0.7 + 0.01 * j : 0.15});
  for (const auto& [p, h] : cells) forward.Put(p, h);
  for (auto it = cells.rbegin(); it != cells.rend(); ++it) backward.Put(it->first, it->second);
  CondenserSpec spec;
  spec.t_low = 0.1;
  spec.peak_fraction = 0.5;
  spec.split = true;
  CondenseScratch scratch;
  std::vector<Contact> first, again;
  Condense(spec, forward.space, &scratch, &first);
  Condense(spec, backward.space, &scratch, &again);
  ASSERT_EQ(first.size(), 2u);
  ASSERT_EQ(again.size(), first.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].centroid_W, again[k].centroid_W);
    EXPECT_EQ(first[k].voxels, again[k].voxels);
    EXPECT_EQ(first[k].total_likelihood, again[k].total_likelihood);
  }
}

}  // namespace
}  // namespace contactfusion::fusion
