#include "contactfusion/fusion/integrator.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "contactfusion/common/error.hpp"
#include "contactfusion/fusion/condenser.hpp"
#include "fusion/fusion_test_helpers.hpp"
#include "test_utils.hpp"

namespace contactfusion::fusion {
namespace {

using test::Batch;
using test::Cell;
using test::LikelihoodAt;
using test::Ms;
using test::Settings;
constexpr auto kRegular = HypothesisType::kRegular;
constexpr auto kSupport = HypothesisType::kSupport;
constexpr auto kNull = HypothesisType::kNull;

// Plugs sources at t = 0 and returns their ids.
std::vector<SourceId> PlugAll(Integrator& in, const std::vector<std::pair<std::string, SourceSettings>>& sources) {
  std::vector<SourceId> ids;
  for (const auto& [name, s] : sources) {
    EXPECT_TRUE(in.Plug(name, s, Ms(0)).accepted);
    ids.push_back(*in.FindSource(name));
  }
  return ids;
}

// Limits: beyond them input is refused and counted under its own reason.
TEST(IntegratorTest, PlugsBeyondMaxSourcesAreRefusedAndCounted) {
  IntegratorSpec spec;
  spec.limits.max_sources = 3;
  Integrator in(spec);
  std::uint64_t refused = 0;
  // 80,000 plugs took over a minute (a linear search per plug over every source plugged).
  for (int i = 0; i < 80000; ++i)
    refused += in.Plug("s" + std::to_string(i), Settings(kRegular), Ms(0)).rejected[RejectReason::kTooManySources];
  EXPECT_EQ(in.Sources().size(), 3u);
  EXPECT_EQ(refused, 79997u);
  EXPECT_TRUE(IsInvalidInput(RejectReason::kTooManySources));
}

TEST(IntegratorTest, ABatchBeyondMaxHypothesesIsRefusedWhole) {
  IntegratorSpec spec;
  spec.limits.max_hypotheses_per_batch = 2;
  Integrator in(spec);
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}});
  const UpdateResult big = in.Add(Batch(ids[0], 1, kRegular, {{Cell(1, 1, 1), 0.5}, {Cell(2, 1, 1), 0.5}, {Cell(3, 1, 1), 0.5}}));
  EXPECT_FALSE(big.accepted);
  EXPECT_EQ(big.rejected[RejectReason::kBatchTooLarge], 1u);
  EXPECT_TRUE(in.Add(Batch(ids[0], 2, kRegular, {{Cell(1, 1, 1), 0.5}, {Cell(2, 1, 1), 0.5}})).accepted);
}

TEST(IntegratorTest, NewVoxelsBeyondMaxVoxelsAreDroppedAndCounted) {
  IntegratorSpec spec;
  spec.limits.max_voxels = 2;
  Integrator in(spec);
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}});
  const UpdateResult r = in.Add(Batch(ids[0], 1, kRegular, {{Cell(1, 1, 1), 0.5}, {Cell(2, 1, 1), 0.5}, {Cell(3, 1, 1), 0.5}}));
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.cycle);
  EXPECT_EQ(r.rejected[RejectReason::kSpaceFull], 1u);
  EXPECT_EQ(in.space().size(), 2u);
  EXPECT_FALSE(IsInvalidInput(RejectReason::kSpaceFull)) << "the input may be fine; the space is at its size";
}

TEST(IntegratorTest, LimitsBelowOneAreConfigErrors) {
  IntegratorSpec spec;
  spec.limits.max_voxels = 0;
  spec.limits.max_sources = -1;
  EXPECT_THROWS_MESSAGE(Integrator{spec}, LoadError, "limits.max_sources: got -1(.|\n)*limits.max_voxels: got 0");
}

TEST(IntegratorTest, InvalidSpecThrowsListingEveryProblem) {
  IntegratorSpec spec;
  spec.space.voxel_size = 0;
  spec.sources["ft"].ttl = Duration(-1);
  EXPECT_THROWS_MESSAGE(Integrator{spec}, LoadError, "space.voxel_size: got 0(.|\n)*sources.ft.ttl");
}

