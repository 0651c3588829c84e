#include "contactfusion/validation/surprise_experiment.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kReduced = std::string(CONTACTFUSION_SOURCE_DIR) + "/tests/predictor/validation/data/surprise_reduced.yaml";

// One run of the reduced block of every case (seed 1), checked case by case in one test: the
// run takes about a minute, and CTest would repeat it for every test of a fixture.
const SurpriseCaseResult& Case(const SurpriseResults& results, const std::string& name) {
  for (const SurpriseCaseResult& c : results.cases)
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}

TEST(SurpriseExperimentTest, EachCaseRaisesTheSurpriseItMustAndRefinementMovesTheEstimate) {
  SurpriseOptions options;
  options.seeds = {1};
  options.jobs = 2;
  const SurpriseResults results = RunSurpriseExperiment(LoadSurpriseScenario(kReduced), options);
  {
    SCOPED_TRACE("an object the mirror does not have: unexpected while touched, never before");
    const SurpriseCaseResult& c = Case(results, "unexpected");
    ASSERT_EQ(c.touches, 2);  // both touched the cylinder
    EXPECT_EQ(c.detected, 2);
    EXPECT_EQ(c.false_onsets, 0);  // nothing before the first true contact
    for (double d : c.delays_s) EXPECT_GE(d, 0.0);
  }
  {
    SCOPED_TRACE("an object taken away: missing where predicted, no contact reported");
    const SurpriseCaseResult& c = Case(results, "missing");
    ASSERT_EQ(c.touches, 2);
    EXPECT_EQ(c.detected, 2);
    EXPECT_EQ(c.touches_with_contacts, 0);
    EXPECT_EQ(c.false_onsets, 0);
    // At or after passing the predicted contact; within 50 ms here, where the camera has seen
    // through the believed volume before the hand enters it (missing at any depth).
    for (double d : c.delays_s) {
      EXPECT_GE(d, 0.0);
      EXPECT_LE(d, 0.05);
    }
  }
  {
    SCOPED_TRACE("normal touches: no surprise");
    const SurpriseCaseResult& c = Case(results, "normal");
    EXPECT_EQ(c.all_touches, 3);
    EXPECT_EQ(c.false_onsets, 0);
    EXPECT_EQ(c.detected_fused, c.measured);  // the touches themselves were detected
  }
  {
    SCOPED_TRACE("refinement moves an estimate 5 cm off toward the truth, no worse than the camera");
    const SurpriseCaseResult& c = Case(results, "moved");
    ASSERT_EQ(c.objects.size(), 1u);
    const ObjectPoseTrack& box = c.objects[0];
    EXPECT_NEAR(box.before.position_m, 0.05, 1e-9);
    ASSERT_EQ(box.refined.size(), 2u);  // after 1 and 3 touches
    EXPECT_LT(box.refined.back().position_m, 0.01);
    EXPECT_LE(box.refined.back().position_m, box.depth.back().position_m + 0.002);
    // The audit's input: the errors as vectors against the truth where the mirror's camera
    // sees it (the world's moved by the camera mount's error: 1–3 mm on these seeds), and the
    // covariance the refinement claims.
    ASSERT_EQ(box.position.size(), 2u);
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_NEAR(box.position[a].refined_error.norm(), box.refined[a].position_m, 0.005);
      EXPECT_NEAR(box.position[a].camera_error.norm(), box.depth[a].position_m, 0.005);
      EXPECT_NE(box.position[a].refined_error.norm(), box.refined[a].position_m) << "the camera's frame, not the world";
      EXPECT_GT(box.position[a].refined_covariance.ldlt().vectorD().minCoeff(), 0.0) << "positive definite";
      EXPECT_LT(box.position[a].refined_covariance.trace(), 3 * 0.02 * 0.02) << "the touches narrowed the 2 cm prior";
    }
    // The contacts not grossly worse for it. Per object refinement can cost a few millimetres
    // (this box: 1.33 → 1.43 cm since the fingers' 5 mrad threshold, each of its 3 touches
    // 2–4 mm worse) while it helps pooled over objects (better on all 10 seeds of the full
    // experiment); a broken refinement costs centimetres, which this catches.
    EXPECT_LE(c.error_refined_m, c.error_fused_m + 0.005);
    // Each measured touch's pair, whose means are the case's ε without and with refinement.
    ASSERT_EQ(static_cast<int>(c.touch_errors.size()), c.measured);
    double without = 0, with = 0;
    int n_without = 0, n_with = 0, k = 0;
    for (const TouchErrorPair& t : c.touch_errors) {
      EXPECT_EQ(t.object, "box");
      EXPECT_EQ(t.touch, ++k);  // every touch of the box measured here, in order
      if (std::isfinite(t.without_m)) without += t.without_m, ++n_without;
      if (std::isfinite(t.with_m)) with += t.with_m, ++n_with;
    }
    EXPECT_EQ(n_without, c.detected_fused);
    EXPECT_EQ(n_with, c.detected_refined);
    EXPECT_NEAR(without / n_without, c.error_fused_m, 1e-12);
    EXPECT_NEAR(with / n_with, c.error_refined_m, 1e-12);
  }
  {
    SCOPED_TRACE("the table, the page and the JSON carry every case");
    const std::string text = SurpriseTableText(results);
    const std::string dir = ::testing::TempDir();
    WriteSurpriseResultsJson(results, dir + "/surprise_results.json");
    WriteSurpriseReportHtml(results, dir + "/surprise_report.html");
    std::ifstream json_file(dir + "/surprise_results.json"), html_file(dir + "/surprise_report.html");
    const std::string json((std::istreambuf_iterator<char>(json_file)), std::istreambuf_iterator<char>());
    const std::string html((std::istreambuf_iterator<char>(html_file)), std::istreambuf_iterator<char>());
    for (const char* name : {"unexpected", "missing", "moved", "normal"}) {
      EXPECT_NE(text.find(name), std::string::npos) << name;
      EXPECT_NE(json.find(std::string("\"name\": \"") + name + "\""), std::string::npos) << name;
      EXPECT_NE(html.find(std::string("<td class=\"name\">") + name + "</td>"), std::string::npos) << name;
    }
    EXPECT_NE(text.find("Depth posterior alone"), std::string::npos);
    EXPECT_NE(text.find("moved: refined against the depth posterior alone, per object"), std::string::npos);
    EXPECT_NE(json.find("\"refinement_audit\""), std::string::npos);
    EXPECT_NE(json.find("\"refined_covariance_m2\""), std::string::npos);
    EXPECT_NE(text.find("With − without, per touch: mean ± 95 % [cm]"), std::string::npos);
    EXPECT_NE(text.find("Refined − depth, per object: mean ± 95 % [mm]"), std::string::npos);
    for (const char* key : {"\"touch_errors\"", "\"touch_difference\"", "\"pose_difference\"", "\"half_width_95_m\""})
      EXPECT_NE(json.find(key), std::string::npos) << key;
    EXPECT_EQ(html.find("<script"), std::string::npos);  // plain tables: it opens offline
  }
}

