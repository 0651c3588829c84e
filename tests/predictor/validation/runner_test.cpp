// The validation experiment end to end on a reduced scenario (one object, three
// directions): ground truth, detection, error and determinism; scenario errors.
#include "contactfusion/validation/runner.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/report.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kReduced = CONTACTFUSION_SOURCE_DIR "/tests/predictor/validation/data/validation_reduced.yaml";

TEST(ValidationRunner, ReducedScenarioTouchesDetectsLocalisesAndRepeats) {
  const ScenarioConfig scenario = LoadScenario(kReduced);
  ValidationOptions options;
  options.jobs = 2;
  const ValidationResults a = RunValidation(scenario, options);
  ASSERT_EQ(a.touches.size(), 3u);
  ASSERT_EQ(a.rows.size(), 2u);
  int touched = 0;
  for (const TouchResult& t : a.touches) {
    if (t.dropped) continue;
    ++touched;
    EXPECT_FALSE(t.ground_truth_W.empty()) << "direction " << t.direction;
    EXPECT_GT(t.stop_time_s, 0.0);
    // Ground truth lies on the box (8 × 12 × 20 cm on the table at z = 0.75).
    for (const Eigen::Vector3d& g : t.ground_truth_W) EXPECT_NEAR(g.z(), 0.85, 0.12);
  }
  EXPECT_GE(touched, 2) << "the box is large and the pose error 2 cm: most touches touch";
  for (const RowResult& r : a.rows) {
    EXPECT_EQ(r.total, touched);
    EXPECT_GE(r.detected, touched - 1) << r.name;
    // The F/T alone is a single-contact method: on a two-finger touch it lands between the
    // regions (the paper's ε is 5.4 cm); the fused row must be below 3 cm.
    EXPECT_LT(r.error_mean_m, &r == &a.rows.back() ? 0.03 : 0.06) << r.name;
    std::cout << r.name << ": " << r.detected << "/" << r.total << ", error " << r.error_mean_m << " m, sigma "
              << r.sigma_mean_m << " m, false " << r.false_per_s << "/s\n";
  }
  // Same seed, same results, whatever the threads did.
  options.jobs = 1;
  const ValidationResults b = RunValidation(scenario, options);
  EXPECT_EQ(ResultsJson(a).dump(), ResultsJson(b).dump());
}

TEST(ValidationRunner, ScenarioErrorsNameTheFileAndKey) {
  const std::string dir = ::testing::TempDir() + "validation_runner_test_";
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + name) << text;
    return dir + name;
  };
  const std::string base = std::string("robot: ") + CONTACTFUSION_SOURCE_DIR + "/config/robots/builtin.yaml\nobjects: " +
                           CONTACTFUSION_SOURCE_DIR + "/config/scenes/builtin_objects.yaml\nservice: " +
                           CONTACTFUSION_SOURCE_DIR + "/config/service.yaml\n";
  EXPECT_THROWS_MESSAGE(LoadScenario(write("a.yaml", base + "targets: [{object: box}]\nspeed: 2\n")), LoadError, "speed");
  EXPECT_THROWS_MESSAGE(LoadScenario(write("b.yaml", base)), LoadError, "targets");
  EXPECT_THROWS_MESSAGE(LoadScenario(write("c.yaml", "robot: nowhere.yaml\n")), LoadError, "robot: file not found");
  EXPECT_THROWS_MESSAGE(LoadScenario(write("d.yaml", base + "targets: [{object: box}]\nrows: [{name: x, sources: [ft], simulator: maybe}]\n")),
                        LoadError, "simulator: got 'maybe'");
  const ScenarioConfig unknown = LoadScenario(write("e.yaml", base + "targets: [{object: teapot}]\n"));
  EXPECT_THROWS_MESSAGE(RunValidation(unknown, {}), LoadError, "no object 'teapot'");
}

// The table's row is each figure's median over seeds; ε and σ only over the seeds that
// detected something (a seed without a detection has no ε, not ε = 0).
TEST(ValidationRunner, MedianOverSeedsSkipsSeedsWithoutDetectionsForTheError) {
  auto row = [](int detected, double error, double sigma, double false_per_s) {
    RowResult r;
    r.name = "Tactile";
    r.detected = detected;
    r.total = 40;
    r.error_mean_m = error;
    r.sigma_mean_m = sigma;
    r.false_per_s = false_per_s;
    return r;
  };
  const std::vector<std::vector<RowResult>> seeds{{row(4, 0.010, 0.001, 0.1)}, {row(1, 0.020, 0.002, 0.3)},
                                                  {row(2, 0.011, 0.003, 0.0)}, {row(0, 0.0, 0.0, 0.2)}};
  const RowResult m = MedianOverSeeds(seeds, 0);
  EXPECT_EQ(m.name, "Tactile");
  EXPECT_EQ(m.detected, 2) << "median of 4, 1, 2, 0 is 1.5, rounded";
  EXPECT_DOUBLE_EQ(m.error_mean_m, 0.011) << "median of 10, 20, 11 mm; the seed without detections left out";
  EXPECT_DOUBLE_EQ(m.sigma_mean_m, 0.002);
  EXPECT_DOUBLE_EQ(m.false_per_s, 0.15) << "false contacts count in every seed";
  EXPECT_EQ(MedianOverSeeds({{row(0, 0, 0, 0)}}, 0).error_mean_m, 0.0);
}

TEST(ValidationRunner, GeneratedApproachesAreUnitAndPointAwayFromTheRobot) {
  const auto d = GenerateApproaches(15);
  ASSERT_EQ(d.size(), 15u);
  for (const Eigen::Vector3d& v : d) {
    EXPECT_NEAR(v.norm(), 1.0, 1e-12);
    EXPECT_GT(v.x(), 0.2);
    EXPECT_LE(v.z(), 1e-12);
  }
}

}  // namespace
}  // namespace contactfusion::predictor
