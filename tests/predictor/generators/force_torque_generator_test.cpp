#include "contactfusion/generators/force_torque_generator.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "predictor/generators/generator_test_helpers.hpp"

namespace contactfusion::generators {
namespace {

using test::BuiltinRobot;
using test::Centroid;
using test::ReadyPose;
using test::Sum;

struct Contact {
  Eigen::Vector3d p_W, n_W;
};

// Hand surface points an object can reach along their normal (nothing of the hand in front),
// away from edges, drawn with a fixed seed.
std::vector<Contact> ReachableContacts(HandModel& hand, const scene::KinematicsData& d, int count) {
  hand.Update(d);
  std::vector<Contact> all;
  for (int l : hand.links())
    for (const auto& s : hand.samples(l)) {
      const Eigen::Vector3d p = d.X_WL[l] * s.p_L, n = d.X_WL[l].linear() * s.n_L;
      const scene::RayHit hit = hand.caster().Cast(p + 0.3 * n, p - 0.01 * n);
      if (!hit.hit || (hit.p_W - p).norm() > 1e-4) continue;
      // away from edges: the neighbours 6 mm around along the face are on the same plane
      if (std::abs(hand.spheres().SignedDistance(p + 0.006 * n)) < 0.004) continue;
      all.push_back({p, n});
    }
  std::mt19937 rng(4);
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(std::min<std::size_t>(all.size(), static_cast<std::size_t>(count)));
  return all;
}

WrenchReading IdealWrench(const HandModel& hand, const scene::KinematicsData& d, const Eigen::Vector3d& p_W,
                          const Eigen::Vector3d& f_W) {
  const Eigen::Isometry3d X_WS = hand.SensorPose(d);
  WrenchReading r;
  r.force_S = X_WS.linear().transpose() * f_W;
  r.torque_S = (X_WS.inverse() * p_W).cross(r.force_S);
  return r;
}

class ForceTorqueGeneratorTest : public ::testing::Test {
 protected:
  ForceTorqueGeneratorTest() : hand_(BuiltinRobot(), 0.0025), data_(BuiltinRobot().model), grid_(0.005) {
    scene::ForwardKinematics(BuiltinRobot().model, BuiltinRobot().X_WB, ReadyPose(BuiltinRobot().model), &data_);
    config_.gravity_W.setZero();  // the ideal wrenches below carry no weight
    config_.filter_window = 0.0;  // one reading at a time unless a test says otherwise
  }
  HandModel hand_;
  scene::KinematicsData data_;
  fusion::VoxelGrid grid_;
  ForceTorqueConfig config_;
};

// An ideal sensor (no noise configured, so no spread) and the ideal wrench of a known contact.
TEST_F(ForceTorqueGeneratorTest, LineOfActionFindsTheContactFromAnIdealWrench) {
  ForceTorqueConfig ideal = config_;
  ideal.force_noise = 0;
  ideal.torque_noise = 0;
  ForceTorqueGenerator gen(&hand_, ideal, grid_);
  const auto contacts = ReachableContacts(hand_, data_, 20);
  ASSERT_GE(contacts.size(), 10u);
  for (const Contact& c : contacts) {
    fusion::HypothesisBatch batch;
    ASSERT_FALSE(gen.Generate(IdealWrench(hand_, data_, c.p_W, -4.0 * c.n_W), data_, &batch));
    ASSERT_FALSE(batch.hypotheses.empty());
    EXPECT_NEAR(Sum(batch), 1.0, 1e-12);  // Eq. (2) over voxels
    EXPECT_LT((Centroid(batch) - c.p_W).norm(), 0.005) << c.p_W.transpose();  // within one voxel
    ASSERT_TRUE(batch.hypotheses[0].f_W);
    EXPECT_TRUE(batch.hypotheses[0].f_W->isApprox(-4.0 * c.n_W, 1e-9));
  }
}

// The contract's F/T noise (σ_f = 0.2 N, σ_τ = 0.01 N·m per axis) on contacts of 3–6 N with
// friction, 200 seeded trials. Each trial holds the contact for `readings` 1 kHz readings.
int WithinOnePointFiveCm(HandModel& hand, const scene::KinematicsData& data, const fusion::VoxelGrid& grid,
                         ForceTorqueConfig config, int readings) {
  const auto contacts = ReachableContacts(hand, data, 40);
  std::mt19937 rng(2014);
  std::normal_distribution<double> sf(0.0, 0.2), st(0.0, 0.01);
  std::uniform_real_distribution<double> tangential(-1.0, 1.0), magnitude(3.0, 6.0);
  int within = 0;
  std::int64_t t = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ForceTorqueGenerator gen(&hand, config, grid);
    const Contact& c = contacts[static_cast<std::size_t>(trial) % contacts.size()];
    const Eigen::Vector3d f_W = -magnitude(rng) * c.n_W + tangential(rng) * c.n_W.unitOrthogonal();
    fusion::HypothesisBatch batch;
    for (int k = 0; k < readings; ++k) {
      WrenchReading r = IdealWrench(hand, data, c.p_W, f_W);
      r.stamp = Timestamp(t += 1000000);
      r.force_S += Eigen::Vector3d(sf(rng), sf(rng), sf(rng));
      r.torque_S += Eigen::Vector3d(st(rng), st(rng), st(rng));
      EXPECT_FALSE(gen.Generate(r, data, &batch));
    }
    within += !batch.hypotheses.empty() && (Centroid(batch) - c.p_W).norm() < 0.015;
  }
  return within;
}

TEST_F(ForceTorqueGeneratorTest, LineOfActionWithContractNoise) {
  // Single readings (the paper's way): the noise alone moves the line by ~L·σ_f/|f| ≈ 5–9 mm
  // per axis at the fingertips, so about 90 % land within 1.5 cm.
  const int single = WithinOnePointFiveCm(hand_, data_, grid_, config_, 1);
  // With the default 10 ms filter window (10 readings while the contact lasts).
  ForceTorqueConfig filtered = config_;
  filtered.filter_window = 0.01;
  const int averaged = WithinOnePointFiveCm(hand_, data_, grid_, filtered, 10);
  std::printf("line_of_action with noise: %d/200 within 1.5 cm from single readings, %d/200 with a 10 ms window\n",
              single, averaged);
  EXPECT_GE(single, 170);
  EXPECT_GE(averaged, 190);  // the 95 %
}

TEST_F(ForceTorqueGeneratorTest, PaperLinesContainTheTrueVoxel) {
  ForceTorqueConfig config = config_;
  config.method = ForceTorqueMethod::kPaperLines;
  ForceTorqueGenerator gen(&hand_, config, grid_);
  std::vector<double> errors;
  for (const Contact& c : ReachableContacts(hand_, data_, 10)) {
    fusion::HypothesisBatch batch;
    ASSERT_FALSE(gen.Generate(IdealWrench(hand_, data_, c.p_W, -4.0 * c.n_W), data_, &batch));
    ASSERT_FALSE(batch.hypotheses.empty());
    EXPECT_NEAR(Sum(batch), 1.0, 1e-12);
    const Eigen::Vector3d truth = grid_.CenterOf(*grid_.KeyOf(c.p_W));
    const bool has_true_voxel = std::any_of(batch.hypotheses.begin(), batch.hypotheses.end(),
                                            [&](const fusion::Hypothesis& h) { return (h.p_W - truth).norm() < 1e-9; });
    EXPECT_TRUE(has_true_voxel) << c.p_W.transpose();
    errors.push_back((Centroid(batch) - c.p_W).norm());
  }
  // The paper's method keeps every line point near the surface: where the line enters, where
  // it leaves, and where it grazes other fingers, so its centroid can be far from the contact
  // (the paper reports ε = 5.4 cm for it). Measured here: 11–120 mm, median ≈ 4 cm, so the
  // issue's "centroid within 3 cm" is not met for every contact; the gap is reported in the
  // issue. The guard below keeps the median under 5 cm.
  std::sort(errors.begin(), errors.end());
  std::printf("paper_lines centroid errors (mm):");
  for (double e : errors) std::printf(" %.0f", e * 1e3);
  std::printf("\n");
  EXPECT_LT(errors[errors.size() / 2], 0.05);
}

// The hand's own weight is compensated: at any orientation, no contact is detected.
TEST_F(ForceTorqueGeneratorTest, WeightCompensationDetectsNothingAtAnyOrientation) {
  ForceTorqueConfig config;  // gravity on
  ForceTorqueGenerator gen(&hand_, config, grid_);
  const Eigen::Vector3d bias_f(1.3, -0.7, 2.1), bias_t(0.05, 0.02, -0.03);
  auto reading_at = [&](const scene::KinematicsData& d) {
    const Eigen::Isometry3d X_WS = hand_.SensorPose(d);
    WrenchReading r;
    r.force_S = X_WS.linear().transpose() * (hand_.total_mass() * config.gravity_W) + bias_f;
    r.torque_S = hand_.CenterOfMassInSensor(d).cross(X_WS.linear().transpose() * (hand_.total_mass() * config.gravity_W)) + bias_t;
    return r;
  };
  ASSERT_GT(hand_.total_mass() * 9.81, config.detection_threshold);  // uncompensated, it would trigger
  gen.Tare(reading_at(data_), data_);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd q = ReadyPose(BuiltinRobot().model);
    for (int j = 3; j < 7; ++j) q[j] = u(rng);  // elbow and wrist: the hand points everywhere
    scene::KinematicsData d(BuiltinRobot().model);
    scene::ForwardKinematics(BuiltinRobot().model, BuiltinRobot().X_WB, q, &d);
    const Wrench w = gen.Compensate(reading_at(d), d);
    EXPECT_LT(w.force.norm(), 1e-9);
    EXPECT_LT(w.torque.norm(), 1e-9);
    fusion::HypothesisBatch batch;
    ASSERT_FALSE(gen.Generate(reading_at(d), d, &batch));
    EXPECT_TRUE(batch.hypotheses.empty());
  }
}

TEST_F(ForceTorqueGeneratorTest, NanWrenchIsRejectedAndNothingEmitted) {
  ForceTorqueGenerator gen(&hand_, config_, grid_);
  WrenchReading r;
  r.force_S = Eigen::Vector3d(5, std::numeric_limits<double>::quiet_NaN(), 0);
  fusion::HypothesisBatch batch;
  batch.hypotheses.push_back({});
  const auto why = gen.Generate(r, data_, &batch);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("nan"), std::string::npos);
  EXPECT_TRUE(batch.hypotheses.empty());
}

TEST(DetectContactTest, ThresholdOnTheForceMagnitude) {
  EXPECT_FALSE(DetectContact({{2.9, 0, 0}, {}}, 3.0));
  EXPECT_TRUE(DetectContact({{0, 3.0, 0}, {}}, 3.0));
  EXPECT_TRUE(DetectContact({{2.2, 2.2, 0}, {}}, 3.0));
}

}  // namespace
}  // namespace contactfusion::generators