// Eq. (1) exact for 1, 2 and 3 sources in one voxel.
TEST(IntegratorTest, FusesOneTwoThreeSourcesByEquationOne) {
  for (int n = 1; n <= 3; ++n) {
    Integrator in{IntegratorSpec{}};
    const double p[3] = {0.5, 0.3, 0.2};
    std::vector<std::pair<std::string, SourceSettings>> s;
    for (int i = 0; i < n; ++i) s.push_back({"s" + std::to_string(i), Settings(kRegular)});
    const auto ids = PlugAll(in, s);
    UpdateResult last;
    for (int i = 0; i < n; ++i) last = in.Add(Batch(ids[i], 1, kRegular, {{Cell(1, 1, 1), p[i]}}));
    ASSERT_TRUE(last.cycle) << n;
    const double expected[3] = {0.5, 0.65, 0.72};
    EXPECT_NEAR(LikelihoodAt(in, Cell(1, 1, 1)), expected[n - 1], 1e-15) << n;
  }
}

// Eq. (1) saturates: one certain source makes the voxel certain whatever the others say (§III-B).
TEST(IntegratorTest, EquationOneSaturatesAtACertainSource) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}, {"b", Settings(kRegular)}});
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(1, 1, 1), 1.0}}));
  ASSERT_TRUE(in.Add(Batch(ids[1], 1, kRegular, {{Cell(1, 1, 1), 0.1}})).cycle);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(1, 1, 1)), 1.0);
}

// The same source twice keeps only its newest value, in both retention modes.
TEST(IntegratorTest, SameSourceKeepsNewestValueInBothRetentionModes) {
  for (Retention r : {Retention::kReplace, Retention::kAccumulate}) {
    Integrator in{IntegratorSpec{}};
    const auto ids = PlugAll(in, {{"a", Settings(kRegular, 1000, 1000, false, r)}});
    in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}, {Cell(4, 0, 0), 0.5}}));
    in.Add(Batch(ids[0], 2, kRegular, {{Cell(0, 0, 0), 0.2}}));
    const Voxel* v = in.space().Find(*in.space().grid().KeyOf(Cell(0, 0, 0)));
    ASSERT_NE(v, nullptr);
    ASSERT_EQ(v->entries.size(), 1u);
    EXPECT_DOUBLE_EQ(v->entries[0].likelihood, 0.2);
    EXPECT_EQ(v->entries[0].stamp, Ms(2));
    // replace drops the first batch's other voxel; accumulate keeps it until its ttl.
    EXPECT_EQ(LikelihoodAt(in, Cell(4, 0, 0)), r == Retention::kReplace ? -1.0 : 0.5);
  }
}

TEST(IntegratorTest, AccumulatedEntriesExpireByTheirOwnStamp) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular, 10, 1000, false, Retention::kAccumulate)}});
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}, {Cell(4, 0, 0), 0.5}}));
  in.Add(Batch(ids[0], 6, kRegular, {{Cell(0, 0, 0), 0.4}}));
  in.Tick(Ms(11));  // first batch expires; the voxel it shares with the second stays
  EXPECT_EQ(LikelihoodAt(in, Cell(4, 0, 0)), -1.0);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.4);
  in.Tick(Ms(16));
  EXPECT_EQ(in.space().size(), 0u);
}

// Expiry happens exactly when now − stamp reaches the ttl.
TEST(IntegratorTest, ExpiresExactlyAtTtl) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular, /*ttl*/ 10, /*silence*/ 1000)}});
  in.Add(Batch(ids[0], 5, kRegular, {{Cell(0, 0, 0), 0.5}}));
  in.Tick(Timestamp(Ms(15).ns() - 1));
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.5);
  in.Tick(Ms(15));
  EXPECT_EQ(LikelihoodAt(in, Cell(0, 0, 0)), -1.0);
  EXPECT_EQ(in.space().size(), 0u);  // a voxel with no live entry is deleted
}

