#include "contactfusion/io/readings.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "contactfusion/io/service_config_yaml.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

Reading Parse(const std::string& line) {
  const std::optional<Reading> r = ParseReading(line, "in.jsonl:1", ::testing::TempDir());
  EXPECT_TRUE(r.has_value()) << line;
  return r.value_or(Reading{});
}

TEST(ReadingsTest, ParsesEveryKind) {
  const Reading j = Parse(R"({"type": "joint_state", "stamp_ns": 5, "name": ["a", "b"], "position": [0.1, 0.2]})");
  EXPECT_EQ(j.kind, Reading::Kind::kJointState);
  EXPECT_EQ(j.stamp, Timestamp(5));
  EXPECT_EQ(*j.joint_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(j.joint_positions, (std::vector<double>{0.1, 0.2}));
  const Reading w = Parse(R"({"type": "wrench", "stamp_ns": 6, "force": [1, 2, 3], "torque": [4, 5, 6]})");
  EXPECT_EQ(w.wrench.force_S, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(w.wrench.stamp, Timestamp(6));
  const Reading t = Parse(R"({"type": "tactile", "stamp_ns": 7, "pads": [[0, 0.5], [1]]})");
  ASSERT_EQ(t.tactile.pads.size(), 2u);
  EXPECT_EQ(t.tactile.pads[0][1], 0.5);
  const Reading o = Parse(R"({"type": "object_pose", "stamp_ns": 8, "object": "box", "position": [1, 0, 0], "orientation": [0, 0, 0, 1]})");
  EXPECT_EQ(o.object, "box");
  EXPECT_EQ(o.object_pose.X_WO.translation(), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(Parse(R"({"type": "tare", "stamp_ns": 9})").kind, Reading::Kind::kTare);
  EXPECT_EQ(Parse(R"({"type": "reset", "stamp_ns": 9})").kind, Reading::Kind::kReset);
  EXPECT_FALSE(ParseReading("  \t", "in.jsonl:2", "."));
}

// Plug and unplug (the server's services) are readings too, so a recording replays them.
TEST(ReadingsTest, PlugAndUnplugRoundTripAndReachTheService) {
  const Reading p = Parse(R"({"type": "plug", "stamp_ns": 10, "source": "tactile", "settings": "{ttl: 0.25}"})");
  EXPECT_EQ(p.kind, Reading::Kind::kPlug);
  EXPECT_EQ(p.source, "tactile");
  EXPECT_EQ(p.settings_text, "{ttl: 0.25}");
  const Reading again = Parse(FormatReading(p));
  EXPECT_EQ(again.settings_text, p.settings_text);  // written back as it came
  EXPECT_EQ(Parse(R"({"type": "plug", "stamp_ns": 10, "source": "ft", "settings": {"ttl": 0.5}})").settings_text, R"({"ttl":0.5})");
  const Reading u = Parse(R"({"type": "unplug", "stamp_ns": 11, "source": "tactile"})");
  EXPECT_EQ(u.kind, Reading::Kind::kUnplug);
  EXPECT_EQ(Parse(FormatReading(u)).source, "tactile");
  EXPECT_THROW(ParseReading(R"({"type": "plug", "stamp_ns": 1, "source": "ft", "settings": "{ttl: banana}"})", "in.jsonl:3", "."),
               InputError);
  EXPECT_THROW(ParseReading(R"({"type": "unplug", "stamp_ns": 1})", "in.jsonl:4", "."), InputError);
  // Delivered: unplugged, then plugged again keeping the service's own settings for the rest.
  PredictionService service(LoadServiceSetup(CONTACTFUSION_SOURCE_DIR "/config/service.yaml"));
  const auto before = service.BuiltSettings("tactile");
  ASSERT_TRUE(before);
  EXPECT_FALSE(Deliver(u, &service));
  EXPECT_FALSE(Deliver(p, &service));
  for (const auto& s : service.Health())
    if (s.name == "tactile") {
      EXPECT_EQ(s.settings.ttl, std::chrono::milliseconds(250));
      EXPECT_EQ(s.settings.silence_timeout, before->silence_timeout);
      EXPECT_EQ(s.settings.Gates(s.type), before->Gates(before->type));
    }
  EXPECT_TRUE(Deliver(p, &service));  // already plugged
}

// Another robot's shared batch: round trip, then fused under its own source name.
TEST(ReadingsTest, SharedBatchRoundTripsAndIsFusedAsItsOwnSource) {
  const Reading r = Parse(R"({"type": "shared_batch", "stamp_ns": 20, "source": "a/range", "batch_type": "regular",
                              "hypotheses": [[0.6, 0.1, 0.9, 0.75], [0.61, 0.1, 0.9, 0.5]]})");
  EXPECT_EQ(r.kind, Reading::Kind::kSharedBatch);
  ASSERT_EQ(r.batch.hypotheses.size(), 2u);
  EXPECT_EQ(r.batch.hypotheses[0].likelihood, 0.75);
  EXPECT_EQ(r.batch.stamp, Timestamp(20));
  const Reading again = Parse(FormatReading(r));
  EXPECT_EQ(again.source, "a/range");
  EXPECT_EQ(again.batch.hypotheses[1].p_W, r.batch.hypotheses[1].p_W);
  EXPECT_THROW(ParseReading(R"({"type": "shared_batch", "stamp_ns": 1, "source": "a/x", "batch_type": "loud", "hypotheses": []})",
                            "in.jsonl:5", "."), InputError);
  EXPECT_THROW(ParseReading(R"({"type": "shared_batch", "stamp_ns": 1, "source": "a/x", "batch_type": "regular", "hypotheses": [[1, 2]]})",
                            "in.jsonl:6", "."), InputError);
  PredictionService service(LoadServiceSetup(CONTACTFUSION_SOURCE_DIR "/config/service.yaml"));
  EXPECT_FALSE(Deliver(r, &service));
  bool plugged = false;
  for (const auto& s : service.Health())
    if (s.name == "a/range") {
      plugged = true;
      EXPECT_FALSE(s.gating);  // another robot never holds this one's cycles
      EXPECT_EQ(s.batches, 1u);
    }
  EXPECT_TRUE(plugged);
  Reading own = r;
  own.source = "range";  // a generator's name is this robot's own
  const auto why = Deliver(own, &service);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->kind, RefusalKind::kInvalid);
  own.source = "b/range";
  own.batch.hypotheses[0].likelihood = std::nan("");
  EXPECT_EQ(Deliver(own, &service)->kind, RefusalKind::kNotFinite);
}

TEST(ReadingsTest, ANumberBeyondDoubleRangeIsAnErrorNotACrash) {
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "wrench", "stamp_ns": 1, "force": [1e400, 0, 0], "torque": [0, 0, 0]})", "r:3", "."),
                        InputError, "r:3: not valid JSON .*number overflow");
}

