// The server in-process on its own DDS domain: readings in, cycles out; bad messages refused
// and counted in diagnostics while it keeps cycling; the services answer as ROS 2's would.
#include "contactfusion/server/prediction_server.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "contactfusion/server/reading_recorder.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>
#include <map>
#include <mutex>
#include <algorithm>

#include "contactfusion/client/contacts_client.hpp"
#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/ros_names.hpp"
#include "contactfusion/server/hypothesis_sharing.hpp"
#include "contactfusion/server/reading_publisher.hpp"
#include "predictor/dds/dds_test_env.hpp"
#include "test_utils.hpp"

namespace contactfusion::server {
namespace {

namespace msg = dds::msg;
using namespace std::chrono_literals;
using predictor::Reading;
constexpr int kDomain = 43;
const std::string kNs = "/server_test";

struct RunningServer {
  std::ostringstream log;
  std::unique_ptr<PredictionServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  int rc{-1};
  explicit RunningServer(const std::string& record = "", int reorder_hold_ms = ServerOptions{}.reorder_hold_ms) {
    test::UseLoopbackDds();
    ServerOptions o;
    o.reorder_hold_ms = reorder_hold_ms;
    o.config = CONTACTFUSION_SOURCE_DIR "/config/service.yaml";
    o.ns = kNs;
    o.domain = kDomain;
    o.record = record;
    o.diagnostics_rate = 5;
    server = std::make_unique<PredictionServer>(o, &log);
    thread = std::thread([this] { rc = server->Run(stop); });
  }
  ~RunningServer() { Stop(); }
  void Stop() {
    if (!thread.joinable()) return;
    stop = true;
    thread.join();
  }
};

// Readings of the resting robot: joint states and the gravity-only wrench at 1 kHz.
struct Robot {
  dds::Participant participant{kDomain};
  ReadingPublisher publisher{participant, kNs, {}, {}};
  std::shared_ptr<const std::vector<std::string>> names =
      std::make_shared<const std::vector<std::string>>(std::vector<std::string>{"joint2", "joint4", "joint6", "joint7"});
  std::int64_t t_ns{1'000'000'000};
  void Step() {
    t_ns += 1'000'000;
    Reading j;
    j.kind = Reading::Kind::kJointState;
    j.stamp = Timestamp(t_ns);
    j.joint_names = names;
    j.joint_positions = {0.75, 1.45, 0.4, 0.6};
    publisher.Publish(j);
    Reading w;
    w.kind = Reading::Kind::kWrench;
    w.stamp = w.wrench.stamp = Timestamp(t_ns);
    w.wrench.force_S = {0, 0, -5};
    publisher.Publish(w);
  }
  bool WaitMatched() {
    for (int i = 0; i < 500 && !publisher.Matched(); ++i) std::this_thread::sleep_for(10ms);
    return publisher.Matched();
  }
};

// The latest diagnostics value of `status`'s `key`, "" when not seen.
struct Diagnostics {
  dds::Participant participant{kDomain};
  dds::Reader<msg::DiagnosticArray> reader{participant, msg::Descriptor<msg::DiagnosticArray>(),
                                           dds::TopicName(kNs + "/diagnostics"), dds::kReliableQos};
  std::map<std::string, std::map<std::string, std::string>> latest;
  void Take() {
    reader.Take([&](const msg::DiagnosticArray& d, const dds_sample_info_t&) {
      for (std::uint32_t i = 0; i < d.status._length; ++i)
        for (std::uint32_t k = 0; k < d.status._buffer[i].values._length; ++k)
          latest[dds::Text(d.status._buffer[i].name)][dds::Text(d.status._buffer[i].values._buffer[k].key)] =
              dds::Text(d.status._buffer[i].values._buffer[k].value);
    });
  }
  std::string Value(const std::string& status, const std::string& key) {
    Take();
    auto s = latest.find(status);
    if (s == latest.end()) return "";
    auto v = s->second.find(key);
    return v == s->second.end() ? "" : v->second;
  }
};

template <class F>
bool Eventually(F&& f, std::chrono::milliseconds within = 5s) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return f();
}

// Both sides of the discovery: a reset answered on a client made after the robot's writers on
// their participant proves the server knows them all and the client's reader (the matched
// status is one side's; before the server has matched us too, it drops our first samples and
// writes its first cycles past us).
bool Handshake(client::ContactsClient& c) {
  return c.WaitForServer(5s) && Eventually([&] { return c.Reset(200ms).success; });
}

TEST(PredictionServerTest, CyclesPerWrenchReachAClientAndServicesAnswer) {
  RunningServer s;
  client::ContactsClient c({kNs, kDomain, ""});
  std::atomic<std::int64_t> newest{0};
  c.OnContacts([&](const client::Contacts& x) { newest = x.stamp_ns; });
  Robot robot;
  ASSERT_TRUE(robot.WaitMatched());
  ASSERT_TRUE(c.WaitForServer(5s));
  const auto tare = c.Tare();
  EXPECT_TRUE(tare.success) << tare.message;
  EXPECT_NE(tare.message.find("bias"), std::string::npos);
  for (int i = 0; i < 50; ++i) {
    robot.Step();
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(Eventually([&] { return newest.load() == robot.t_ns; })) << "newest cycle " << newest.load();
  EXPECT_TRUE(c.Reset().success);
  s.Stop();
  EXPECT_EQ(s.rc, 0);
  EXPECT_NE(s.log.str().find("cycles published"), std::string::npos) << s.log.str();
}

// The robot's program with its client on its own publisher's participant (as simrobot): once a
// reset is answered, the server knows the writers and the contacts reader, so the very first
// wrench has its cycle — no warm-up readings, none resent. (Under CI load the client's side
// matched before the server's and the first cycle was written past it.)
TEST(PredictionServerTest, AClientOnThePublishersParticipantHasTheFirstWrenchsCycleAfterAReset) {
  RunningServer s;
  Robot robot;
  std::atomic<std::int64_t> newest{0};  // before the client: its callback touches it until the client goes
  client::ContactsClient c(robot.participant, kNs);
  c.OnContacts([&](const client::Contacts& x) { newest = x.stamp_ns; });
  ASSERT_TRUE(robot.WaitMatched());
  ASSERT_TRUE(Handshake(c));
  robot.Step();
  EXPECT_TRUE(Eventually([&] { return newest.load() == robot.t_ns; })) << "newest cycle " << newest.load();
  EXPECT_EQ(c.received(), 1u);
}

// DDS orders one writer's samples, not several topics': here the joint states run 5 ms ahead
// of the wrenches (a driver of lower latency). Taken as they come, each joint state moved the
// fusion's clock past the wrenches still on their way, whose cycles then carried its stamp
// (the soak lost 38 cycles so). Each wrench's cycle must carry its own stamp, once.
TEST(PredictionServerTest, EveryWrenchsCycleCarriesItsOwnStampWhenAnotherTopicRunsAhead) {
  // The hold is what this test is not about: a stall of the publishing thread beyond 50 ms
  // (CI's loaded cores under a sanitizer: 42 of 200 once) releases joint states past wrenches
  // still to come, as it must in real time. Two seconds keep such stalls from reordering them.
  RunningServer s("", 2000);
  Robot robot;
  std::mutex mutex;
  std::vector<std::int64_t> stamps;
  client::ContactsClient c(robot.participant, kNs);  // every cycle counts: no warm-up to lose
  c.OnContacts([&](const client::Contacts& x) {
    std::lock_guard<std::mutex> lock(mutex);
    stamps.push_back(x.stamp_ns);
  });
  ASSERT_TRUE(robot.WaitMatched());
  ASSERT_TRUE(Handshake(c));
  constexpr int kLead = 5, kSteps = 200;
  const std::int64_t t0 = robot.t_ns;
  auto publish = [&](Reading::Kind kind, int ms) {
    Reading r;
    r.kind = kind;
    r.stamp = Timestamp(t0 + ms * 1'000'000LL);
    if (kind == Reading::Kind::kJointState) {
      r.joint_names = robot.names;
      r.joint_positions = {0.75, 1.45, 0.4, 0.6};
    } else {
      r.wrench.stamp = r.stamp;
      r.wrench.force_S = {0, 0, -5};
    }
    robot.publisher.Publish(r);
  };
  for (int ms = 1; ms <= kLead; ++ms) publish(Reading::Kind::kJointState, ms);
  for (int ms = 1; ms <= kSteps; ++ms) {
    if (ms + kLead <= kSteps) publish(Reading::Kind::kJointState, ms + kLead);
    publish(Reading::Kind::kWrench, ms);
    std::this_thread::sleep_for(1ms);
  }
  const std::int64_t last = t0 + kSteps * 1'000'000LL;
  EXPECT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return std::count(stamps.begin(), stamps.end(), last) > 0;
  }));
  s.Stop();
  std::lock_guard<std::mutex> lock(mutex);
  std::map<std::int64_t, int> per_stamp;
  for (std::int64_t st : stamps) ++per_stamp[st];
  // A silence: 4 or more stamps in a row without a cycle — wrenches lost for the F/T's
  // silence_timeout (5 ms), after which it no longer gates.
  int missing = 0, several = 0, silences = 0, run = 0;
  for (int ms = 1; ms <= kSteps; ++ms) {
    const int n = per_stamp[t0 + ms * 1'000'000LL];
    missing += n == 0;
    several += n > 1;
    run = n == 0 ? run + 1 : 0;
    silences += run == 4;
  }
  const std::string what = "of " + std::to_string(kSteps) + " wrenches, " + std::to_string(missing) +
                           " had no cycle of their own stamp, " + std::to_string(several) + " several; " +
                           std::to_string(silences) + " silences of the F/T";
  // Real time, as the flood test: exact only without a sanitizer. Instrumented, the server
  // falls behind and best-effort samples are lost (measured under ASan alone: 10–37 missing of
  // 200 in four runs, and 1 stamp with several cycles in each), so there the counts are printed,
  // not asserted. A stamp with several cycles is the silence rule's: 5 ms without a wrench and
  // the F/T no longer gates, so the joint state and then the simulator's batch of the first
  // wrench after the silence each fire a cycle of that stamp before the wrench's own.
  if (!test::kSanitized) EXPECT_EQ(missing + several, 0) << what;
  else std::printf("%s\n", what.c_str());
}

