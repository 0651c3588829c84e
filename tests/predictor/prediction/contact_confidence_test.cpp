// The contacts' confidence (contact_confidence.hpp): its features, the logistic model, the
// selection by min_confidence, and the shipped model's rules on the cases it must get right.
#include "contactfusion/prediction/contact_confidence.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "contactfusion/io/confidence_config_yaml.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

// Source ids as a service plugs them: ft 0, tactile 1, finger 2, range 3, motion 4, simulator 5.
const ConfidenceSources kSources{{fusion::SourceId(0)}, {fusion::SourceId(1)}, {fusion::SourceId(2)},
                                 {fusion::SourceId(3)}, {fusion::SourceId(4)}, {fusion::SourceId(5)}};

fusion::Contact Made(double total, std::vector<int> sources, double peak = 0.5, double sigma = 0.004) {
  fusion::Contact c;
  c.total_likelihood = total;
  c.peak_likelihood = peak;
  c.sigma_m = sigma;
  for (int s : sources) c.sources.push_back(fusion::SourceId(static_cast<std::uint16_t>(s)));
  std::sort(c.sources.begin(), c.sources.end());
  return c;
}

double F(const ContactFeatures& f, ConfidenceFeature k) { return f[static_cast<std::size_t>(k)]; }

TEST(ContactConfidence, FeaturesSayWhatEvidencesEachContact) {
  const std::vector<fusion::Contact> contacts{Made(2.0, {0, 2, 4}), Made(8.0, {3, 5}, 0.9, 0.006)};
  std::vector<ContactFeatures> f;
  ComputeFeatures(contacts, kSources, &f);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(F(f[0], ConfidenceFeature::kFelt), 2.0) << "F/T and finger";
  EXPECT_EQ(F(f[0], ConfidenceFeature::kForce), 1.0);
  EXPECT_EQ(F(f[0], ConfidenceFeature::kFinger), 1.0);
  EXPECT_EQ(F(f[0], ConfidenceFeature::kRange), 0.0);
  EXPECT_EQ(F(f[0], ConfidenceFeature::kMotion), 1.0);
  EXPECT_EQ(F(f[0], ConfidenceFeature::kFirst), 0.0);
  EXPECT_DOUBLE_EQ(F(f[0], ConfidenceFeature::kRelative), 0.25);
  EXPECT_DOUBLE_EQ(F(f[0], ConfidenceFeature::kLogTotal), std::log(3.0));
  EXPECT_EQ(F(f[1], ConfidenceFeature::kFelt), 0.0) << "range and Support feel nothing";
  EXPECT_EQ(F(f[1], ConfidenceFeature::kFirst), 1.0);
  EXPECT_EQ(F(f[1], ConfidenceFeature::kSimulator), 1.0);
  EXPECT_DOUBLE_EQ(F(f[1], ConfidenceFeature::kPeak), 0.9);
  EXPECT_DOUBLE_EQ(F(f[1], ConfidenceFeature::kSigmaCm), 0.6);
}

TEST(ContactConfidence, TheModelIsALogisticOfTheWeightedFeatures) {
  ConfidenceConfig model;
  ContactFeatures f{};
  EXPECT_DOUBLE_EQ(Confidence(model, f), 0.5) << "uncalibrated: 0.5 for every contact";
  model.bias = -1.0;
  model.weights.w[static_cast<std::size_t>(ConfidenceFeature::kFelt)] = 2.0;
  f[static_cast<std::size_t>(ConfidenceFeature::kFelt)] = 1.0;
  EXPECT_DOUBLE_EQ(Confidence(model, f), 1.0 / (1.0 + std::exp(-1.0)));
}

TEST(ContactConfidence, SelectionDropsTheUnlikelyAndKeepsOrder) {
  ConfidenceConfig model;  // felt contacts 0.88, the rest 0.12
  model.bias = -2.0;
  model.weights.w[static_cast<std::size_t>(ConfidenceFeature::kFelt)] = 4.0;
  std::vector<fusion::Contact> contacts{Made(9, {3}), Made(5, {0}), Made(3, {3, 5}), Made(1, {2})};
  SelectedContacts selected;
  SelectContacts(model, {0.5, false, false}, kSources, &contacts, &selected);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[0].total_likelihood, 5);
  EXPECT_EQ(contacts[1].total_likelihood, 1);
  ASSERT_EQ(selected.confidence.size(), 2u);
  EXPECT_NEAR(selected.confidence[0], 1.0 / (1.0 + std::exp(-2.0)), 1e-12);
  EXPECT_EQ(F(selected.features[0], ConfidenceFeature::kRelative), 5.0 / 9.0) << "relative to the cycle's strongest, dropped or not";
  SelectContacts(model, {0.0, false, false}, kSources, &contacts, &selected);
  EXPECT_EQ(contacts.size(), 2u) << "min_confidence 0 keeps every contact";
}