TEST(ReadingsTest, ImpossibleSizesAndRotationsAreRefused) {
  // A negative width aborted with std::length_error; a zero quaternion was accepted as a pose.
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "depth", "stamp_ns": 1, "width": -3, "height": 2, "raw": "d.raw"})", "r:1", "."),
                        InputError, "r:1: width: got -3, expected 1..4096 pixels");
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "depth", "stamp_ns": 1, "width": 3, "height": 100000, "raw": "d.raw"})", "r:2", "."),
                        InputError, "r:2: height: got 100000");
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "object_pose", "stamp_ns": 1, "object": "box", "position": [0, 0, 0], "orientation": [0, 0, 0, 0]})", "r:3", "."),
                        InputError, "r:3: orientation: got a quaternion of norm 0.000000, expected a unit quaternion");
}

TEST(ReadingsTest, DepthFromARawFileRelativeToTheReadings) {
  const std::string dir = ::testing::TempDir();
  const std::vector<float> metres{0.5f, 0.f, 1.25f, 2.f, 0.75f, 1.f};
  std::ofstream(dir + "/ReadingsTest.depth.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(metres.data()), static_cast<std::streamsize>(metres.size() * sizeof(float)));
  const Reading d = Parse(R"({"type": "depth", "stamp_ns": 3, "width": 3, "height": 2, "raw": "ReadingsTest.depth.raw"})");
  ASSERT_NE(d.depth, nullptr);
  EXPECT_EQ(d.depth->width, 3);
  EXPECT_EQ(d.depth->depth, metres);
  EXPECT_THROW(Parse(R"({"type": "depth", "stamp_ns": 3, "width": 4, "height": 2, "raw": "ReadingsTest.depth.raw"})"), InputError);
}

TEST(ReadingsTest, DepthImageSizesAndFilesAreChecked) {
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "depth", "stamp_ns": 5, "width": "abc", "height": 2, "raw": "d.raw"})", "r:1", "."),
                        InputError, "r:1: width: got \"abc\", expected a whole number of pixels");
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "depth", "stamp_ns": 5, "width": 99999999999, "height": 2, "raw": "d.raw"})", "r:2", "."),
                        InputError, "r:2: width: got 99999999999, expected 1..4096 pixels");
  // Image files stay beside the readings: no reading of /etc/hostname as depth.
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "depth", "stamp_ns": 5, "width": 2, "height": 2, "raw": "../../../../../../etc/hostname"})",
                                     "r:3", ::testing::TempDir()),
                        InputError, "r:3: raw: '../../../../../../etc/hostname' is outside the readings file's folder");
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "depth", "stamp_ns": 5, "width": 2, "height": 2, "png": "/etc/hostname"})", "r:4",
                                     ::testing::TempDir()),
                        InputError, "r:4: png: '/etc/hostname' is outside");
}

