#include "contactfusion/cli/fuse_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "contactfusion/fusion/rejection.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;
const std::string kExample = kSource + "/config/examples/two_contacts.jsonl";

struct FuseRun {
  int code;
  std::string out;
  std::string err;
};

FuseRun Fuse(FuseOptions options, const std::string& stdin_text = "") {
  std::istringstream in(stdin_text);
  std::ostringstream out, err;
  const int code = RunFuse(options, in, out, err);
  return {code, out.str(), err.str()};
}

// The shipped example plugs its sources itself: it fuses without a --config.
FuseOptions Example() {
  FuseOptions o;
  o.input = kExample;
  return o;
}

std::string Temp(const std::string& name) { return ::testing::TempDir() + name; }
std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped example: a touch at A seen by F/T, tactile and motion support, and one at B
// seen only by tactile.
TEST(FuseCommandTest, ExampleFindsBothContacts) {
  const FuseRun r = Fuse(Example());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["cycles"].size(), 10u);  // one per F/T batch: F/T alone gates
  const auto& last = doc["cycles"].back();
  EXPECT_EQ(last["stamp_ns"], 10000000);
  const auto& contacts = last["contacts"];
  ASSERT_GE(contacts.size(), 2u);
  const auto near = [](const nlohmann::json& c, double x, double y, double z) {
    return std::abs(c["centroid"][0].get<double>() - x) < 0.005 && std::abs(c["centroid"][1].get<double>() - y) < 0.005 &&
           std::abs(c["centroid"][2].get<double>() - z) < 0.005;
  };
  EXPECT_TRUE(near(contacts[0], 0.400, 0.100, 0.800)) << contacts[0];
  EXPECT_EQ(contacts[0]["sources"], nlohmann::json({"ft", "motion", "tactile"}));
  EXPECT_NEAR(contacts[0]["force"][2].get<double>(), -4.0, 0.5);
  EXPECT_TRUE(near(contacts[1], 0.430, 0.050, 0.805)) << contacts[1];
  EXPECT_EQ(contacts[1]["sources"], nlohmann::json({"tactile"}));
  EXPECT_TRUE(contacts[1]["force"].is_null());
  EXPECT_EQ(doc["rejected_total"]["nan"], 0);
  EXPECT_EQ(doc["rejected_total"].size(), fusion::kRejectReasonCount);  // the whole published list
}

TEST(FuseCommandTest, SameInputTwiceGivesIdenticalBytes) {
  FuseOptions o = Example();
  o.voxels = true;
  const FuseRun a = Fuse(o), b = Fuse(o);
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  // Through a file too.
  o.output = Temp("first.json");
  ASSERT_EQ(Fuse(o).code, 0);
  EXPECT_EQ(Slurp(o.output), a.out);
}

TEST(FuseCommandTest, VoxelsListTypesAndHideSupportOnly) {
  FuseOptions o = Example();
  o.voxels = true;
  const auto doc = nlohmann::json::parse(Fuse(o).out);
  const auto& voxels = doc["cycles"].back()["voxels"];
  int null_count = 0;
  for (const auto& v : voxels) {
    EXPECT_NE(v["type"], "support");
    if (v["type"] == "null") {
      ++null_count;
      EXPECT_EQ(v["likelihood"], 0.0);
      EXPECT_EQ(v["sources"], nlohmann::json({{"base", 1.0}}));
    }
  }
  EXPECT_EQ(null_count, 36);  // the 6 × 6 base patch
}

// Batches of a source nobody plugged: named on standard error, and when nothing at all was
// fused the run exits 3 (its output still written), never a silent 0.
TEST(FuseCommandTest, EveryRecordRejectedIsLoud) {
  FuseOptions o;
  o.input = "-";
  const std::string in =
      R"({"source": "ft", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [0, 0, 0], "l": 0.7}]})" "\n"
      R"({"source": "ft", "type": "regular", "stamp_ns": 2, "hypotheses": [{"p": [0, 0, 0], "l": 0.7}]})" "\n";
  const FuseRun r = Fuse(o, in);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("<stdin>:1: source 'ft' is not plugged"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("<stdin>:2: source 'ft'"), std::string::npos) << "named once: " << r.err;
  EXPECT_NE(r.err.find("every record was rejected"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["rejected_total"]["unknown_source"], 2);
}

TEST(FuseCommandTest, RefusesToWriteOverItsInput) {
  const std::string input = Temp("FuseCommandTest.own.jsonl");
  std::ofstream(input) << Slurp(kExample);
  FuseOptions o;
  o.input = input;
  o.output = input;
  const FuseRun r = Fuse(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is the input; refusing to write over it"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(input), Slurp(kExample));
}

TEST(FuseCommandTest, OutputsAreWrittenThroughLinksAndIntoDevices) {
  // Through a symbolic link the file it names gets the document (the link was replaced).
  const std::string file = Temp("FuseCommandTest.linked.json"), link = Temp("FuseCommandTest.link.json");
  std::ofstream(file) << "before\n";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(file, link);
  FuseOptions o = Example();
  o.output = link;
  EXPECT_EQ(Fuse(o).code, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(Slurp(file).rfind("{", 0), 0u) << Slurp(file);
  // A device is written in place (/dev/stdout was renamed over): /dev/null stays a device.
  o.output = "/dev/null";
  EXPECT_EQ(Fuse(o).code, 0);
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST(FuseCommandTest, AnEndlessLineIsAnErrorNotAnEndlessRead) {
  // /dev/zero as input grew to gigabytes before failing: lines are capped at 64 MiB.
  FuseOptions o;
  o.input = "/dev/zero";
  const FuseRun r = Fuse(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/dev/zero:1: a line longer than 64 MiB"), std::string::npos) << r.err;
  o.input = ::testing::TempDir();
  EXPECT_EQ(Fuse(o).code, 2) << "a folder is not an input";
}

TEST(FuseCommandTest, ReadsStandardInput) {
  FuseOptions o;
  o.input = "-";
  const std::string in =
      R"({"event": "plug", "source": "a", "stamp_ns": 0, "settings": {"type": "regular"}})" "\n"
      R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [0, 0, 0], "l": 0.7}]})" "\n";
  const FuseRun r = Fuse(o, in);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["cycles"][0]["contacts"][0]["peak_likelihood"], 0.7);
}

