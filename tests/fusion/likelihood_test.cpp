#include "contactfusion/fusion/likelihood.hpp"

#include <gtest/gtest.h>

namespace contactfusion::fusion {
namespace {

// Eq. (2): single-contact likelihoods sum to one.
TEST(LikelihoodTest, NormaliseSingleContactSumsToOne) {
  std::vector<double> p{1, 1, 2};
  ASSERT_TRUE(NormaliseSingleContact(&p));
  EXPECT_DOUBLE_EQ(p[0], 0.25);
  EXPECT_DOUBLE_EQ(p[2], 0.5);
  std::vector<double> zero{0, 0};
  EXPECT_FALSE(NormaliseSingleContact(&zero));
  EXPECT_EQ(zero, (std::vector<double>{0, 0}));
}

// Eq. (3): binary generators emit a constant.
TEST(LikelihoodTest, BinaryIsConstant) {
  EXPECT_DOUBLE_EQ(BinaryLikelihood(0.3), 0.3);
  EXPECT_DOUBLE_EQ(BinaryLikelihood(1.7), 1.0);
}

// Eq. (4) with the floor of predictor/generators/README.md (tactile): v / max(max(v), full_scale_reference).
TEST(LikelihoodTest, ValueWithFloor) {
  EXPECT_DOUBLE_EQ(ValueLikelihood(2.0, 4.0, 0.0), 0.5);   // the paper's literal form
  EXPECT_DOUBLE_EQ(ValueLikelihood(4.0, 4.0, 0.0), 1.0);
  // One weak taxel no longer saturates: the floor sets the scale.
  EXPECT_DOUBLE_EQ(ValueLikelihood(0.1, 0.1, 1.0), 0.1);
  EXPECT_DOUBLE_EQ(ValueLikelihood(3.0, 6.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(ValueLikelihood(1.0, 0.0, 0.0), 0.0);
}

// Eq. (5): λ² / (λ² + d²), 0.5 at d = λ; the paper drops p ≤ 0.01.
TEST(LikelihoodTest, DistanceModel) {
  EXPECT_DOUBLE_EQ(DistanceLikelihood(0.0, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(DistanceLikelihood(0.01, 0.01), 0.5);
  EXPECT_DOUBLE_EQ(DistanceLikelihood(0.03, 0.01), 0.1);
  EXPECT_TRUE(KeepLikelihood(DistanceLikelihood(0.09, 0.01)));   // p ≈ 0.0122
  EXPECT_FALSE(KeepLikelihood(DistanceLikelihood(0.0995, 0.01)));  // p ≈ 0.0100
  EXPECT_FALSE(KeepLikelihood(0.01));
}

}  // namespace
}  // namespace contactfusion::fusion