// Support alone is never reported but raises Regular evidence arriving within its ttl.
TEST(IntegratorTest, SupportIsInvisibleAloneAndRaisesLaterRegular) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"ft", Settings(kRegular, 100, 1000)}, {"sim", Settings(kSupport, 100, 1000)}});
  in.Add(Batch(ids[1], 1, kSupport, {{Cell(2, 2, 2), 0.5}}));
  const UpdateResult r = in.Add(Batch(ids[0], 2, kRegular, {}));  // F/T sees nothing yet
  ASSERT_TRUE(r.cycle);
  EXPECT_EQ(LikelihoodAt(in, Cell(2, 2, 2)), 0.0);  // stored, unevidenced
  CondenseScratch scratch;
  std::vector<Contact> contacts;
  CondenserSpec low;
  low.t_low = 1e-9;
  Condense(low, in.space(), &scratch, &contacts);
  EXPECT_TRUE(contacts.empty());
  // Regular evidence arriving later in the Support's ttl is raised by it.
  in.Add(Batch(ids[0], 50, kRegular, {{Cell(2, 2, 2), 0.5}}));
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(2, 2, 2)), 0.75);
  Condense(low, in.space(), &scratch, &contacts);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_DOUBLE_EQ(contacts[0].peak_likelihood, 0.75);
}

// Support and Null sources do not gate by default; Regular ones do.
TEST(IntegratorTest, DefaultGatingFollowsType) {
  SourceSettings s;
  EXPECT_TRUE(s.Gates(std::nullopt));  // unknown type gates until known
  EXPECT_TRUE(s.Gates(kRegular));
  EXPECT_FALSE(s.Gates(kSupport));
  EXPECT_FALSE(s.Gates(kNull));
  s.gating = true;
  EXPECT_TRUE(s.Gates(kSupport));
}

// A Null entry deletes what is there and drops what comes later; H = 0 and type null.
TEST(IntegratorTest, NullDeletesStoredAndDropsLaterEntries) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"ft", Settings(kRegular, 100, 1000, false, Retention::kAccumulate)},
                                {"null", Settings(kNull, 100, 1000)}});
  ASSERT_TRUE(in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.9}})).cycle);
  EXPECT_FALSE(in.Add(Batch(ids[1], 2, kNull, {{Cell(0, 0, 0), 1.0}})).cycle);  // Null does not gate
  const UpdateResult r = in.Add(Batch(ids[0], 3, kRegular, {}));
  ASSERT_TRUE(r.cycle);
  EXPECT_EQ(r.rejected[RejectReason::kNulled], 1u);
  const Voxel* v = in.space().Find(*in.space().grid().KeyOf(Cell(0, 0, 0)));
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(v->entries.size(), 1u);
  EXPECT_EQ(v->ShownType(), kNull);
  EXPECT_EQ(v->Likelihood(), 0.0);
  const UpdateResult later = in.Add(Batch(ids[0], 4, kRegular, {{Cell(0, 0, 0), 0.9}, {Cell(3, 0, 0), 0.9}}));
  ASSERT_TRUE(later.cycle);
  EXPECT_EQ(later.rejected[RejectReason::kInNull], 1u);
  v = in.space().Find(*in.space().grid().KeyOf(Cell(0, 0, 0)));  // pointers die with updates
  EXPECT_EQ(v->entries.size(), 1u);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(3, 0, 0)), 0.9);
}

// A Null region acts like Null entries in every voxel it contains, without storing them.
TEST(IntegratorTest, NullRegionDeletesAndDropsWithoutMaterialisingVoxels) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"ft", Settings(kRegular, 1000, 1000)}});
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.9}, {Cell(10, 0, 0), 0.9}}));
  ASSERT_EQ(in.space().size(), 2u);
  // A 4 cm box around the origin contains Cell(0,0,0) and Cell(1,1,1), not Cell(10,0,0).
  in.SetNullRegion("base", std::make_shared<BoxNullRegion>(Eigen::Vector3d::Constant(-0.02), Eigen::Vector3d::Constant(0.02)));
  UpdateResult r = in.Add(Batch(ids[0], 2, kRegular, {{Cell(1, 1, 1), 0.5}, {Cell(10, 0, 0), 0.9}}));
  ASSERT_TRUE(r.cycle);
  EXPECT_EQ(r.rejected[RejectReason::kInNull], 1u);  // Cell(1,1,1) dropped on arrival
  EXPECT_EQ(in.space().size(), 1u);                  // nothing materialised for the region
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(10, 0, 0)), 0.9);

  // Stored entries inside a region set later are deleted (nulled) at the next cycle.
  Integrator acc{IntegratorSpec{}};
  const auto a = PlugAll(acc, {{"ft", Settings(kRegular, 1000, 1000, false, Retention::kAccumulate)}});
  acc.Add(Batch(a[0], 1, kRegular, {{Cell(0, 0, 0), 0.9}}));
  acc.SetNullRegion("base", std::make_shared<BoxNullRegion>(Eigen::Vector3d::Constant(-0.02), Eigen::Vector3d::Constant(0.02)));
  r = acc.Add(Batch(a[0], 2, kRegular, {{Cell(10, 0, 0), 0.9}}));
  EXPECT_EQ(r.rejected[RejectReason::kNulled], 1u);
  EXPECT_EQ(LikelihoodAt(acc, Cell(0, 0, 0)), -1.0);
  acc.RemoveNullRegion("base");
  acc.Add(Batch(a[0], 3, kRegular, {{Cell(0, 0, 0), 0.4}}));
  EXPECT_DOUBLE_EQ(LikelihoodAt(acc, Cell(0, 0, 0)), 0.4);
}

