// Every configuration type survives load → save → load through the YAML archive: the text
// written from a loaded shipped file reads back to the same text (so no key is lost, renamed
// or rounded). One case per config type the project reads.
#include <gtest/gtest.h>

#include "contactfusion/common/yaml_archive.hpp"
#include "contactfusion/common/yaml_file.hpp"
#include "contactfusion/generators/generators_config.hpp"
#include "contactfusion/io/fuse_config.hpp"
#include "contactfusion/prediction/prediction_service.hpp"
#include "contactfusion/scene/object_config.hpp"
#include "contactfusion/scene/robot_config.hpp"
#include "contactfusion/validation/scenario.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kConfig = std::string(CONTACTFUSION_SOURCE_DIR) + "/config/";

// A struct with a single key wrapping `T` (the robot and object files have a top-level key).
template <class T>
struct Wrapped {
  const char* key;
  T value;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(key, &value);
  }
};

template <class T>
std::string Text(T value) {
  YAML::Emitter out;
  out << YamlWriteArchive::Write(value);
  return out.c_str();
}

// Loads `file` strictly into T, writes it, reads that back and writes it again.
template <class T>
void ExpectRoundTrip(const std::string& file, T value = T{}) {
  ReadStrict(LoadYamlFile(file, "config"), file, &value);
  const std::string text = Text(value);
  T again = value;  // the same wrapper keys; every field is overwritten by the read
  ReadStrict(YAML::Load(text), file + " (saved)", &again);
  EXPECT_EQ(Text(again), text) << file;
  EXPECT_GT(text.size(), 20u) << file << ": nothing written";
}

TEST(ConfigRoundTripTest, FuseConfig) {
  ExpectRoundTrip<FuseConfig>(kConfig + "integrator.yaml");
  ExpectRoundTrip<FuseConfig>(kConfig + "service_fusion.yaml");
}

TEST(ConfigRoundTripTest, GeneratorsConfig) { ExpectRoundTrip<generators::GeneratorsConfig>(kConfig + "generators.yaml"); }

TEST(ConfigRoundTripTest, ServiceConfig) { ExpectRoundTrip<ServiceConfig>(kConfig + "service.yaml"); }

TEST(ConfigRoundTripTest, RobotConfig) {
  ExpectRoundTrip(kConfig + "robots/builtin.yaml", Wrapped<scene::RobotConfig>{"robot", {}});
}

TEST(ConfigRoundTripTest, SceneObjectsConfig) {
  ExpectRoundTrip<scene::SceneObjectsConfig>(kConfig + "scenes/builtin_objects.yaml");
}

TEST(ConfigRoundTripTest, ScenarioConfig) { ExpectRoundTrip<ScenarioConfig>(kConfig + "scenarios/builtin.yaml"); }

}  // namespace
}  // namespace contactfusion::predictor
