#include "contactfusion/generators/tactile_generator.hpp"

#include <gtest/gtest.h>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"
#include "predictor/generators/generator_test_helpers.hpp"

namespace contactfusion::generators {
namespace {

using test::BuiltinRobot;
using test::Centroid;
using test::ReadyPose;

class TactileGeneratorTest : public ::testing::Test {
 protected:
  TactileGeneratorTest() : data_(BuiltinRobot().model), grid_(0.005) {
    scene::ForwardKinematics(BuiltinRobot().model, BuiltinRobot().X_WB, ReadyPose(BuiltinRobot().model), &data_);
  }
  // All pads at zero, plus a press (Gaussian kernel σ = 2 mm, the contract's) at a pad point.
  TactileReading Reading(std::vector<std::tuple<int, Eigen::Vector3d, double>> presses) const {
    TactileReading r;
    for (const auto& pad : BuiltinRobot().tactile_pads) r.pads.emplace_back(pad.rows * pad.cols, 0.0);
    for (const auto& [pad_index, centre_P, amplitude] : presses) {
      const auto& pad = BuiltinRobot().tactile_pads[pad_index];
      for (int row = 0; row < pad.rows; ++row)
        for (int col = 0; col < pad.cols; ++col) {
          const double d2 = (pad.TaxelInPad(row, col) - centre_P).squaredNorm();
          r.pads[pad_index][row * pad.cols + col] += amplitude * std::exp(-0.5 * d2 / (0.002 * 0.002));
        }
    }
    return r;
  }
  Eigen::Vector3d World(int pad_index, const Eigen::Vector3d& p_P) const {
    const auto& pad = BuiltinRobot().tactile_pads[pad_index];
    return data_.X_WL[pad.link] * pad.X_LP * p_P;
  }
  scene::KinematicsData data_;
  fusion::VoxelGrid grid_;
};

TEST_F(TactileGeneratorTest, PressAtATaxelGivesItsWorldLocation) {
  TactileGenerator gen(BuiltinRobot(), {}, grid_);
  const auto& pad = BuiltinRobot().tactile_pads[0];
  const Eigen::Vector3d taxel = pad.TaxelInPad(2, 7);
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Reading({{0, taxel, 0.8}}), data_, &batch));
  ASSERT_FALSE(batch.hypotheses.empty());
  EXPECT_LT((Centroid(batch) - World(0, taxel)).norm(), 0.005);
  double peak = 0;
  for (const auto& h : batch.hypotheses) peak = std::max(peak, h.likelihood);
  EXPECT_NEAR(peak, 0.8, 1e-9);  // Eq. (4) floor: 0.8 / max(0.8, full scale 1)
}

TEST_F(TactileGeneratorTest, TwoSeparatedPressesGiveTwoGroups) {
  TactileGenerator gen(BuiltinRobot(), {}, grid_);
  const auto& pad = BuiltinRobot().tactile_pads[1];
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(Reading({{1, pad.TaxelInPad(1, 1), 0.9}, {1, pad.TaxelInPad(4, 12), 0.7}}), data_, &batch));
  fusion::IntegratorSpec spec;
  fusion::SourceSettings s;
  s.type = fusion::HypothesisType::kRegular;
  spec.sources["tactile"] = s;
  fusion::Integrator integrator(spec);
  batch.source = *integrator.FindSource("tactile");
  ASSERT_TRUE(integrator.Add(batch).cycle);
  fusion::CondenseScratch scratch;
  std::vector<fusion::Contact> contacts;
  fusion::Condense({}, integrator.space(), &scratch, &contacts);
  ASSERT_EQ(contacts.size(), 2u);
  const Eigen::Vector3d a = World(1, pad.TaxelInPad(1, 1)), b = World(1, pad.TaxelInPad(4, 12));
  EXPECT_LT(std::min((contacts[0].centroid_W - a).norm(), (contacts[0].centroid_W - b).norm()), 0.005);
  EXPECT_LT(std::min((contacts[1].centroid_W - a).norm(), (contacts[1].centroid_W - b).norm()), 0.005);
}

TEST_F(TactileGeneratorTest, WeakTaxelDoesNotSaturateAndBelowThresholdIsSilent) {
  TactileGenerator gen(BuiltinRobot(), {}, grid_);
  TactileReading r = Reading({});
  r.pads[2][30] = 0.1;
  r.pads[2][31] = 0.04;  // below the 5 % threshold
  fusion::HypothesisBatch batch;
  ASSERT_FALSE(gen.Generate(r, data_, &batch));
  ASSERT_EQ(batch.hypotheses.size(), 1u);
  EXPECT_NEAR(batch.hypotheses[0].likelihood, 0.1, 1e-12);  // not 1: the floor is the full scale
  ASSERT_FALSE(gen.Generate(Reading({}), data_, &batch));
  EXPECT_TRUE(batch.hypotheses.empty());
}

TEST_F(TactileGeneratorTest, BadReadingsAreRejectedWithNothingEmitted) {
  TactileGenerator gen(BuiltinRobot(), {}, grid_);
  TactileReading r = Reading({{0, Eigen::Vector3d::Zero(), 0.8}});
  r.pads[1].pop_back();
  fusion::HypothesisBatch batch;
  auto why = gen.Generate(r, data_, &batch);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("taxel_count: pad 'pad2' got 83 taxels, expected 84"), std::string::npos) << why->detail;
  EXPECT_TRUE(batch.hypotheses.empty());
  r = Reading({});
  r.pads.pop_back();
  EXPECT_NE(gen.Generate(r, data_, &batch)->detail.find("pad_count"), std::string::npos);
  r = Reading({});
  r.pads[0][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(gen.Generate(r, data_, &batch)->detail.find("nan"), std::string::npos);
  EXPECT_TRUE(batch.hypotheses.empty());
}

}  // namespace
}  // namespace contactfusion::generators
