#include "contactfusion/cli/replay_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "contactfusion/generators/hand_model.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/scene/kinematics.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;
const std::string kExample = kSource + "/config/examples/readings.jsonl";

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The shipped example: the built-in robot in its ready pose, F/T tared, then a 4 N push on the
// outside of finger 1's distal phalanx (joint states and wrenches at 1 kHz, tactile at 100 Hz).
std::string ExampleReadings() {
  const scene::Robot robot = LoadRobot(kSource + "/config/robots/builtin.yaml");
  const std::vector<std::string> names{"joint2", "joint4", "joint6", "joint7"};
  const std::vector<double> q{0.75, 1.45, 0.4, 0.6};
  Eigen::VectorXd qv = Eigen::VectorXd::Zero(robot.model.num_positions());
  scene::SetJointPositions(robot.model, names, q, &qv);
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, qv, &d);
  generators::HandModel hand(robot, 0.005);
  const Eigen::Isometry3d X_WS = hand.SensorPose(d);
  const Eigen::Vector3d g = X_WS.linear().transpose() * (hand.total_mass() * Eigen::Vector3d(0, 0, -9.81));
  const Eigen::Vector3d gt = hand.CenterOfMassInSensor(d).cross(g);
  const int tip = *robot.model.FindLink("finger1_distal");
  const Eigen::Vector3d p_W = d.X_WL[tip] * Eigen::Vector3d(0.009, 0, 0.03);
  const Eigen::Vector3d f_S = X_WS.linear().transpose() * (d.X_WL[tip].linear() * Eigen::Vector3d(-4, 0, 0));
  const Eigen::Vector3d t_S = (X_WS.inverse() * p_W).cross(f_S);
  std::string out;
  auto vec = [](const Eigen::Vector3d& v) { return "[" + Fmt(v.x()) + ", " + Fmt(v.y()) + ", " + Fmt(v.z()) + "]"; };
  std::string joints = "[\"joint2\", \"joint4\", \"joint6\", \"joint7\"]", positions = "[0.75, 1.45, 0.4, 0.6]";
  out += "{\"type\": \"joint_state\", \"stamp_ns\": 1000000, \"name\": " + joints + ", \"position\": " + positions + "}\n";
  out += "{\"type\": \"tare\", \"stamp_ns\": 1000000}\n";
  for (int i = 1; i <= 30; ++i) {
    const std::int64_t t = (1 + i) * 1000000LL;
    out += "{\"type\": \"joint_state\", \"stamp_ns\": " + std::to_string(t - 500000) + ", \"name\": " + joints +
           ", \"position\": " + positions + "}\n";
    const bool contact = i > 10;
    out += "{\"type\": \"wrench\", \"stamp_ns\": " + std::to_string(t) + ", \"force\": " + vec(g + (contact ? f_S : Eigen::Vector3d::Zero())) +
           ", \"torque\": " + vec(gt + (contact ? t_S : Eigen::Vector3d::Zero())) + "}\n";
    if (i % 10 == 0) {
      std::string pads = "[";
      for (std::size_t p = 0; p < robot.tactile_pads.size(); ++p) {
        pads += p ? ", [" : "[";
        for (int k = 0; k < 84; ++k) pads += k ? ", 0" : "0";
        pads += "]";
      }
      out += "{\"type\": \"tactile\", \"stamp_ns\": " + std::to_string(t - 200000) + ", \"pads\": " + pads + "]}\n";
    }
  }
  return out;
}

TEST(ReplayCommandTest, ShippedExampleIsUpToDate) {
  const std::string expected = ExampleReadings();
  if (const char* regen = std::getenv("CONTACTFUSION_REGENERATE"); regen && std::string(regen) == "1")
    std::ofstream(kExample) << expected;
  std::ifstream in(kExample);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), expected) << "regenerate with CONTACTFUSION_REGENERATE=1 ./build/tests/predictor_tests "
                                   "--gtest_filter=ReplayCommandTest.ShippedExampleIsUpToDate";
}

TEST(ReplayCommandTest, ReplaysTheExampleToAnAttributedContact) {
  ReplayOptions o;
  o.input = kExample;
  o.record = ::testing::TempDir() + "replay_record.jsonl";
  std::istringstream none;
  std::ostringstream out, err;
  ASSERT_EQ(RunReplay(o, none, out, err), 0) << err.str();
  const auto doc = nlohmann::json::parse(out.str());
  ASSERT_EQ(doc["cycles"].size(), 30u);
  const auto& last = doc["cycles"].back();
  ASSERT_FALSE(last["contacts"].empty());
  EXPECT_EQ(last["contacts"][0]["link"], "finger1_distal");
  EXPECT_TRUE(doc["refused"].empty()) << doc["refused"];
  std::ifstream rec(o.record);
  std::string first;
  std::getline(rec, first);
  EXPECT_NE(first.find("\"event\": \"plug\""), std::string::npos);
  // Same input, same bytes.
  std::ostringstream again;
  ASSERT_EQ(RunReplay(o, none, again, err), 0);
  EXPECT_EQ(again.str(), out.str());
}