// A moving region: stored voxels are re-checked only after its version changes (they passed
// it on arrival), so a region that moves without saying so leaves them alone.
TEST(IntegratorTest, StoredVoxelsAreRecheckedWhenANullRegionChanges) {
  struct MovingBox final : NullRegion {
    Eigen::Vector3d centre{Eigen::Vector3d::Constant(1.0)};
    std::uint64_t v{0};
    bool Contains(const Eigen::Vector3d& p) const override { return ((p - centre).cwiseAbs().array() <= 0.02).all(); }
    std::uint64_t version() const override { return v; }
  };
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"range", Settings(kRegular, 1000, 1000, false, Retention::kAccumulate)}});
  auto box = std::make_shared<MovingBox>();
  in.SetNullRegion("hand", box);
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.9}}));
  ASSERT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.9);
  box->centre = Cell(0, 0, 0);  // moved onto the stored voxel, version unchanged
  UpdateResult r = in.Add(Batch(ids[0], 2, kRegular, {{Cell(10, 0, 0), 0.9}}));
  EXPECT_EQ(r.rejected[RejectReason::kNulled], 0u);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.9);
  box->v = 1;  // now it says so: the next cycle deletes the stored entry
  r = in.Add(Batch(ids[0], 3, kRegular, {{Cell(10, 0, 0), 0.9}}));
  EXPECT_EQ(r.rejected[RejectReason::kNulled], 1u);
  EXPECT_EQ(LikelihoodAt(in, Cell(0, 0, 0)), -1.0);
  // Arrivals are always checked against the current region.
  r = in.Add(Batch(ids[0], 4, kRegular, {{Cell(1, 0, 0), 0.9}}));
  EXPECT_EQ(r.rejected[RejectReason::kInNull], 1u);
}

// A cycle fires right after the record that leaves every active gating source buffered.
TEST(IntegratorTest, CycleFiresWhenEveryActiveGatingSourceDelivered) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}, {"b", Settings(kRegular)}, {"s", Settings(kSupport)}});
  EXPECT_FALSE(in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}})).cycle);
  EXPECT_FALSE(in.Add(Batch(ids[2], 2, kSupport, {{Cell(0, 0, 0), 0.5}})).cycle);  // non-gating
  EXPECT_EQ(in.space().size(), 0u);  // nothing fused before the cycle
  const UpdateResult r = in.Add(Batch(ids[1], 3, kRegular, {}));
  ASSERT_TRUE(r.cycle);
  EXPECT_EQ(r.cycle_stamp, Ms(3));
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.75);  // a + support fused together
  EXPECT_EQ(in.cycle_count(), 1u);
}

// Only each source's newest buffered batch is fused; older ones are `superseded`.
TEST(IntegratorTest, NewerBufferedBatchSupersedesOlder) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"fast", Settings(kRegular)}, {"slow", Settings(kRegular)}});
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}}));
  const UpdateResult r = in.Add(Batch(ids[0], 2, kRegular, {{Cell(5, 0, 0), 0.5}}));
  EXPECT_EQ(r.rejected[RejectReason::kSuperseded], 1u);
  ASSERT_TRUE(in.Add(Batch(ids[1], 3, kRegular, {})).cycle);
  EXPECT_EQ(LikelihoodAt(in, Cell(0, 0, 0)), -1.0);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(5, 0, 0)), 0.5);
}

