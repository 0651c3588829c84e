#include "contactfusion/cli/validate_command.hpp"
#include "contactfusion/cli/surprise_command.hpp"
#include "contactfusion/cli/grasp_command.hpp"

#include <gtest/gtest.h>

#include <climits>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/validation/grasp_experiment.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

std::vector<int> Seeds(const std::string& text) {
  ValidateOptions o;
  o.seeds = text;
  return ParseSeeds(o);
}

TEST(ValidateCommandTest, SeedsAreWholeNumbersAndAtMostOneHundred) {
  EXPECT_EQ(Seeds("1-5"), (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(Seeds("7"), (std::vector<int>{7}));
  // The largest seed ends the loop (an int counter used to overflow and never stop).
  EXPECT_EQ(Seeds("2147483647-2147483647"), (std::vector<int>{INT_MAX}));
  EXPECT_EQ(Seeds("2147483646-2147483647").size(), 2u);
  for (const char* bad : {"1-2x", "1e3", "x", "-3", "1-", "-", "2147483648", "1.5-2"})
    EXPECT_THROWS_MESSAGE(Seeds(bad), LoadError, "--seeds: got '.*', expected A-B of whole numbers");
  EXPECT_THROWS_MESSAGE(Seeds("5-1"), LoadError, "expected A-B with A <= B");
  EXPECT_THROWS_MESSAGE(Seeds("1-101"), LoadError, "at most 100 seeds");
  ValidateOptions five;
  five.seeds = "1-6";
  EXPECT_THROWS_MESSAGE(ParseSeeds(five, 5), LoadError, "at most 5 seeds: the scenario's max_seeds");
  five.seeds = "1-5";
  EXPECT_EQ(ParseSeeds(five, 5).size(), 5u);
  ValidateOptions single;
  single.seed = 3;
  EXPECT_EQ(ParseSeeds(single), (std::vector<int>{3}));
}

TEST(ValidateCommandTest, AReportFolderThatCannotBeMadeIsAnErrorNamingTheOption) {
  const std::string file = test::WriteTempFile("not_a_folder", "x");
  ValidateOptions o;
  o.scenario = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/builtin.yaml";
  o.report = file + "/report";
  o.progress = false;
  std::ostringstream out, err;
  EXPECT_EQ(RunValidate(o, out, err), 2);  // it used to abort with a filesystem_error
  EXPECT_NE(err.str().find("--report " + file + "/report: cannot create this folder"), std::string::npos) << err.str();
}

// `surprise` takes the same options and refuses bad ones the same way, before any work.
TEST(SurpriseCommandTest, BadOptionsAreErrorsNamingTheOptionOrFile) {
  SurpriseCommandOptions command;
  ValidateOptions& o = command.common;
  o.progress = false;
  std::ostringstream out, err;
  o.scenario = "/nonexistent/surprise.yaml";
  EXPECT_EQ(RunSurprise(command, out, err), 2);
  EXPECT_NE(err.str().find("/nonexistent/surprise.yaml"), std::string::npos) << err.str();
  o.scenario = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/surprise.yaml";  // loads: the shipped file is valid
  o.jobs = 0;
  EXPECT_EQ(RunSurprise(command, out, err), 2);
  EXPECT_NE(err.str().find("--jobs: expected 1..64"), std::string::npos) << err.str();
  o.jobs = 2;
  o.seeds = "1-2x";
  EXPECT_EQ(RunSurprise(command, out, err), 2);
  EXPECT_NE(err.str().find("--seeds: got '1-2x'"), std::string::npos) << err.str();
  o.seeds = "1-1";
  command.cases = "moved,mooved";
  EXPECT_EQ(RunSurprise(command, out, err), 2);
  EXPECT_NE(err.str().find("--cases: no case 'mooved' in " + o.scenario + " (its cases: unexpected, missing, moved, normal)"),
            std::string::npos)
      << err.str();
  EXPECT_TRUE(out.str().empty());
}

// --cases keeps the named cases in the scenario's order, whatever order they are named in.
TEST(SurpriseCommandTest, CasesKeepsTheNamedCasesInTheScenariosOrder) {
  const std::string path = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/surprise.yaml";
  SurpriseScenarioConfig scenario = LoadSurpriseScenario(path);
  SurpriseScenarioConfig all = scenario;
  KeepCases("", path, &all);
  EXPECT_EQ(all.cases.size(), scenario.cases.size());
  KeepCases("normal,moved", path, &scenario);
  ASSERT_EQ(scenario.cases.size(), 2u);
  EXPECT_EQ(scenario.cases[0].name, "moved");
  EXPECT_EQ(scenario.cases[1].name, "normal");
  EXPECT_THROWS_MESSAGE(KeepCases(",", path, &scenario), LoadError, "--cases: expected case names");
}


// `grasp` too, and its --trials within the scenario's max_trials.
TEST(GraspCommandTest, BadOptionsAreErrorsNamingTheOptionOrFile) {
  GraspCommandOptions o;
  o.common.progress = false;
  std::ostringstream out, err;
  o.common.scenario = "/nonexistent/grasp.yaml";
  EXPECT_EQ(RunGrasp(o, out, err), 2);
  EXPECT_NE(err.str().find("/nonexistent/grasp.yaml"), std::string::npos) << err.str();
  o.common.scenario = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/grasp_bottle.yaml";  // the shipped file loads
  o.trials = 0;
  EXPECT_EQ(RunGrasp(o, out, err), 2);
  EXPECT_NE(err.str().find("--trials: expected 1..1000"), std::string::npos) << err.str();
  o.trials = 1001;
  EXPECT_EQ(RunGrasp(o, out, err), 2);
  o.trials = 2;
  o.common.jobs = 0;
  EXPECT_EQ(RunGrasp(o, out, err), 2);
  EXPECT_NE(err.str().find("--jobs: expected 1..64"), std::string::npos) << err.str();
  o.common.jobs = 2;
  o.common.seeds = "1-200";
  EXPECT_EQ(RunGrasp(o, out, err), 2);
  EXPECT_NE(err.str().find("--seeds"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());
  o.common.seeds = "";
  o.common.scenario = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/scenarios/grasp_bottle_noise_only.yaml";
  EXPECT_NO_THROW(LoadGraspScenario(o.common.scenario)) << "the noise-only variant loads through its base";
}

}  // namespace
}  // namespace contactfusion::predictor