// A malformed line stops the run (exit 2); readings the service refuses are loud: each reason
// named once on standard error, all counted under "refused", exit 3.
TEST(ReplayCommandTest, MalformedReadingStopsWithLineAndRefusalsAreLoud) {
  ReplayOptions o;
  o.input = "-";
  std::istringstream bad("{\"type\": \"wrench\", \"stamp_ns\": 5, \"force\": [1, 2]}\n");
  std::ostringstream out, err;
  EXPECT_EQ(RunReplay(o, bad, out, err), 2);
  EXPECT_NE(err.str().find("<stdin>:1: force: expected an array of 3 numbers"), std::string::npos) << err.str();
  std::istringstream refused(
      "{\"type\": \"joint_state\", \"stamp_ns\": 5, \"name\": [\"elbow\"], \"position\": [1]}\n"
      "{\"type\": \"object_pose\", \"stamp_ns\": 6, \"object\": \"ghost\", \"position\": [0, 0, 0], \"orientation\": [0, 0, 0, 1]}\n"
      "{\"type\": \"joint_state\", \"stamp_ns\": 7, \"name\": [\"elbow\"], \"position\": [1]}\n"
      "{\"type\": \"joint_state\", \"stamp_ns\": 8, \"name\": [\"joint2\"], \"position\": [9]}\n");
  std::ostringstream out2, err2;
  ASSERT_EQ(RunReplay(o, refused, out2, err2), 3);
  const auto doc = nlohmann::json::parse(out2.str());
  EXPECT_EQ(doc["refused"]["joint_state: unknown joint 'elbow'"], 2);
  EXPECT_EQ(doc["refused"]["object_pose: unknown object 'ghost'"], 1);
  const std::string e = err2.str();
  EXPECT_NE(e.find("<stdin>:1: joint_state refused (unknown_name): unknown joint 'elbow'"), std::string::npos) << e;
  EXPECT_EQ(e.find("<stdin>:3:"), std::string::npos) << "each reason once: " << e;
  EXPECT_NE(e.find("<stdin>:4: joint_state refused (out_of_range): joint 'joint2': 9 is beyond its limits"), std::string::npos) << e;
}

// A sensor the robot describes but the input never feeds is named (a warning, an error with
// --strict) and not reported active; contacts name their sources. (Streaming through a pipe:
// the cli.replay_streams_in_a_pipe test.)
TEST(ReplayCommandTest, StreamsCyclesAndNamesSilentSensors) {
  ReplayOptions o;
  o.input = kExample;
  std::istringstream none;
  std::ostringstream out, err;
  ASSERT_EQ(RunReplay(o, none, out, err), 0) << err.str();
  const auto doc = nlohmann::json::parse(out.str());
  bool range_inactive = false;
  for (const auto& h : doc["health"])
    if (h["source"] == "range") range_inactive = h["active"] == false && h["batches"] == 0;
  EXPECT_TRUE(range_inactive);
  EXPECT_NE(err.str().find("plugged but never sent a reading: range"), std::string::npos) << err.str();
  // Contacts say which sources saw them.
  bool with_sources = false;
  for (const auto& c : doc["cycles"])
    for (const auto& k : c["contacts"]) with_sources = with_sources || (!k["sources"].empty() && k["sources"][0].is_string());
  EXPECT_TRUE(with_sources);
  o.strict = true;
  std::ostringstream out2, err2;
  EXPECT_EQ(RunReplay(o, none, out2, err2), 3);
}

// --record or --output naming the input (also through a symbolic link) is refused before
// anything is opened for writing: the input is left as it was.
TEST(ReplayCommandTest, RefusesToWriteOverItsInput) {
  const std::string input = ::testing::TempDir() + "ReplayCommandTest.own.jsonl";
  std::ifstream example(kExample);
  std::stringstream text;
  text << example.rdbuf();
  std::ofstream(input) << text.str();
  const std::string link = ::testing::TempDir() + "ReplayCommandTest.own_link.jsonl";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(input, link);
  for (const std::string& target : {input, link}) {
    ReplayOptions o;
    o.input = input;
    o.record = target;
    std::istringstream none;
    std::ostringstream out, err;
    EXPECT_EQ(RunReplay(o, none, out, err), 2);
    EXPECT_NE(err.str().find("is the input; refusing to write over it"), std::string::npos) << err.str();
  }
  std::ifstream after(input);
  std::stringstream again;
  again << after.rdbuf();
  EXPECT_EQ(again.str(), text.str());
}

