// DDS Security on the server: with certificates of its CA a robot publishes and a client
// reads as usual; a participant without them — none at all, or a certificate of another CA —
// can neither put samples into the fusion (a forged wrench or batch would blind or fool the
// robot) nor read the contacts.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "contactfusion/client/contacts_client.hpp"
#include "contactfusion/dds/entity.hpp"
#include "contactfusion/dds/messages.hpp"
#include "contactfusion/dds/ros_names.hpp"
#include "contactfusion/dds/security.hpp"
#include "contactfusion/server/prediction_server.hpp"
#include "contactfusion/server/reading_publisher.hpp"
#include "predictor/dds/dds_test_env.hpp"
#include "test_utils.hpp"

namespace contactfusion::server {
namespace {

namespace fs = std::filesystem;
namespace msg = dds::msg;
using namespace std::chrono_literals;
constexpr int kDomain = 44;
const std::string kNs = "/secure_test";

// Folders made by the project's own script: server and robot of one CA, rogue of another.
const fs::path& Certificates() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(::testing::TempDir()) / "SecurityTest.certificates";
    fs::remove_all(d);
    const std::string script = CONTACTFUSION_SOURCE_DIR "/scripts/make_security.sh";
    const std::string quiet = " > /dev/null 2>&1";
    EXPECT_EQ(std::system(("bash " + script + " " + (d / "ours").string() + " server robot" + quiet).c_str()), 0);
    EXPECT_EQ(std::system(("bash " + script + " " + (d / "theirs").string() + " rogue" + quiet).c_str()), 0);
    return d;
  }();
  return dir;
}

template <class F>
bool Eventually(F&& f, std::chrono::milliseconds within) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return f();
}

msg::WrenchStamped Wrench(std::int64_t t_ns, char* frame) {
  msg::WrenchStamped w{};
  w.header = {msg::TimeFromNs(t_ns), frame};
  w.wrench.force.z = -5;
  return w;
}

// An intruder in a process of its own (Cyclone keeps one security setup per domain and
// process: a participant without certificates is refused beside a secured one, so in-process
// intruders would prove nothing). For `seconds` it writes forged wrenches, newer than the
// robot's, onto the server's wrench topic and reads its contacts. Exit code: 0 when nothing
// matched and nothing was read, 1 when it reached the server, 2 when DDS failed.
[[noreturn]] void RunIntruder(const std::string& security_dir, double seconds) {
  int code = 0;
  try {
    dds::Participant p(kDomain, security_dir);
    dds::Writer<msg::WrenchStamped> wrench(p, msg::Descriptor<msg::WrenchStamped>(), dds::TopicName(kNs + "/wrench"), dds::kSensorQos);
    dds::Reader<msg::ContactArray> contacts(p, msg::Descriptor<msg::ContactArray>(), dds::TopicName(kNs + "/contacts"), dds::kReliableQos);
    char frame[] = "";
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      wrench.Write(Wrench(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count() +
                              3'000'000'000LL, frame));
      if (wrench.Matched() > 0) code = 1;
      contacts.Take([&](const msg::ContactArray&, const dds_sample_info_t&) { code = 1; });
      std::this_thread::sleep_for(1ms);
    }
  } catch (const std::exception&) {
    code = 2;
  }
  std::_Exit(code);
}

pid_t StartIntruder(const std::string& security_dir) {
  const pid_t pid = fork();  // before this process creates any DDS entity
  if (pid == 0) RunIntruder(security_dir, 8.0);
  return pid;
}

int ExitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

TEST(SecurityTest, OnlyParticipantsOfTheCaReachTheFusionAndItsContacts) {
  test::UseLoopbackDds();
  const fs::path certs = Certificates();
  ASSERT_TRUE(fs::exists(certs / "ours" / "server" / "permissions.p7s")) << "scripts/make_security.sh failed (openssl?)";
  const pid_t plain = StartIntruder("");
  const pid_t rogue = StartIntruder((certs / "theirs" / "rogue").string());
  std::ostringstream log;
  ServerOptions o;
  o.config = CONTACTFUSION_SOURCE_DIR "/config/service.yaml";
  o.ns = kNs;
  o.domain = kDomain;
  o.security_dir = (certs / "ours" / "server").string();
  o.markers_rate = 0;
  PredictionServer server(o, &log);
  std::atomic<bool> stop{false};
  std::thread thread([&] { server.Run(stop); });

  // The robot, with its certificate: joint states and wrenches, and a client reading contacts.
  dds::Participant robot(kDomain, (certs / "ours" / "robot").string());
  ReadingPublisher publisher(robot, kNs, {}, {});
  std::atomic<std::int64_t> newest{0};
  // On the robot's participant, after its writers: a reset answered proves the server has
  // matched them (matched here is only our side; the count below is exact).
  client::ContactsClient client(robot, kNs);
  client.OnContacts([&](const client::Contacts& c) { newest = c.stamp_ns; });
  ASSERT_TRUE(Eventually([&] { return publisher.Matched(); }, 10s)) << "the secured robot never matched the server";
  ASSERT_TRUE(Eventually([&] { return client.Reset(200ms).success; }, 10s)) << "the secured server never answered a reset";

  auto names = std::make_shared<const std::vector<std::string>>(std::vector<std::string>{"joint2", "joint4", "joint6", "joint7"});
  std::int64_t t_ns = 1'000'000'000;
  constexpr int kSteps = 300;
  for (int i = 0; i < kSteps; ++i) {
    t_ns += 1'000'000;
    predictor::Reading j;
    j.kind = predictor::Reading::Kind::kJointState;
    j.stamp = Timestamp(t_ns);
    j.joint_names = names;
    j.joint_positions = {0.75, 1.45, 0.4, 0.6};
    publisher.Publish(j);
    predictor::Reading w;
    w.kind = predictor::Reading::Kind::kWrench;
    w.stamp = w.wrench.stamp = Timestamp(t_ns);
    w.wrench.force_S = {0, 0, -5};
    publisher.Publish(w);
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(Eventually([&] { return newest.load() == t_ns; }, 5s)) << "the secured client got no contacts of the last wrench";
  std::this_thread::sleep_for(300ms);
  stop = true;
  thread.join();

  // The server's own count: the robot's wrenches (all of them in real time; under a sanitizer
  // some best-effort samples are dropped), none of the intruders'.
  const std::string summary = log.str();
  const std::size_t at = summary.find("  wrench: ");
  ASSERT_NE(at, std::string::npos) << summary;
  const int received = std::stoi(summary.substr(at + 10));
  if (!test::kSanitized) {
    EXPECT_EQ(received, kSteps) << summary;
  }
  EXPECT_GT(received, 0) << summary;
  EXPECT_LE(received, kSteps) << "an intruder's wrenches were counted\n" << summary;
  EXPECT_NE(summary.find("wrench: " + std::to_string(received) + " received, 0 refused"), std::string::npos) << summary;
  EXPECT_EQ(ExitCode(plain), 0) << "a participant without certificates reached the server (1) or failed (2)";
  EXPECT_EQ(ExitCode(rogue), 0) << "a participant of another CA reached the server (1) or failed (2)";

}

TEST(SecurityTest, AMissingFileIsNamed) {
  const fs::path dir = fs::path(::testing::TempDir()) / "SecurityTest.incomplete";
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_THROWS_MESSAGE(dds::Participant(kDomain, dir.string()), dds::DdsError, "identity_ca.pem is missing");
  EXPECT_THROWS_MESSAGE(dds::Participant(kDomain, (dir / "nope").string()), dds::DdsError, "not a folder");
}

}  // namespace
}  // namespace contactfusion::server
