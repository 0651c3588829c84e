#include "contactfusion/validation/grasp_experiment.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kReduced = std::string(CONTACTFUSION_SOURCE_DIR) + "/tests/predictor/validation/data/grasp_reduced.yaml";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// One test: the reduced run takes ~20 s and CTest would repeat a fixture's setup per test.
TEST(GraspExperimentTest, FusedContactsGraspWhereOpenLoopMissesAndTheResultsDoNotDependOnTheJobs) {
  const GraspScenarioConfig scenario = LoadGraspScenario(kReduced);
  ASSERT_EQ(scenario.controllers.size(), 2u);
  GraspOptions options;
  options.seeds = {1};
  options.jobs = 2;
  const GraspResults a = RunGraspExperiment(scenario, options);
  ASSERT_EQ(a.trials.size(), 2u);
  const GraspControllerSummary& open = a.controllers[0];
  const GraspControllerSummary& fused = a.controllers[1];
  EXPECT_EQ(open.name, "open_loop");
  EXPECT_EQ(fused.name, "fused");
  int rescued = 0;
  for (const GraspTrialResult& t : a.trials) {
    const GraspOutcome& o = t.controllers[0];
    const GraspOutcome& f = t.controllers[1];
    SCOPED_TRACE("trial " + std::to_string(t.trial) + ": open loop " + o.failure + ", fused " + f.failure);
    EXPECT_TRUE(o.acted.empty()) << "open loop never acts on a contact";
    EXPECT_FALSE(f.acted.empty()) << "the fused controller acted on what it felt";
    EXPECT_LT(f.push_m, 0.01) << "contacts stop the hand before it pushes the bottle 1 cm";
    rescued += !o.success && f.success;
    if (f.success) {
      EXPECT_GE(f.rise_m, scenario.success.min_rise);
      EXPECT_LE(f.slip_m, scenario.success.max_slip);
      EXPECT_GT(f.time_to_grasp_s, 0.0);
    }
  }
  EXPECT_GE(rescued, 1) << "a trial that open loop misses and the fused contacts grasp";
  EXPECT_EQ(fused.successes, 2);
  EXPECT_LT(fused.push_median_m, open.push_median_m);
  ASSERT_EQ(a.views.size(), 2u);  // trial 0 of seed 1, per controller
  EXPECT_GT(a.views[1].t.size(), 100u);
  EXPECT_EQ(a.views[1].acted.size(), a.trials[0].controllers[1].acted.size());

  // The same seed with one job: the same results.json, byte for byte.
  options.jobs = 1;
  const GraspResults b = RunGraspExperiment(scenario, options);
  const std::string dir = testing::TempDir() + "grasp_experiment_test";
  std::filesystem::create_directories(dir);
  WriteGraspResultsJson(a, dir + "/a.json");
  WriteGraspResultsJson(b, dir + "/b.json");
  const std::string json = ReadText(dir + "/a.json");
  EXPECT_EQ(json, ReadText(dir + "/b.json"));
  for (const char* key : {"\"controllers\"", "\"push_median_m\"", "\"corrections_mean\"", "\"time_to_grasp_median_s\"",
                          "\"trials\"", "\"offset\"", "\"contacts_acted\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  WriteGraspReportHtml(a, dir + "/report.html");
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("id=\"report-data\""), std::string::npos);
  EXPECT_NE(html.find("open_loop"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos) << "opens offline";
  EXPECT_NE(GraspTableText(a).find("fused"), std::string::npos);
}

TEST(GraspScenarioTest, ErrorsNameTheFileAndKey) {
  const std::string dir = testing::TempDir() + "grasp_scenario_test";
  std::filesystem::create_directories(dir);
  const std::string shipped = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/grasp_bottle.yaml";
  auto expect = [&](const std::string& text, const std::string& words) {
    const std::string path = dir + "/bad.yaml";
    std::ofstream(path) << "base: " << shipped << "\n" << text;
    try {
      LoadGraspScenario(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const LoadError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    }
  };
  expect("object: {off_centre: [0.05, 0.01]}\n", "object.off_centre");
  expect("object: {mass: -1}\n", "object.mass");
  expect("trials: 0\n", "trials");
  expect("approach: [1, 0, 1]\n", "approach");
  expect("controllers: [{name: x, sources: [sonar]}]\n", "unknown source 'sonar'");
  expect("controllers: [{name: x, sources: [ft], refine: true}]\n", "refine");
  expect("controller: {speed: 0}\n", "controller.speed");
  expect("mirror_errors: {moved: [bottle]}\n", "surprise experiment");
  expect("bogus_key: 1\n", "bogus_key");
  {
    const std::string path = dir + "/bad.yaml";
    std::ofstream(path) << "base: nowhere.yaml\n";
    EXPECT_THROW(LoadGraspScenario(path), LoadError);
  }
  // A base is read as the shipped file says, keys given here replacing its own.
  const std::string path = dir + "/good.yaml";
  std::ofstream(path) << "base: " << shipped << "\nname: mine\nobject: {off_centre: [0, 0]}\n";
  const GraspScenarioConfig c = LoadGraspScenario(path);
  EXPECT_EQ(c.name, "mine");
  EXPECT_EQ(c.object.off_centre, (std::vector<double>{0, 0}));
  EXPECT_EQ(c.object.mass, 0.5) << "kept from the base";
  EXPECT_TRUE(std::filesystem::exists(c.robot)) << "the base's paths stay relative to its folder: " << c.robot;
  EXPECT_EQ(c.controllers.size(), 3u);
}

}  // namespace
}  // namespace contactfusion::predictor