// A silent source goes inactive at its timeout (firing the cycle it blocked) and is
// reactivated by its next batch.
TEST(IntegratorTest, SilentSourceGoesInactiveAndReactivates) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular, 1000, 50)}, {"b", Settings(kRegular, 1000, 50)}});
  EXPECT_FALSE(in.Add(Batch(ids[0], 10, kRegular, {{Cell(0, 0, 0), 0.5}})).cycle);
  EXPECT_FALSE(in.Tick(Timestamp(Ms(50).ns() - 1)).cycle);  // b silent since its plug at 0
  const UpdateResult r = in.Tick(Ms(50));
  ASSERT_TRUE(r.cycle);
  EXPECT_EQ(r.cycle_stamp, Ms(50));
  EXPECT_FALSE(in.Sources()[1].active);
  // a went silent at 60 ms too; the next batch of a reactivates it and, b being inactive, cycles.
  EXPECT_TRUE(in.Add(Batch(ids[0], 70, kRegular, {})).cycle);
  EXPECT_TRUE(in.Sources()[0].active);
  // b's next batch reactivates b: from now on cycles wait for both again.
  EXPECT_FALSE(in.Add(Batch(ids[1], 71, kRegular, {})).cycle);
  EXPECT_TRUE(in.Sources()[1].active);
  EXPECT_TRUE(in.Add(Batch(ids[0], 72, kRegular, {})).cycle);
}

// A source plugged while a cycle is being assembled gates from the next cycle.
TEST(IntegratorTest, SourcePluggedMidWaitGatesFromNextCycle) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}, {"b", Settings(kRegular)}});
  in.Add(Batch(ids[0], 1, kRegular, {}));
  EXPECT_TRUE(in.Plug("c", Settings(kRegular), Ms(2)).accepted);
  const SourceId c = *in.FindSource("c");
  EXPECT_TRUE(in.Add(Batch(ids[1], 3, kRegular, {})).cycle);  // does not wait for c
  in.Add(Batch(ids[0], 4, kRegular, {}));
  EXPECT_FALSE(in.Add(Batch(ids[1], 5, kRegular, {})).cycle);  // now it does
  EXPECT_TRUE(in.Add(Batch(c, 6, kRegular, {{Cell(0, 0, 0), 0.5}})).cycle);
}

// Unplug mid-stream deletes the source's entries at once and stops gating on it.
TEST(IntegratorTest, UnplugMidStreamDeletesEntriesAndReleasesCycle) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular, 1000, 1000)}, {"b", Settings(kRegular, 1000, 1000)}});
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}}));
  in.Add(Batch(ids[1], 2, kRegular, {{Cell(0, 0, 0), 0.5}, {Cell(3, 3, 3), 0.5}}));
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.75);
  in.Add(Batch(ids[0], 3, kRegular, {{Cell(0, 0, 0), 0.5}}));  // waits for b
  const UpdateResult r = in.Unplug("b", Ms(4));
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.cycle);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.5);
  EXPECT_EQ(LikelihoodAt(in, Cell(3, 3, 3)), -1.0);
  EXPECT_FALSE(in.FindSource("b"));
  // The old id stays invalid, even if the name is plugged again.
  EXPECT_EQ(in.Add(Batch(ids[1], 5, kRegular, {})).rejected[RejectReason::kUnknownSource], 1u);
  in.Plug("b", Settings(kRegular), Ms(6));
  EXPECT_NE(*in.FindSource("b"), ids[1]);
}

// In-batch merging: sum capped at 1 for single-contact sources, max otherwise.
TEST(IntegratorTest, MergesInBatchBySumOrMax) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"ft", Settings(kRegular, 100, 1000, /*single*/ true)},
                                {"tactile", Settings(kRegular, 100, 1000, /*single*/ false)}});
  const Eigen::Vector3d a = Cell(0, 0, 0), a2 = a + Eigen::Vector3d(0.001, 0.001, 0);  // same voxel
  const Eigen::Vector3d b = Cell(4, 0, 0), b2 = b + Eigen::Vector3d(0, 0.002, 0.001);
  in.Add(Batch(ids[0], 1, kRegular, {{a, 0.3}, {a2, 0.4}, {b, 0.7}, {b2, 0.6}}));
  in.Add(Batch(ids[1], 1, kRegular, {{Cell(0, 4, 0), 0.3}, {Cell(0, 4, 0), 0.4}}));
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, a), 0.7);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, b), 1.0);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 4, 0)), 0.4);
}

