#include "contactfusion/io/service_config_yaml.hpp"

#include <gtest/gtest.h>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kConfig = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/";

TEST(ServiceConfigYamlTest, LoadsEverythingTheFileNames) {
  const ServiceSetup s = LoadServiceSetup(kConfig + "service.yaml");
  EXPECT_EQ(s.name, kConfig + "service.yaml");
  EXPECT_EQ(s.config.simulator, "sampled");
  EXPECT_EQ(s.objects.size(), 4u);  // table, box, cylinder, sprayer
  EXPECT_TRUE(s.robot.force_torque.has_value());
  EXPECT_TRUE(s.condenser.split);  // from service_fusion.yaml
}

TEST(ServiceConfigYamlTest, OverridesReplaceTheFilesValues) {
  ServiceOverrides o;
  o.config = ServiceConfig{};
  o.config->robot = "robots/builtin.yaml";
  o.config->objects = "";
  o.config->simulator = "off";
  const ServiceSetup s = LoadServiceSetup(kConfig + "service.yaml", o);
  EXPECT_EQ(s.config.simulator, "off");
  EXPECT_TRUE(s.objects.empty());
}

// The file's own keys are checked before the files it names are opened.
TEST(ServiceConfigYamlTest, ProblemsNameTheFileAndKey) {
  const std::string bad = test::WriteTempFile("service.yaml", "robot: nowhere.yaml\nmotion_rate: 0\n");
  EXPECT_THROWS_MESSAGE(LoadServiceSetup(bad), LoadError, "service.yaml: motion_rate: expected a rate > 0 Hz, got 0");
  const std::string missing = test::WriteTempFile("service.yaml", "robot: nowhere.yaml\n");
  EXPECT_THROWS_MESSAGE(LoadServiceSetup(missing), LoadError, "nowhere.yaml");
  const std::string none = test::WriteTempFile("service.yaml", "objects: ''\n");
  EXPECT_THROWS_MESSAGE(LoadServiceSetup(none), LoadError, "robot: expected a robot config or URDF path");
}

}  // namespace
}  // namespace contactfusion::predictor
