#include "contactfusion/io/generators_config_yaml.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

TEST(GeneratorsConfigYamlTest, ShippedFileLoadsWithDefaultsAndRoundTrips) {
  const auto c = LoadGeneratorsConfig(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/generators.yaml");
  EXPECT_EQ(c.force_torque.method, generators::ForceTorqueMethod::kLineOfAction);
  EXPECT_DOUBLE_EQ(c.force_torque.detection_threshold, 3.0);
  EXPECT_DOUBLE_EQ(c.range.lambda, 0.01);
  EXPECT_DOUBLE_EQ(c.motion_support.likelihood, 0.3);
  EXPECT_EQ(c.range.workspace_max, Eigen::Vector3d(1.3, 0.7, 1.8));
  const std::string text = SaveGeneratorsConfig(c);
  EXPECT_EQ(SaveGeneratorsConfig(LoadGeneratorsConfig(test::WriteTempFile("gen_rt.yaml", text))), text);
}

TEST(GeneratorsConfigYamlTest, BadKeysAndValuesNameFileLineAndKey) {
  EXPECT_THROWS_MESSAGE(LoadGeneratorsConfig(test::WriteTempFile("g1.yaml", "force_torque:\n  method: magic\n")), LoadError,
                        "g1.yaml:2: force_torque.method: got 'magic', expected \"line_of_action\" or \"paper_lines\"");
  EXPECT_THROWS_MESSAGE(LoadGeneratorsConfig(test::WriteTempFile("g2.yaml", "tactile:\n  treshold: 1\n")), LoadError,
                        "g2.yaml:2: tactile.treshold: unknown key");
  EXPECT_THROWS_MESSAGE(LoadGeneratorsConfig(test::WriteTempFile("g3.yaml", "range:\n  lambda: -1\n")), LoadError,
                        "g3.yaml:2: range.lambda: got -1, expected a value > 0 m");
  EXPECT_THROWS_MESSAGE(LoadGeneratorsConfig(test::WriteTempFile("g4.yaml", "range:\n  motion_boost: 2\n")), LoadError,
                        "g4.yaml:2: range.motion_boost: got 2, expected a likelihood in \\[0, 1\\]");
  EXPECT_THROWS_MESSAGE(LoadGeneratorsConfig(test::WriteTempFile("g5.yaml", "range:\n  workspace_min: [1, 2]\n")), LoadError,
                        "g5.yaml:2: range.workspace_min: got a sequence, expected a list of three numbers");
}

}  // namespace
}  // namespace contactfusion::predictor
