// The validation's metrics on hand-made touches whose answers are known (the contract's
// "Protocol"): one-to-one matching, recall, precision, spurious contacts, ε, top-1 and the
// calibration error.
#include "contactfusion/validation/touch_metrics.hpp"

#include <gtest/gtest.h>

namespace contactfusion::predictor {
namespace {

ReportedContact At(double x, double y, double z, double total, double confidence, double sigma = 0.004) {
  ReportedContact c;
  c.centroid_W = Eigen::Vector3d(x, y, z);
  c.total_likelihood = total;
  c.confidence = confidence;
  c.sigma_m = sigma;
  return c;
}

TEST(TouchMetrics, EachContactMatchesAtMostOneRegionAndTheSumIsMinimal) {
  // Two regions 2 cm apart; contact A lies between them (1 cm from each), B on region 1
  // 0.5 cm off. Nearest-contact ε would give both regions A or B; one to one, region 0 takes A
  // and region 1 takes B (sum 1.5 cm), not A for region 1 (which would leave region 0 alone).
  const std::vector<Eigen::Vector3d> regions{{0, 0, 0}, {0.02, 0, 0}};
  const std::vector<ReportedContact> contacts{At(0.01, 0, 0, 1.0, 0.5), At(0.025, 0, 0, 2.0, 0.5)};
  const TouchMatch m = MatchContacts(regions, contacts, 0.05);
  ASSERT_EQ(m.pairs.size(), 2u);
  EXPECT_EQ(m.pairs[0], (std::pair<int, int>{0, 0}));
  EXPECT_EQ(m.pairs[1], (std::pair<int, int>{1, 1}));
  EXPECT_NEAR(m.distance_sum_m, 0.015, 1e-12);
  EXPECT_EQ(m.strongest, 1) << "the highest total likelihood";
  EXPECT_NEAR(m.strongest_distance_m, 0.005, 1e-12);
}

TEST(TouchMetrics, MorePairsWinOverASmallerSumAndFarContactsNeverMatch) {
  // One contact near both regions and one only near region 0: the matching pairs both
  // (region 0 → the far-ish contact), rather than the single closest pair.
  const std::vector<Eigen::Vector3d> regions{{0, 0, 0}, {0.04, 0, 0}};
  const std::vector<ReportedContact> contacts{At(0.03, 0, 0, 1, 0.5), At(-0.02, 0, 0, 1, 0.5), At(0.3, 0, 0, 9, 0.5)};
  const TouchMatch m = MatchContacts(regions, contacts, 0.05);
  ASSERT_EQ(m.pairs.size(), 2u);
  EXPECT_EQ(m.pairs[0], (std::pair<int, int>{0, 1}));
  EXPECT_EQ(m.pairs[1], (std::pair<int, int>{1, 0}));
  EXPECT_FALSE(m.contact_matched[2]) << "30 cm away: beyond 5 cm";
  EXPECT_EQ(m.strongest, 2);
  EXPECT_NEAR(m.strongest_distance_m, 0.26, 1e-12);
}

TEST(TouchMetrics, ARowOfHandMadeTouchesGivesTheExpectedFigures) {
  // Touch 1: two regions, three contacts — two on the regions (1 cm and 0.4 cm off), one stray
  // (strongest, 10 cm away). Touch 2: one region, one contact 0.6 cm off (strongest).
  // Touch 3: one region, nothing reported.
  TouchRowResult t1, t2, t3;
  t1.contacts = {At(0.5, 0.0, 0.0, 5.0, 0.9), At(0.01, 0, 0, 2.0, 0.9), At(0.1, 0.004, 0, 1.0, 0.9)};
  t1.delay_s = 0.010;
  t2.contacts = {At(0.2, 0.006, 0, 3.0, 0.3, 0.002)};
  t2.delay_s = 0.030;
  ScoreTouch({{0, 0, 0}, {0.1, 0, 0}}, 0.05, &t1);
  ScoreTouch({{0.2, 0, 0}}, 0.05, &t2);
  ScoreTouch({{0.4, 0, 0}}, 0.05, &t3);
  EXPECT_TRUE(t1.detected);
  EXPECT_NEAR(t1.error_m, (0.01 + 0.004) / 2, 1e-12);
  EXPECT_FALSE(t3.detected);
  RowResult row;
  SummarizeTouches({{2, &t1}, {1, &t2}, {1, &t3}}, 0.05, 0.02, &row);
  EXPECT_EQ(row.detected, 2);
  EXPECT_EQ(row.total, 3);
  EXPECT_DOUBLE_EQ(row.recall, 3.0 / 4.0);     // 3 of 4 regions matched
  EXPECT_DOUBLE_EQ(row.precision, 3.0 / 4.0);  // 3 of 4 contacts matched
  EXPECT_DOUBLE_EQ(row.spurious_per_touch, 1.0 / 3.0);
  EXPECT_NEAR(row.error_mean_m, (0.007 + 0.006) / 2, 1e-12);  // per touch, then over touches
  EXPECT_NEAR(row.sigma_mean_m, (0.004 + 0.002) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(row.top1_hit, 1.0 / 3.0) << "only touch 2's strongest is on a region";
  EXPECT_NEAR(row.top1_error_m, 0.006, 1e-12) << "touch 1's strongest is 40 cm off: not averaged";
  EXPECT_NEAR(row.delay_median_s, 0.020, 1e-12);
  // Confidence 0.9 for three contacts of which two are real (share 2/3), 0.3 for one real
  // one: ECE = 3/4 · |2/3 − 0.9| + 1/4 · |1 − 0.3|.
  EXPECT_NEAR(row.calibration_error, 0.75 * (0.9 - 2.0 / 3.0) + 0.25 * 0.7, 1e-12);
  ASSERT_EQ(row.reliability.size(), 10u);
  EXPECT_EQ(row.reliability[9].count, 3);
  EXPECT_EQ(row.reliability[3].count, 1);
  EXPECT_DOUBLE_EQ(row.reliability[9].matched_share, 2.0 / 3.0);
}

TEST(TouchMetrics, PerfectlyCalibratedConfidenceHasNoError) {
  std::vector<std::pair<double, bool>> c;
  for (int i = 0; i < 10; ++i) c.emplace_back(0.75, i < 7 || i == 9 ? true : false);  // 8 of 10 at 0.75
  EXPECT_NEAR(CalibrationError(ReliabilityDiagram(c)), 0.05, 1e-12);
  c.clear();
  for (int i = 0; i < 4; ++i) c.emplace_back(0.25, i == 0);
  EXPECT_NEAR(CalibrationError(ReliabilityDiagram(c)), 0.0, 1e-12);
  EXPECT_EQ(CalibrationError(ReliabilityDiagram({})), 0.0);
  EXPECT_EQ(ReliabilityDiagram({{1.0, true}})[9].count, 1) << "confidence 1 falls in the last bin";
}

}  // namespace
}  // namespace contactfusion::predictor