TEST(ContactConfidence, ARangeOnlyClusterBesideAFeltContactIsNotReported) {
  // The camera sees the object's surface close to the finger that touches it: a strong
  // range-only cluster next to the felt one. Felt rule on: only the felt one is left, and it
  // is the cycle's strongest for its features.
  std::vector<fusion::Contact> contacts{Made(40, {3}), Made(12, {0, 2, 4})};
  SelectedContacts selected;
  SelectContacts(ConfidenceConfig{}, {0.0, true, false}, kSources, &contacts, &selected);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].total_likelihood, 12);
  EXPECT_EQ(F(selected.features[0], ConfidenceFeature::kFirst), 1.0);
  // With no feeling source fused (a range-only row), the rule does not apply.
  ConfidenceSources range_only = kSources;
  range_only.ft.clear();
  range_only.tactile.clear();
  range_only.finger.clear();
  contacts = {Made(40, {3}), Made(12, {3})};
  SelectContacts(ConfidenceConfig{}, {0.0, true, false}, range_only, &contacts, &selected);
  EXPECT_EQ(contacts.size(), 2u);
}

TEST(ContactConfidence, WhenNothingIsConfidentTheStrongestFeltContactIsStillReported) {
  ConfidenceConfig model;  // every contact 0.12
  model.bias = -2.0;
  std::vector<fusion::Contact> contacts{Made(3, {0}), Made(9, {0, 4}), Made(20, {3})};
  SelectedContacts selected;
  SelectContacts(model, {0.5, true, true}, kSources, &contacts, &selected);
  ASSERT_EQ(contacts.size(), 1u) << "the range-only one is not felt; of the felt ones the strongest";
  EXPECT_EQ(contacts[0].total_likelihood, 9);
  EXPECT_NEAR(selected.confidence[0], 1.0 / (1.0 + std::exp(2.0)), 1e-12) << "with its own low confidence";
  contacts = {Made(3, {0}), Made(9, {0, 4})};
  SelectContacts(model, {0.5, true, false}, kSources, &contacts, &selected);
  EXPECT_TRUE(contacts.empty()) << "keep_strongest off";
}

TEST(ContactConfidence, BadModelsAreRefusedNamingTheKey) {
  const std::string path = test::WriteTempFile("confidence.yaml", "bias: 1\nweights: {felt: .nan}\n");
  EXPECT_THROWS_MESSAGE(LoadConfidenceConfig(path), LoadError, "weights.felt: got nan, expected a finite number");
  const std::string unknown = test::WriteTempFile("confidence2.yaml", "bias: 1\nweights: {feltt: 2}\n");
  EXPECT_THROWS_MESSAGE(LoadConfidenceConfig(unknown), LoadError, "feltt");
  ConfidenceConfig model;
  model.weights.w[3] = 0.25;
  model.bias = -0.5;
  const ConfidenceConfig back = LoadConfidenceConfig(test::WriteTempFile("confidence3.yaml", SaveConfidenceConfig(model)));
  EXPECT_EQ(back.weights.w, model.weights.w);
  EXPECT_EQ(back.bias, model.bias);
}

}  // namespace
}  // namespace contactfusion::predictor

namespace contactfusion::predictor {
namespace {

// The shipped configuration's rules (config/service.yaml with config/confidence.yaml) on the
// cases they exist for. Source ids as kSources; every source fused, the simulator too.
struct Shipped {
  ConfidenceConfig model;
  SelectionRules rules;
  Shipped() {
    const ServiceSetup setup = LoadServiceSetup(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml");
    model = setup.confidence;
    rules = {setup.config.min_confidence, setup.config.require_felt, setup.config.keep_strongest};
  }
  std::vector<double> Reported(std::vector<fusion::Contact> contacts) const {
    SelectedContacts selected;
    SelectContacts(model, rules, kSources, &contacts, &selected);
    std::vector<double> totals;
    for (const fusion::Contact& c : contacts) totals.push_back(c.total_likelihood);
    return totals;
  }
};

TEST(ShippedContactRules, TwoFingersOnOneObjectAreTwoContacts) {
  const Shipped s;
  EXPECT_GT(s.rules.min_confidence, 0.0) << "the shipped service selects";
  // Both fingers felt by their deflection and the F/T, covered by the simulator's Support.
  EXPECT_EQ(s.Reported({Made(40, {0, 2, 4, 5}, 0.9), Made(30, {2, 4, 5}, 0.85)}), (std::vector<double>{40, 30}));
}

TEST(ShippedContactRules, AnFtContactWithRangeOnTheObjectsFarSideIsOneContact) {
  const Shipped s;
  // The camera sees the far side of the object near another finger: range evidence only.
  EXPECT_EQ(s.Reported({Made(35, {0, 4, 5}, 0.9), Made(45, {3, 5}, 0.95)}), (std::vector<double>{35}));
}

TEST(ShippedContactRules, AWeakTailOfTheForceLineIsNotAContact) {
  const Shipped s;
  // The line of action leaves the hand on its other side: a few weak voxels there.
  EXPECT_EQ(s.Reported({Made(35, {0, 2, 4, 5}, 0.9), Made(0.3, {0, 4}, 0.05)}), (std::vector<double>{35}));
}

}  // namespace
}  // namespace contactfusion::predictor