// Force is stored per entry and reported Σ pᵢ fᵢ / Σ pᵢ over live Regular entries.
TEST(IntegratorTest, ForceWeightedOverLiveEntriesDropsExpiredSource) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"long", Settings(kRegular, 1000, 1000)}, {"short", Settings(kRegular, 10, 1000)}});
  HypothesisBatch b1 = Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}});
  b1.hypotheses[0].f_W = Eigen::Vector3d(2, 0, 0);
  HypothesisBatch b2 = Batch(ids[1], 1, kRegular, {{Cell(0, 0, 0), 0.25}});
  b2.hypotheses[0].f_W = Eigen::Vector3d(0, 4, 0);
  in.Add(b1);
  ASSERT_TRUE(in.Add(b2).cycle);
  const Voxel* v = in.space().Find(*in.space().grid().KeyOf(Cell(0, 0, 0)));
  ASSERT_TRUE(v->Force());
  EXPECT_NEAR(v->Force()->x(), 1.0 / 0.75, 1e-12);
  EXPECT_NEAR(v->Force()->y(), 1.0 / 0.75, 1e-12);
  in.Tick(Ms(11));  // "short" expired
  v = in.space().Find(*in.space().grid().KeyOf(Cell(0, 0, 0)));
  ASSERT_NE(v, nullptr);
  EXPECT_TRUE(v->Force()->isApprox(Eigen::Vector3d(2, 0, 0)));
}

TEST(IntegratorTest, CountsInvalidInputAndNeverStoresIt) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  HypothesisBatch b = Batch(ids[0], 5, kRegular,
                            {{Cell(0, 0, 0), 1.5}, {Cell(0, 0, 0), -0.1}, {Eigen::Vector3d(nan, 0, 0), 0.5},
                             {Cell(0, 0, 0), nan}, {Eigen::Vector3d(1e6, 0, 0), 0.5}, {Cell(1, 0, 0), 0.5}});
  b.hypotheses.push_back({Cell(2, 0, 0), 0.5, Eigen::Vector3d(0, nan, 0)});
  UpdateResult r = in.Add(b);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.rejected[RejectReason::kLikelihoodRange], 2u);
  EXPECT_EQ(r.rejected[RejectReason::kNan], 3u);
  EXPECT_EQ(r.rejected[RejectReason::kOutOfBounds], 1u);
  EXPECT_EQ(in.space().size(), 1u);
  EXPECT_EQ(in.Add(Batch(ids[0], 5, kRegular, {})).rejected[RejectReason::kStaleStamp], 1u);
  EXPECT_EQ(in.Add(Batch(ids[0], 4, kRegular, {})).rejected[RejectReason::kStaleStamp], 1u);
  EXPECT_EQ(in.Add(Batch(ids[0], 6, kSupport, {})).rejected[RejectReason::kTypeMismatch], 1u);
  EXPECT_EQ(in.Add(Batch(SourceId(999), 7, kRegular, {})).rejected[RejectReason::kUnknownSource], 1u);
  EXPECT_EQ(in.Plug("a", Settings(kRegular), Ms(8)).rejected[RejectReason::kAlreadyPlugged], 1u);
  EXPECT_EQ(in.Unplug("zzz", Ms(8)).rejected[RejectReason::kUnknownSource], 1u);
  SourceSettings bad;
  bad.ttl = Duration(0);
  EXPECT_EQ(in.Plug("b", bad, Ms(8)).rejected[RejectReason::kInvalidSettings], 1u);
  EXPECT_EQ(in.rejected_total().InvalidTotal(), 13u);
  EXPECT_EQ(in.Sources()[0].rejected[RejectReason::kNan], 3u);
  // Rejected records do not move the clock.
  EXPECT_EQ(*in.now(), Ms(5));
}

TEST(IntegratorTest, TypeIsFixedByFirstBatchWhenNotConfigured) {
  Integrator in{IntegratorSpec{}};
  SourceSettings s;  // no type
  in.Plug("x", s, Ms(0));
  const SourceId x = *in.FindSource("x");
  EXPECT_TRUE(in.Sources()[0].gating);  // gates until known
  EXPECT_TRUE(in.Add(Batch(x, 1, kSupport, {})).accepted);
  EXPECT_FALSE(in.Sources()[0].gating);  // Support: non-gating by default
  EXPECT_EQ(in.Add(Batch(x, 2, kRegular, {})).rejected[RejectReason::kTypeMismatch], 1u);
}