// The shipped surprise scenarios load, and the exact-robot one has the mirror's robot exact in
// both of its cases and nothing else changed from surprise.yaml's moved and normal cases.
TEST(SurpriseScenarioTest, TheShippedScenariosLoad) {
  const std::string dir = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/";
  const SurpriseScenarioConfig shipped = LoadSurpriseScenario(dir + "surprise.yaml");
  const SurpriseScenarioConfig exact = LoadSurpriseScenario(dir + "surprise_exact_robot.yaml");
  ASSERT_EQ(exact.cases.size(), 2u);
  for (const SurpriseCaseConfig& c : exact.cases) {
    EXPECT_EQ(c.mirror_errors.link_offset, 0.0) << c.name;
    const auto same = std::find_if(shipped.cases.begin(), shipped.cases.end(), [&](const auto& s) { return s.name == c.name; });
    ASSERT_NE(same, shipped.cases.end()) << c.name;
    EXPECT_GT(same->mirror_errors.link_offset, 0.0);
    EXPECT_EQ(same->mirror_errors.moved, c.mirror_errors.moved);
    EXPECT_EQ(same->targets.size(), c.targets.size());
  }
  EXPECT_EQ(LoadSurpriseScenario(dir + "surprise_other_objects.yaml").cases.size(), 1u);
}

TEST(SurpriseScenarioTest, ErrorsNameTheFileAndKey) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "surprise_scenario";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string base = "base: " + std::string(CONTACTFUSION_SOURCE_DIR) + "/tests/predictor/validation/data/validation_reduced.yaml\n";
  const std::string touch = "targets: [{object: box}]";
  EXPECT_THROWS_MESSAGE(LoadSurpriseScenario(write("a.yaml", base + "cases: [{name: a, kind: odd, " + touch + "}]\n")), LoadError,
                        "cases\\[0\\]\\.kind: got .odd.");
  EXPECT_THROWS_MESSAGE(LoadSurpriseScenario(write("b.yaml", "cases: [{name: a, kind: normal, " + touch + "}]\n")), LoadError, "base");
  EXPECT_THROWS_MESSAGE(LoadSurpriseScenario(write("c.yaml", base + "cases: [{name: a, kind: moved, " + touch +
                                                                 ", mirror_errors: {moved_min: 0.06, moved_max: 0.03}}]\n")),
                        LoadError, "cases\\[0\\]\\.mirror_errors");
  EXPECT_THROWS_MESSAGE(LoadSurpriseScenario(write("d.yaml", base + "cases: [{name: a, kind: normal}]\n")), LoadError, "cases\\[0\\]\\.targets");
  EXPECT_THROWS_MESSAGE(LoadSurpriseScenario(write("e.yaml", base + "cases: []\n")), LoadError, "cases");
}

}  // namespace
}  // namespace contactfusion::predictor
