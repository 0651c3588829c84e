// Fitting the confidence model: on contacts drawn from a known logistic model, the fit finds
// that model back, and its confidences are calibrated on fresh draws.
#include "contactfusion/validation/confidence_fit.hpp"

#include <gtest/gtest.h>

#include <random>

#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/touch_metrics.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

std::vector<ConfidenceSample> Draw(const ConfidenceConfig& truth, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<ConfidenceSample> out;
  for (int i = 0; i < n; ++i) {
    ConfidenceSample s;
    s.features[static_cast<std::size_t>(ConfidenceFeature::kLogTotal)] = 4 * u(rng);
    s.features[static_cast<std::size_t>(ConfidenceFeature::kFelt)] = std::floor(4 * u(rng));
    s.features[static_cast<std::size_t>(ConfidenceFeature::kRange)] = u(rng) < 0.5;
    s.real = u(rng) < Confidence(truth, s.features);
    out.push_back(s);
  }
  return out;
}

TEST(ConfidenceFit, FindsTheModelThatMadeTheData) {
  ConfidenceConfig truth;
  truth.bias = -3.0;
  truth.weights.w[static_cast<std::size_t>(ConfidenceFeature::kLogTotal)] = 1.0;
  truth.weights.w[static_cast<std::size_t>(ConfidenceFeature::kFelt)] = 1.5;
  truth.weights.w[static_cast<std::size_t>(ConfidenceFeature::kRange)] = -1.0;
  const ConfidenceConfig fit = FitConfidence(Draw(truth, 20000, 1));
  EXPECT_NEAR(fit.bias, truth.bias, 0.2);
  for (auto k : {ConfidenceFeature::kLogTotal, ConfidenceFeature::kFelt, ConfidenceFeature::kRange})
    EXPECT_NEAR(fit.weights.w[static_cast<std::size_t>(k)], truth.weights.w[static_cast<std::size_t>(k)], 0.15)
        << NameOfEnum(k);
  EXPECT_EQ(fit.weights.w[static_cast<std::size_t>(ConfidenceFeature::kTactile)], 0.0) << "never varies: no weight";
  // Calibrated on draws it has not seen.
  std::vector<std::pair<double, bool>> scored;
  for (const ConfidenceSample& s : Draw(truth, 20000, 2)) scored.emplace_back(Confidence(fit, s.features), s.real);
  EXPECT_LT(CalibrationError(ReliabilityDiagram(scored)), 0.02);
}

TEST(ConfidenceFit, RefusesDataWithNothingToLearn) {
  std::vector<ConfidenceSample> all_real(10);
  for (auto& s : all_real) s.real = true;
  EXPECT_THROWS_MESSAGE(FitConfidence(all_real), LoadError, "expected both real and spurious ones");
  EXPECT_THROWS_MESSAGE(FitConfidence({}), LoadError, "got 0 contacts");
}

}  // namespace
}  // namespace contactfusion::predictor