TEST(ReadingsTest, StampsBeyondInt64AndDeepNestingAreLineErrors) {
  // 2^63 was read as a negative stamp; deep nesting crashed.
  EXPECT_THROWS_MESSAGE(ParseReading(R"({"type": "tare", "stamp_ns": 9223372036854775808})", "r:1", "."), InputError,
                        "r:1: stamp_ns: expected an integer that fits in int64");
  const auto max = ParseReading(R"({"type": "tare", "stamp_ns": 9223372036854775807})", "r:2", ".");
  ASSERT_TRUE(max.has_value());
  EXPECT_EQ(max->stamp.ns(), 9223372036854775807LL);
  const std::string deep = std::string(R"({"type": "tare", "stamp_ns": )") + std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_THROWS_MESSAGE(ParseReading(deep, "r:3", "."), InputError, "r:3: nested deeper than 32 levels");
}

TEST(ReadingsTest, MalformedLinesNameTheLineAndField) {
  auto message = [](const std::string& line) {
    try {
      ParseReading(line, "in.jsonl:4", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"type": "wrench", "stamp_ns": 1, "force": [1, 2], "torque": [0, 0, 0]})"),
            "in.jsonl:4: force: expected an array of 3 numbers");
  EXPECT_EQ(message(R"({"type": "wrench", "stamp_ns": 1.5})"), "in.jsonl:4: stamp_ns: expected an integer that fits in int64 (nanoseconds)");
  EXPECT_EQ(message(R"({"type": "jump", "stamp_ns": 1})").rfind("in.jsonl:4: type: got \"jump\"", 0), 0u);
  EXPECT_EQ(message("{not json").rfind("in.jsonl:4: not valid JSON", 0), 0u);
  EXPECT_EQ(message(R"({"type": "joint_state", "stamp_ns": 1, "name": ["a"], "position": [1, 2]})"),
            "in.jsonl:4: position: expected an array of 1 numbers");
}

// FormatReading then ParseReading gives the same reading back, kind for kind.
TEST(ReadingsTest, FormatThenParseRoundTrips) {
  Reading j;
  j.kind = Reading::Kind::kJointState;
  j.stamp = Timestamp(11);
  j.joint_names = std::make_shared<const std::vector<std::string>>(std::vector<std::string>{"q1", "q2"});
  j.joint_positions = {0.25, -1.5};
  Reading w;
  w.kind = Reading::Kind::kWrench;
  w.stamp = w.wrench.stamp = Timestamp(12);
  w.wrench.force_S = Eigen::Vector3d(0.1, -2, 3.5);
  w.wrench.torque_S = Eigen::Vector3d(0, 0.01, -0.02);
  Reading t;
  t.kind = Reading::Kind::kTactile;
  t.stamp = t.tactile.stamp = Timestamp(13);
  t.tactile.pads = {{0, 0.5, 1}, {0.25}};
  Reading o;
  o.kind = Reading::Kind::kObjectPose;
  o.stamp = o.object_pose.stamp = Timestamp(14);
  o.object = "cylinder";
  o.object_pose.X_WO.translation() = Eigen::Vector3d(0.7, 0.1, 0.8);
  o.object_pose.covariance = scene::Matrix6d::Identity() * 4e-4;
  for (const Reading& r : {j, w, t, o}) {
    const Reading back = Parse(FormatReading(r));
    EXPECT_EQ(back.kind, r.kind);
    EXPECT_EQ(back.stamp, r.stamp);
    EXPECT_EQ(FormatReading(back), FormatReading(r));
  }
}

// Deliver hands each kind to the service: a joint state it knows is taken, one it does not
// is refused with the service's reason.
TEST(ReadingsTest, DeliverHandsTheReadingToTheService) {
  PredictionService service(LoadServiceSetup(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml"));
  Reading j = Parse(R"({"type": "joint_state", "stamp_ns": 1000000, "name": ["joint2"], "position": [0.5]})");
  EXPECT_FALSE(Deliver(j, &service));
  const auto names = service.mirror().model().PositionNames();
  const auto at = std::find(names.begin(), names.end(), "joint2") - names.begin();
  EXPECT_NEAR(service.mirror().kinematics().q[at], 0.5, 1e-12);
  Reading bad = Parse(R"({"type": "joint_state", "stamp_ns": 2000000, "name": ["elbow"], "position": [0.5]})");
  const std::optional<Refusal> why = Deliver(bad, &service);
  ASSERT_TRUE(why);
  EXPECT_NE(why->detail.find("elbow"), std::string::npos) << why->detail;
  EXPECT_EQ(why->kind, RefusalKind::kUnknownName);
  EXPECT_EQ(service.refusals()[RefusalKind::kUnknownName], 1u);  // the service counts it by kind
}

}  // namespace
}  // namespace contactfusion::predictor