TEST(PredictionServerTest, BadMessagesAreRefusedAndCountedWhileItKeepsCycling) {
  RunningServer s;
  Robot robot;
  Diagnostics diagnostics;
  ASSERT_TRUE(robot.WaitMatched());
  dds::Writer<msg::JointState> joints(robot.participant, msg::Descriptor<msg::JointState>(), dds::TopicName(kNs + "/joint_states"), dds::kSensorQos);
  dds::Writer<msg::WrenchStamped> wrench(robot.participant, msg::Descriptor<msg::WrenchStamped>(), dds::TopicName(kNs + "/wrench"), dds::kSensorQos);
  dds::Writer<msg::Image> depth(robot.participant, msg::Descriptor<msg::Image>(), dds::TopicName(kNs + "/depth/image"), dds::kSensorQos);
  // After the writers, on their participant: the counts below are exact, none may be lost.
  std::atomic<std::int64_t> newest{0};
  client::ContactsClient c(robot.participant, kNs);
  c.OnContacts([&](const client::Contacts& x) { newest = x.stamp_ns; });
  ASSERT_TRUE(Eventually([&] { return joints.Matched() > 0 && wrench.Matched() > 0 && depth.Matched() > 0; }));
  ASSERT_TRUE(Handshake(c));
  char empty[] = "", elbow[] = "elbow", rgb[] = "rgb8";
  for (int i = 0; i < 20; ++i) {
    robot.Step();
    // A NaN wrench, a joint state with one name and no position, an unknown joint, an RGB image.
    msg::WrenchStamped w{};
    w.header = {msg::TimeFromNs(robot.t_ns + 500'000), empty};
    w.wrench.force.x = std::nan("");
    wrench.Write(w);
    std::vector<char*> names{elbow};
    std::vector<double> none, one{0.1};
    msg::JointState j{};
    j.header = {msg::TimeFromNs(robot.t_ns + 600'000), empty};
    dds::View(&j.name, names);
    dds::View(&j.position, none);
    joints.Write(j);
    dds::View(&j.position, one);
    j.header.stamp = msg::TimeFromNs(robot.t_ns + 700'000);
    joints.Write(j);
    std::vector<std::uint8_t> pixels(320 * 240 * 3);
    msg::Image image{};
    image.header = {msg::TimeFromNs(robot.t_ns), empty};
    image.encoding = rgb;
    image.width = 320;
    image.height = 240;
    image.step = 960;
    dds::View(&image.data, pixels);
    depth.Write(image);
    std::this_thread::sleep_for(2ms);
  }
  // Still cycling on the good readings after all that.
  for (int i = 0; i < 20; ++i) {
    robot.Step();
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(Eventually([&] { return newest.load() == robot.t_ns; }));
  EXPECT_TRUE(Eventually([&] { return diagnostics.Value("contactfusion: input wrench", "refused_not_finite") == "20"; }, 3s))
      << diagnostics.Value("contactfusion: input wrench", "refused_not_finite");
  EXPECT_EQ(diagnostics.Value("contactfusion: input joint_states", "refused_wrong_size"), "20");
  EXPECT_EQ(diagnostics.Value("contactfusion: input joint_states", "refused_unknown_name"), "20");
  EXPECT_EQ(diagnostics.Value("contactfusion: input depth/image", "refused_invalid"), "20");
  EXPECT_NE(diagnostics.Value("contactfusion: fusion", "cycle_time_p50_us"), "");
  EXPECT_EQ(diagnostics.Value("contactfusion: source ft", "active"), "true");
  s.Stop();
  EXPECT_EQ(s.rc, 0);
}

// A flood of malformed samples at 10 kHz beside the robot's 1 kHz: every cycle still comes,
// and the flood is refused and counted (what a broken or hostile node on the network does).
TEST(PredictionServerTest, AMalformedFloodAtTenKilohertzIsCountedWhileEveryCycleComes) {
  RunningServer s;
  Robot robot;
  Diagnostics diagnostics;
  client::ContactsClient c({kNs, kDomain, ""});
  std::atomic<int> cycles{0};
  std::atomic<std::int64_t> newest{0};
  c.OnContacts([&](const client::Contacts& x) {
    ++cycles;
    newest = x.stamp_ns;
  });
  ASSERT_TRUE(robot.WaitMatched());
  dds::Participant flood_participant(kDomain);
  dds::Writer<msg::WrenchStamped> wrench(flood_participant, msg::Descriptor<msg::WrenchStamped>(), dds::TopicName(kNs + "/wrench"), dds::kSensorQos);
  dds::Writer<msg::JointState> joints(flood_participant, msg::Descriptor<msg::JointState>(), dds::TopicName(kNs + "/joint_states"), dds::kSensorQos);
  ASSERT_TRUE(Eventually([&] { return wrench.Matched() > 0 && joints.Matched() > 0 && c.WaitForServer(1s); }));
  for (int i = 0; i < 50; ++i) {  // warm-up: the first cycles
    robot.Step();
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(Eventually([&] { return newest.load() == robot.t_ns; }));
  const int before = cycles.load();

  constexpr int kSteps = 3000;  // 3 s of the robot at 1 kHz, ten malformed samples per step
  std::atomic<bool> flooding{true};
  std::atomic<int> flooded{0};
  std::thread flood([&] {
    char empty[] = "", elbow[] = "elbow";
    std::vector<char*> names{elbow};
    std::vector<double> none;
    auto next = std::chrono::steady_clock::now();
    std::int64_t t = 5'000'000'000'000;
    while (flooding) {
      msg::WrenchStamped w{};
      w.header = {msg::TimeFromNs(++t), empty};
      w.wrench.torque.y = std::nan("");
      wrench.Write(w);
      msg::JointState j{};
      j.header = {msg::TimeFromNs(++t), empty};
      dds::View(&j.name, names);
      dds::View(&j.position, none);
      joints.Write(j);
      flooded += 2;
      next += std::chrono::microseconds(200);  // two samples per 200 us: 10 kHz
      std::this_thread::sleep_until(next);
    }
  });
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < kSteps; ++i) {
    robot.Step();
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  flooding = false;
  flood.join();
  EXPECT_TRUE(Eventually([&] { return newest.load() == robot.t_ns; })) << "the cycle of the last wrench never came";
  const int during = cycles.load() - before;
  // Real time: under a sanitizer the server falls behind and best-effort samples are dropped
  // (measured under ASan beside a second build: 1377 of 3000 cycles, 11,452 of 29,980 refused).
  if (!test::kSanitized) {
    EXPECT_EQ(during, kSteps) << "cycles lost under the flood";
  }
  std::this_thread::sleep_for(400ms);  // the next diagnostics
  const auto count = [&](const char* input, const char* key) {
    const std::string v = diagnostics.Value(std::string("contactfusion: input ") + input, key);
    return v.empty() ? 0L : std::stol(v);
  };
  const long refused = count("wrench", "refused_not_finite") + count("joint_states", "refused_wrong_size");
  std::printf("flood: %d malformed samples sent in %d ms, %ld refused and counted, %d of %d cycles\n", flooded.load(), kSteps,
              refused, during, kSteps);
  // Best-effort samples may be dropped by DDS before the server sees them; what it sees it counts.
  if (!test::kSanitized) {
    EXPECT_GE(refused, flooded.load() * 9 / 10);
  }
  EXPECT_GT(refused, 0);
  EXPECT_LE(refused, flooded.load());
  s.Stop();
  EXPECT_EQ(s.rc, 0);
}

TEST(PredictionServerTest, PlugAndUnplugAtRunTime) {
  RunningServer s;
  dds::Participant p(kDomain);
  const std::string plug = kNs + "/plug", unplug = kNs + "/unplug";
  dds::Writer<msg::PlugRequest> plug_q(p, msg::Descriptor<msg::PlugRequest>(), dds::RequestTopicName(plug), dds::kReliableQos);
  dds::Reader<msg::PlugResponse> plug_r(p, msg::Descriptor<msg::PlugResponse>(), dds::ReplyTopicName(plug), dds::kReliableQos);
  dds::Writer<msg::UnplugRequest> unplug_q(p, msg::Descriptor<msg::UnplugRequest>(), dds::RequestTopicName(unplug), dds::kReliableQos);
  dds::Reader<msg::UnplugResponse> unplug_r(p, msg::Descriptor<msg::UnplugResponse>(), dds::ReplyTopicName(unplug), dds::kReliableQos);
  ASSERT_TRUE(Eventually([&] { return plug_q.Matched() && plug_r.Matched() && unplug_q.Matched() && unplug_r.Matched(); }));
  std::int64_t seq = 0;
  auto call_unplug = [&](const char* source) {
    msg::UnplugRequest q{7, ++seq, const_cast<char*>(source)};
    unplug_q.Write(q);
    std::optional<std::pair<bool, std::string>> reply;
    Eventually([&] {
      unplug_r.Take([&](const msg::UnplugResponse& r, const dds_sample_info_t&) {
        if (r.client_guid == 7 && r.sequence_number == seq) reply = {r.success, dds::Text(r.message)};
      });
      return reply.has_value();
    });
    return reply;
  };
  auto call_plug = [&](const char* source, const char* settings) {
    msg::PlugRequest q{7, ++seq, const_cast<char*>(source), const_cast<char*>(settings)};
    plug_q.Write(q);
    std::optional<std::pair<bool, std::string>> reply;
    Eventually([&] {
      plug_r.Take([&](const msg::PlugResponse& r, const dds_sample_info_t&) {
        if (r.client_guid == 7 && r.sequence_number == seq) reply = {r.success, dds::Text(r.message)};
      });
      return reply.has_value();
    });
    return reply;
  };
  auto r = call_unplug("tactile");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->first) << r->second;
  r = call_plug("tactile", "{ttl: 0.1, silence_timeout: 0.2}");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->first) << r->second;
  r = call_plug("tactile", "");  // already plugged
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->first);
  EXPECT_NE(r->second.find("already_plugged"), std::string::npos) << r->second;
  r = call_plug("sonar", "");
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->first);
  r = call_plug("tactile", "{ttl: banana}");
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->first);
  EXPECT_NE(r->second.find("ttl"), std::string::npos) << r->second;
}

TEST(PredictionServerTest, BadOptionsAreRefusedBeforeServing) {
  test::UseLoopbackDds();
  std::ostringstream log;
  ServerOptions o;
  o.config = CONTACTFUSION_SOURCE_DIR "/config/service.yaml";
  o.domain = kDomain;
  o.ns = "/bad//ns";
  EXPECT_THROW(PredictionServer(o, &log), std::invalid_argument);
  o.ns = "/ok";
  o.remaps = {"joint_states"};
  EXPECT_THROW(PredictionServer(o, &log), std::invalid_argument);
  o.remaps = {};
  o.record = "/nonexistent/folder/record.jsonl";
  EXPECT_THROW(PredictionServer(o, &log), std::runtime_error);
}

// --record never replaces an earlier file with less than a complete recording, and never
// overwrites an earlier recording's depth images.
TEST(ReadingRecorderTest, AnEarlierFileIsReplacedOnlyByACompleteRecording) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "reading_recorder";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "rec.jsonl").string();
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  std::ofstream(file) << "earlier\n";
  predictor::Reading tare;
  tare.kind = predictor::Reading::Kind::kTare;
  tare.stamp = Timestamp(5);
  {
    ReadingRecorder cut_short(file);
    ASSERT_TRUE(cut_short.Write(tare));
  }  // never closed (a server killed mid-run): the earlier file stays, the partial one beside it
  EXPECT_EQ(read(file), "earlier\n");
  EXPECT_TRUE(std::filesystem::exists(file + ".partial"));
  ReadingRecorder complete(file);
  ASSERT_TRUE(complete.Write(tare));
  EXPECT_EQ(read(file), "earlier\n");  // not before Close
  ASSERT_TRUE(complete.Close());
  EXPECT_NE(read(file).find("tare"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(file + ".partial"));
  std::filesystem::create_directories(dir / "rec.jsonl.depth");
  EXPECT_THROW(ReadingRecorder{file}, std::runtime_error);
}

TEST(PredictionServerTest, SharePeerSpecGivesTheOtherWorldsPose) {
  const auto [ns, X] = ParseSharePeer("/robot_a=1,2,3,0,0,90");
  EXPECT_EQ(ns, "/robot_a");
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));  // yaw 90°
  EXPECT_TRUE(ParseSharePeer("robot_b").second.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_THROW(ParseSharePeer("/a=1,2,3"), std::invalid_argument);
  EXPECT_THROW(ParseSharePeer("/a=1,2,3,0,0,x"), std::invalid_argument);
  EXPECT_THROW(ParseSharePeer("/"), std::invalid_argument);
  EXPECT_THROW(ParseSharePeer("/a=1,2,3,0,0,inf"), std::invalid_argument);
}

TEST(ContactsClientTest, TareWithoutAServerSaysSo) {
  test::UseLoopbackDds();
  client::ContactsClient c({"/nobody_here", kDomain, ""});
  const auto r = c.Tare(100ms);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("no server answers"), std::string::npos) << r.message;
  EXPECT_FALSE(c.WaitForServer(50ms));
}

}  // namespace
}  // namespace contactfusion::server