TEST(ReplayCommandTest, AFailedRunLeavesTheOutputsAsTheyWereAndLinksAreWrittenThrough) {
  const std::string dir = ::testing::TempDir();
  const std::string bad = dir + "ReplayCommandTest.bad.jsonl";
  std::ofstream(bad) << "{\"type\": \"tare\", \"stamp_ns\": 1}\nnot json\n";
  const std::string output = dir + "ReplayCommandTest.keep_out.json", record = dir + "ReplayCommandTest.keep_rec.jsonl";
  std::ofstream(output) << "before\n";
  std::ofstream(record) << "before\n";
  ReplayOptions o;
  o.input = bad;
  o.output = output;
  o.record = record;
  std::istringstream none;
  std::ostringstream out, err;
  EXPECT_EQ(RunReplay(o, none, out, err), 2);
  for (const std::string& f : {output, record}) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), "before\n") << f << ": a failed run truncated it";
    EXPECT_FALSE(std::filesystem::exists(f + ".partial"));
  }
  // Through a symbolic link: the file it names gets the output, the link stays a link.
  const std::string link = dir + "ReplayCommandTest.out_link.json";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(output, link);
  o.input = kExample;
  o.output = link;
  o.record.clear();
  EXPECT_EQ(RunReplay(o, none, out, err), 0) << err.str();
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  std::ifstream in(output);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().rfind("{\"cycles\": [", 0), 0u) << "written through the link";
}

TEST(ReplayCommandTest, ARecordingThatCannotBeWrittenIsAnError) {
  ReplayOptions o;
  o.input = kExample;
  o.record = ::testing::TempDir() + "no/such/folder/rec.jsonl";
  std::istringstream none;
  std::ostringstream out, err;
  EXPECT_EQ(RunReplay(o, none, out, err), 1);  // it recorded nothing and exited 0
  EXPECT_NE(err.str().find("cannot write the recording"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace contactfusion::predictor

#include "contactfusion/scene/png_writer.hpp"
#include "contactfusion/scene/scene_renderer.hpp"

namespace contactfusion::predictor {
namespace {

TEST(PngTest, Gray16RoundTrip) {
  std::vector<std::uint16_t> v(37 * 23);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>((i * 2654435761u) >> 16);
  const std::string path = ::testing::TempDir() + "g16.png";
  scene::WritePngGray16(path, 37, 23, v);
  int w = 0, h = 0;
  EXPECT_EQ(scene::ReadPngGray16(path, &w, &h), v);
  EXPECT_EQ(w, 37);
  EXPECT_EQ(h, 23);
}

// Depth by reference: the same rendered image as a 16-bit PNG (mm) and as raw float32.
TEST(ReplayCommandTest, DepthImagesAsPngAndRaw) {
  const scene::Robot robot = LoadRobot(kSource + "/config/robots/builtin.yaml");
  scene::KinematicsData d(robot.model);
  scene::ForwardKinematics(robot.model, robot.X_WB, Eigen::VectorXd::Zero(robot.model.num_positions()), &d);
  scene::RayCaster caster;
  caster.AddRobot(robot.model);
  caster.SetRobotPoses(d);
  const auto& cam = *robot.depth_camera;
  const scene::RenderResult r = scene::Render(caster, scene::CameraView(cam, d.X_WL[cam.link] * cam.X_LC));
  std::vector<std::uint16_t> mm(r.depth.size());
  for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(std::lround(r.depth[i] * 1000));
  const std::string dir = ::testing::TempDir();
  scene::WritePngGray16(dir + "depth.png", cam.width, cam.height, mm);
  std::ofstream(dir + "depth.f32", std::ios::binary)
      .write(reinterpret_cast<const char*>(r.depth.data()), static_cast<std::streamsize>(r.depth.size() * sizeof(float)));
  const std::string readings = test::WriteTempFile(
      "depth_readings.jsonl",
      "{\"type\": \"depth\", \"stamp_ns\": 1000, \"width\": 320, \"height\": 240, \"png\": \"depth.png\"}\n"
      "{\"type\": \"depth\", \"stamp_ns\": 2000, \"width\": 320, \"height\": 240, \"raw\": \"depth.f32\"}\n"
      "{\"type\": \"depth\", \"stamp_ns\": 3000, \"width\": 160, \"height\": 240, \"png\": \"depth.png\"}\n");
  ReplayOptions o;
  o.input = readings;
  std::istringstream none;
  std::ostringstream out, err;
  EXPECT_EQ(RunReplay(o, none, out, err), 2);  // the third line's size is wrong
  EXPECT_NE(err.str().find("depth_readings.jsonl:3: png:"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("is 320x240, not width x height"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace contactfusion::predictor
