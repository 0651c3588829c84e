#include "contactfusion/validation/paired_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace contactfusion::predictor {
namespace {

// Against the printed tables of Student's t (two-sided 95 %), to their three decimals.
TEST(PairedDifferenceTest, StudentsQuantileIsTheTablesOne) {
  const std::pair<int, double> table[] = {{1, 12.706}, {2, 4.303}, {3, 3.182}, {4, 2.776}, {5, 2.571}, {9, 2.262},
                                          {14, 2.145}, {20, 2.086}, {30, 2.042}, {60, 2.000}, {120, 1.980}};
  for (const auto& [dof, t] : table) EXPECT_NEAR(StudentT975(dof), t, 0.004) << dof;
  EXPECT_NEAR(StudentT975(100000), 1.95996, 1e-4);  // the normal's, for many pairs
}

TEST(PairedDifferenceTest, MeanIntervalMedianAndSigns) {
  // 1, 2, 3, 4, -1 and a NaN left out: mean 1.8, sd √(14.8/4), t(4) = 2.776.
  const PairedDifference d = SummarizePairedDifferences({1, 2, 3, 4, -1, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(d.n, 5);
  EXPECT_DOUBLE_EQ(d.mean, 1.8);
  EXPECT_NEAR(d.half_width_95, StudentT975(4) * std::sqrt(14.8 / 4 / 5), 1e-12);
  EXPECT_DOUBLE_EQ(d.median, 2.0);
  EXPECT_EQ(d.lower, 1);
  EXPECT_EQ(d.higher, 4);
  EXPECT_EQ(SummarizePairedDifferences({0.5}).half_width_95, std::numeric_limits<double>::infinity());
  EXPECT_EQ(SummarizePairedDifferences({}).n, 0);
  const PairedDifference ties = SummarizePairedDifferences({0, 0, 1});
  EXPECT_EQ(ties.lower + ties.higher, 1);  // a tie is neither
}

// The interval covers the true mean about 95 % of the time on small samples (15 pairs, as the
// surprise experiment's objects): a normal quantile there would cover about 93 %.
TEST(PairedDifferenceTest, TheIntervalCoversTheTrueMeanNinetyFivePercentOfTheTime) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.3, 2.0);
  int covered = 0;
  const int trials = 4000;
  for (int i = 0; i < trials; ++i) {
    std::vector<double> x(15);
    for (double& v : x) v = noise(rng);
    const PairedDifference d = SummarizePairedDifferences(x);
    covered += std::abs(d.mean - 0.3) <= d.half_width_95 ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(covered) / trials, 0.95, 0.012);
}

}  // namespace
}  // namespace contactfusion::predictor