TEST(FuseCommandTest, MalformedRecordStopsWithLineAndLeavesNoOutput) {
  FuseOptions o;
  o.input = kSource + "/tests/predictor/cli/data/malformed.jsonl";
  o.output = Temp("never.json");
  std::filesystem::remove(o.output);
  const FuseRun r = Fuse(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("malformed.jsonl:3: hypotheses[0].p: got [0.1,0.2], expected an array of three numbers"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(o.output));
  EXPECT_FALSE(std::filesystem::exists(o.output + ".partial.json"));
  // An existing output file is left as it was.
  std::ofstream(o.output) << "previous";
  EXPECT_EQ(Fuse(o).code, 2);
  EXPECT_EQ(Slurp(o.output), "previous");
}

TEST(FuseCommandTest, InvalidHypothesisIsCountedOrFatalWithStrict) {
  const std::string in =
      R"({"event": "plug", "source": "a", "stamp_ns": 0, "settings": {"type": "regular"}})" "\n"
      R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [0, 0, 0], "l": 1.5}, {"p": [0, 0, 0], "l": 0.5}]})" "\n"
      R"({"source": "ghost", "type": "regular", "stamp_ns": 2, "hypotheses": []})" "\n";
  FuseOptions o;
  o.input = "-";
  const FuseRun lenient = Fuse(o, in);
  ASSERT_EQ(lenient.code, 0) << lenient.err;
  const auto doc = nlohmann::json::parse(lenient.out);
  EXPECT_EQ(doc["cycles"][0]["rejected"]["likelihood_range"], 1);
  EXPECT_EQ(doc["rejected_total"]["unknown_source"], 1);
  EXPECT_EQ(doc["cycles"][0]["contacts"][0]["peak_likelihood"], 0.5);
  o.strict = true;
  const FuseRun strict = Fuse(o, in);
  EXPECT_EQ(strict.code, 2);
  EXPECT_NE(strict.err.find("<stdin>:2: rejected (--strict): likelihood_range (1)"), std::string::npos) << strict.err;
  EXPECT_TRUE(strict.out.empty());
}

TEST(FuseCommandTest, FlushEmitsMarkedPartialCycle) {
  const std::string in =
      R"({"event": "plug", "source": "a", "stamp_ns": 0, "settings": {"type": "regular"}})" "\n"
      R"({"event": "plug", "source": "b", "stamp_ns": 0, "settings": {"type": "regular"}})" "\n"
      R"({"source": "a", "type": "regular", "stamp_ns": 1, "hypotheses": [{"p": [0, 0, 0], "l": 0.5}]})" "\n";
  FuseOptions o;
  o.input = "-";
  EXPECT_TRUE(nlohmann::json::parse(Fuse(o, in).out)["cycles"].empty());
  o.flush = true;
  const auto doc = nlohmann::json::parse(Fuse(o, in).out);
  ASSERT_EQ(doc["cycles"].size(), 1u);
  EXPECT_EQ(doc["cycles"][0]["partial"], true);
}

TEST(FuseCommandTest, BadPlugSettingsNameTheLine) {
  FuseOptions o;
  o.input = "-";
  const FuseRun r = Fuse(o, R"({"event": "plug", "source": "a", "stamp_ns": 0, "settings": {"ttl": "long"}})" "\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("<stdin>:1: settings.ttl: got 'long', expected a duration in seconds or .inf"), std::string::npos) << r.err;
}

TEST(FuseCommandTest, WritesOctomapAndPly) {
  FuseOptions o = Example();
  o.octomap = Temp("final.bt");
  o.ply = Temp("final.ply");
  ASSERT_EQ(Fuse(o).code, 0);
  octomap::OcTree tree(o.octomap);
  EXPECT_GT(tree.size(), 0u);
  EXPECT_NE(Slurp(o.ply).find("property double likelihood"), std::string::npos);
  o.octomap = Temp("final.txt");
  const FuseRun bad = Fuse(o);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("expected a file name ending in .bt or .ot"), std::string::npos);
}

TEST(FuseCommandTest, MissingInputAndBadConfigExitTwo) {
  FuseOptions o;
  o.input = "/nonexistent.jsonl";
  FuseRun r = Fuse(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent.jsonl: cannot open the input file"), std::string::npos);
  o = Example();
  o.overrides = {"condenser.method=median"};
  r = Fuse(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set condenser.method"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace contactfusion::predictor
