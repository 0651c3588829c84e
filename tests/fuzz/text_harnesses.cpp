// Harnesses for the text and file inputs: JSON Lines records, every YAML config, URDF, PNG.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "contactfusion/common/error.hpp"
#include "contactfusion/io/confidence_config_yaml.hpp"
#include "contactfusion/io/fuse_config.hpp"
#include "contactfusion/io/fuse_records.hpp"
#include "contactfusion/io/generators_config_yaml.hpp"
#include "contactfusion/io/readings.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/io/scene_config_yaml.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "contactfusion/scene/png_writer.hpp"
#include "contactfusion/scene/urdf_loader.hpp"
#include "contactfusion/validation/scenario.hpp"
#include "fuzz/harnesses.hpp"

namespace contactfusion::fuzz {
namespace {

namespace fs = std::filesystem;

std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A folder of this process's own (libFuzzer's -jobs run several): inputs that name other
// files (a mesh, a PNG, a URDF) look for them here and find nothing.
const fs::path& Scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("contactfusion-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string WriteInput(const std::uint8_t* data, std::size_t size, const char* name) {
  const fs::path file = Scratch() / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  return file.string();
}

template <class Parse>
int Refusing(Parse parse) {
  try {
    parse();
  } catch (const LoadError&) {
  } catch (const predictor::InputError&) {
  }
  return 0;
}

int FuseRecord(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::ParseFuseRecord(Text(d, n), "fuzz:1"); });
}

int Reading(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::ParseReading(Text(d, n), "fuzz:1", Scratch()); });
}

int FuseConfig(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadFuseConfig(WriteInput(d, n, "integrator.yaml")); });
}

int GeneratorsConfig(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadGeneratorsConfig(WriteInput(d, n, "generators.yaml")); });
}

int ConfidenceConfig(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadConfidenceConfig(WriteInput(d, n, "confidence.yaml")); });
}

int SceneObjects(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadObjects(WriteInput(d, n, "objects.yaml")); });
}

int Scenario(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadScenario(WriteInput(d, n, "scenario.yaml")); });
}

int ServiceConfig(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadServiceSetup(WriteInput(d, n, "service.yaml")); });
}

// The robot config reader and its checks, then the robot built from it (its URDFs are looked
// for in the scratch folder: a missing file is the expected error).
int RobotConfig(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { predictor::LoadRobot(WriteInput(d, n, "robot.yaml")); });
}

int Urdf(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] { scene::ParseUrdf(Text(d, n), Scratch().string(), "fuzz.urdf", scene::UrdfOptions{{}, false, true, {}}); });
}

int Png(const std::uint8_t* d, std::size_t n) {
  return Refusing([&] {
    int w = 0, h = 0;
    scene::ReadPngGray16(WriteInput(d, n, "depth.png"), &w, &h);
  });
}

}  // namespace

const std::vector<Harness>& AllHarnesses() {
  static const std::vector<Harness> all = {
      {"fuse_record", FuseRecord},         {"reading", Reading},
      {"fuse_config", FuseConfig},         {"generators_config", GeneratorsConfig},
      {"confidence_config", ConfidenceConfig}, {"scene_objects", SceneObjects},
      {"scenario", Scenario},              {"service_config", ServiceConfig},
      {"robot_config", RobotConfig},       {"urdf", Urdf},
      {"png", Png},                        {"server_messages", ServerMessages},
  };
  return all;
}

const Harness* FindHarness(std::string_view name) {
  for (const Harness& h : AllHarnesses())
    if (name == h.name) return &h;
  return nullptr;
}

}  // namespace contactfusion::fuzz