TEST(IntegratorTest, ConfiguredSourcesStartSilenceTimerAtFirstRecord) {
  IntegratorSpec spec;
  spec.sources["a"] = Settings(kRegular, 100, 50);
  spec.sources["b"] = Settings(kRegular, 100, 50);
  Integrator in{spec};
  const SourceId a = *in.FindSource("a");
  EXPECT_FALSE(in.Add(Batch(a, 1000, kRegular, {})).cycle);  // b not yet silent: clock began at 1 s
  EXPECT_TRUE(in.Tick(Ms(1050)).cycle);
}

TEST(IntegratorTest, FlushFiresPartialCycle) {
  Integrator in{IntegratorSpec{}};
  const auto ids = PlugAll(in, {{"a", Settings(kRegular)}, {"b", Settings(kRegular)}});
  EXPECT_FALSE(in.Flush().cycle);  // nothing buffered
  in.Add(Batch(ids[0], 1, kRegular, {{Cell(0, 0, 0), 0.5}}));
  const UpdateResult r = in.Flush();
  EXPECT_TRUE(r.cycle);
  EXPECT_TRUE(r.partial);
  EXPECT_DOUBLE_EQ(LikelihoodAt(in, Cell(0, 0, 0)), 0.5);
}

// Random garbage never throws and never breaks the space's invariants.
TEST(IntegratorTest, RandomAbuseKeepsInvariants) {
  std::mt19937 rng(3);
  Integrator in{IntegratorSpec{}};
  std::vector<std::string> names{"a", "b", "c", "d"};
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::uniform_real_distribution<double> l(-0.2, 1.2);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e9};
  for (int step = 0; step < 5000; ++step) {
    const std::string& name = names[rng() % names.size()];
    const Timestamp t(static_cast<std::int64_t>(step) * 100000 + static_cast<std::int64_t>(rng() % 300000) - 150000);
    const int action = static_cast<int>(rng() % 20);
    if (action == 0) {
      in.Plug(name, Settings(static_cast<HypothesisType>(rng() % 3), 1 + rng() % 20, 1 + rng() % 20,
                             rng() % 2, static_cast<Retention>(rng() % 2)), t);
    } else if (action == 1) {
      in.Unplug(name, t);
    } else if (action == 2) {
      in.Tick(t);
    } else {
      HypothesisBatch b;
      b.source = in.FindSource(name).value_or(SourceId(static_cast<std::uint32_t>(rng() % 50)));
      b.stamp = t;
      b.type = static_cast<HypothesisType>(rng() % 3);
      for (int i = 0, n = static_cast<int>(rng() % 30); i < n; ++i) {
        Hypothesis h{{u(rng), u(rng), u(rng)}, l(rng), std::nullopt};
        if (rng() % 50 == 0) h.p_W[rng() % 3] = specials[rng() % 3];
        if (rng() % 3 == 0) h.f_W = Eigen::Vector3d(u(rng), u(rng), rng() % 40 == 0 ? specials[0] : u(rng));
        b.hypotheses.push_back(h);
      }
      in.Add(b);
    }
    in.space().ForEachVoxel([&](const Voxel& v) {
      ASSERT_FALSE(v.entries.empty());
      for (std::size_t i = 0; i < v.entries.size(); ++i) {
        const Entry& e = v.entries[i];
        ASSERT_GE(e.likelihood, 0.0);
        ASSERT_LE(e.likelihood, 1.0);
        ASSERT_TRUE(in.SourceName(e.source).size() > 0) << "entry of an unplugged source";
        if (i > 0) {
          ASSERT_LT(v.entries[i - 1].source, e.source);
        }
        ASSERT_FALSE(Elapsed(e.stamp, *in.now(), *[&] {
          for (const auto& s : in.Sources())
            if (s.id == e.source) return std::optional<Duration>(s.settings.ttl);
          return std::optional<Duration>(Duration::max());
        }())) << "expired entry kept";
      }
      ASSERT_GE(v.Likelihood(), 0.0);
      ASSERT_LE(v.Likelihood(), 1.0);
    });
  }
}

}  // namespace
}  // namespace contactfusion::fusion
