#include "contactfusion/io/fuse_config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

TEST(FuseConfigTest, DefaultsWithoutFile) {
  const FuseConfig c = LoadFuseConfig("");
  EXPECT_DOUBLE_EQ(c.integrator.space.voxel_size, 0.005);
  EXPECT_EQ(c.condenser.method, fusion::CondenseMethod::kCluster);
  EXPECT_DOUBLE_EQ(c.condenser.t_low, 0.1);
  EXPECT_DOUBLE_EQ(c.condenser.t_high, 0.6);
}

TEST(FuseConfigTest, ShippedConfigLoads) {
  const FuseConfig c = LoadFuseConfig(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/integrator.yaml");
  ASSERT_EQ(c.integrator.sources.count("ft"), 1u);
  const auto& ft = c.integrator.sources.at("ft");
  EXPECT_EQ(ft.type, fusion::HypothesisType::kRegular);
  EXPECT_EQ(ft.ttl, std::chrono::milliseconds(10));
  EXPECT_TRUE(ft.single_contact);
  EXPECT_EQ(c.integrator.sources.at("base").ttl, Duration::max());
  EXPECT_EQ(c.integrator.sources.at("base").type, fusion::HypothesisType::kNull);
  EXPECT_EQ(c.integrator.sources.at("tactile").gating, false);
}

// load → save → load gives the same config.
TEST(FuseConfigTest, SaveLoadRoundTrip) {
  const FuseConfig a = LoadFuseConfig(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/integrator.yaml",
                                      {"condenser.method=threshold", "integrator.space.voxel_size=0.0075"});
  const std::string text = SaveFuseConfig(a);
  const FuseConfig b = LoadFuseConfig(test::WriteTempFile("roundtrip.yaml", text));
  EXPECT_EQ(SaveFuseConfig(b), text);
  EXPECT_EQ(b.condenser.method, fusion::CondenseMethod::kThreshold);
  EXPECT_DOUBLE_EQ(b.integrator.space.voxel_size, 0.0075);
  EXPECT_EQ(b.integrator.sources.at("motion").type, fusion::HypothesisType::kSupport);
  EXPECT_EQ(b.integrator.sources.at("base").silence_timeout, Duration::max());
  EXPECT_FALSE(b.integrator.sources.at("ft").gating.has_value());
}

TEST(FuseConfigTest, UnknownKeyNamesFileLineAndChoices) {
  const std::string path = test::WriteTempFile("unknown.yaml", "integrator:\n  space:\n    voxel_sise: 0.01\n");
  EXPECT_THROWS_MESSAGE(LoadFuseConfig(path), LoadError,
                        "unknown.yaml:3: integrator.space.voxel_sise: unknown key \\(expected one of: voxel_size\\)");
}

TEST(FuseConfigTest, WrongTypeAndBadEnumAreAllReported) {
  const std::string path = test::WriteTempFile("types.yaml",
                                     "integrator:\n  default_source:\n    ttl: soon\n    retention: forever\n"
                                     "condenser:\n  t_low: [1]\n");
  try {
    LoadFuseConfig(path);
    FAIL();
  } catch (const LoadError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("types.yaml:3: integrator.default_source.ttl: got 'soon', expected a duration in seconds or .inf"), std::string::npos) << m;
    EXPECT_NE(m.find("types.yaml:4: integrator.default_source.retention: got 'forever', expected \"replace\" or \"accumulate\""), std::string::npos) << m;
    EXPECT_NE(m.find("types.yaml:6: condenser.t_low: got a sequence, expected a number"), std::string::npos) << m;
  }
}

TEST(FuseConfigTest, OutOfRangeValueNamesLineAndExpectation) {
  const std::string path = test::WriteTempFile("range.yaml", "integrator:\n  sources:\n    ft:\n      silence_timeout: -0.3\n");
  EXPECT_THROWS_MESSAGE(LoadFuseConfig(path), LoadError,
                        "range.yaml:4: integrator.sources.ft.silence_timeout: got -0.3 s, expected a duration > 0 s or .inf");
}

TEST(FuseConfigTest, OverrideErrorsNameTheOverride) {
  EXPECT_THROWS_MESSAGE(LoadFuseConfig("", {"condenser.t_low=2"}), LoadError,
                        "--set condenser.t_low: got 2, expected a likelihood in \\(0, 1\\]");
  EXPECT_THROWS_MESSAGE(LoadFuseConfig("", {"condenser"}), LoadError, "--set condenser: expected dotted.key=value");
  EXPECT_THROWS_MESSAGE(LoadFuseConfig("", {"condenser.nope=1"}), LoadError, "condenser.nope: unknown key");
}

TEST(FuseConfigTest, MissingFileAndBadYamlNameThePath) {
  EXPECT_THROWS_MESSAGE(LoadFuseConfig("/nonexistent/x.yaml"), LoadError, "/nonexistent/x.yaml: cannot open");
  EXPECT_THROWS_MESSAGE(LoadFuseConfig(test::WriteTempFile("bad.yaml", "a: [1, 2\n")), LoadError, "bad.yaml:[0-9]+: not valid YAML");
}

TEST(FuseConfigTest, DeepNestingNamesTheDepthNotABadFile) {
  // yaml-cpp stops at 500 levels with the message "bad file".
  const std::string path = test::WriteTempFile("deep.yaml", "a: " + std::string(600, '[') + std::string(600, ']') + "\n");
  EXPECT_THROWS_MESSAGE(LoadFuseConfig(path), LoadError, "deep.yaml:1: not valid YAML: nested deeper than 500 levels");
}

TEST(FuseConfigTest, SourceSettingsFromJsonText) {
  std::vector<std::string> errors;
  const auto s = ParseSourceSettings(R"({"type": "support", "ttl": 0.25, "gating": true})", "in.jsonl:4: settings",
                                     fusion::SourceSettings{}, &errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(s.type, fusion::HypothesisType::kSupport);
  EXPECT_EQ(s.ttl, std::chrono::milliseconds(250));
  EXPECT_EQ(s.gating, true);
  ParseSourceSettings(R"({"ttl": -1, "colour": 3})", "in.jsonl:4: settings", fusion::SourceSettings{}, &errors);
  ASSERT_EQ(errors.size(), 1u);  // structural errors first; range checked once those are fixed
  EXPECT_EQ(errors[0], "in.jsonl:4: settings.colour: unknown key (expected one of: gating, retention, silence_timeout, single_contact, ttl, type)");
  errors.clear();
  ParseSourceSettings(R"({"ttl": -1})", "in.jsonl:4: settings", fusion::SourceSettings{}, &errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "in.jsonl:4: settings.ttl: got -1 s, expected a duration > 0 s or .inf");
}

}  // namespace
}  // namespace contactfusion::predictor
