// One trial of the grasping experiment with the primitive on a running server's contacts,
// through the client library, over loopback DDS at the wall clock's rate: the same interface
// a real controller uses (the experiment itself runs the service in-process).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "contactfusion/client/contacts_client.hpp"
#include "contactfusion/dds/entity.hpp"
#include "contactfusion/io/robot_config_yaml.hpp"
#include "contactfusion/server/prediction_server.hpp"
#include "contactfusion/server/reading_publisher.hpp"
#include "contactfusion/validation/grasp_experiment.hpp"
#include "predictor/dds/dds_test_env.hpp"
#include "test_utils.hpp"

namespace contactfusion::server {
namespace {

using namespace std::chrono_literals;
constexpr int kDomain = 43;
const std::string kNs = "/grasp_test";
const std::string kConfig = CONTACTFUSION_SOURCE_DIR "/config/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the shipped config");
  return text.replace(at, from.size(), to);
}

// The shipped service with the grasping world as its mirror and the experiment's F/T
// threshold, as files a server loads.
std::string WriteServiceConfig(const predictor::GraspScenarioConfig& sc) {
  const std::string dir = testing::TempDir() + "grasp_over_dds_test";
  std::filesystem::create_directories(dir);
  std::ostringstream threshold;
  threshold << "detection_threshold: " << sc.detection_threshold << " ";
  std::ofstream(dir + "/generators.yaml") << Replaced(ReadText(kConfig + "generators.yaml"), "detection_threshold: 3.0 ", threshold.str());
  std::string service = ReadText(kConfig + "service.yaml");
  service = Replaced(service, "robot: robots/builtin.yaml", "robot: " + kConfig + "robots/builtin.yaml");
  service = Replaced(service, "objects: scenes/builtin_objects.yaml", "objects: " + kConfig + "scenes/grasp_bottle.yaml");
  service = Replaced(service, "generators: generators.yaml", "generators: " + dir + "/generators.yaml");
  service = Replaced(service, "fusion: service_fusion.yaml", "fusion: " + kConfig + "service_fusion.yaml");
  service = Replaced(service, "confidence: confidence.yaml", "confidence: " + kConfig + "confidence.yaml");
  std::ofstream(dir + "/service.yaml") << service;
  return dir + "/service.yaml";
}

// Readings published as the robot's drivers would; contacts from the client's callback.
class DdsFeed : public predictor::GraspContactFeed {
 public:
  DdsFeed(const scene::Robot& robot, const std::string& object)
      : model_(robot.model), publisher_(participant_, kNs, robot.tactile_pads, {object}), client_({kNs, kDomain, ""}) {
    client_.OnContacts([this](const client::Contacts& c) {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = c;
    });
  }
  bool Ready() {
    for (int i = 0; i < 500 && !publisher_.Matched(); ++i) std::this_thread::sleep_for(10ms);
    return publisher_.Matched() && client_.WaitForServer(5s);
  }
  void Deliver(const predictor::Reading& r) override {
    if (r.kind == predictor::Reading::Kind::kTare) {
      tared_ = client_.Tare().success;  // a service: the next wrench becomes the bias
      return;
    }
    publisher_.Publish(r);
  }
  void Latest(const scene::KinematicsData& measured, std::vector<predictor::AttributedContact>* out) override {
    std::lock_guard<std::mutex> lock(mutex_);
    out->clear();
    for (const client::Contact& c : latest_.contacts) {
      predictor::AttributedContact a;
      a.contact.centroid_W = Eigen::Vector3d(c.point_world[0], c.point_world[1], c.point_world[2]);
      a.confidence = c.confidence;
      if (const auto link = model_.FindLink(c.link); !c.link.empty() && link) {
        a.link = scene::LinkIndex(*link);  // where on the link now
        a.surface_W = measured.X_WL[static_cast<std::size_t>(*link)] *
                      Eigen::Vector3d(c.point_link[0], c.point_link[1], c.point_link[2]);
      }
      out->push_back(a);
    }
    received_ = client_.received();
  }
  bool tared() const { return tared_; }
  std::uint64_t received() const { return received_; }

 private:
  const scene::RobotModel& model_;
  dds::Participant participant_{kDomain};
  ReadingPublisher publisher_;
  std::mutex mutex_;
  client::Contacts latest_;
  // Last, so it is destroyed first: its thread runs the callback, which writes latest_ (declared
  // before mutex_ and latest_, it outlived them — a race ThreadSanitizer found).
  client::ContactsClient client_;
  bool tared_{false};
  std::uint64_t received_{0};
};

TEST(GraspOverDdsTest, TheFusedPrimitiveOnAServersContactsGraspsWhereOpenLoopMisses) {
  test::UseLoopbackDds();
  const predictor::GraspScenarioConfig sc =
      predictor::LoadGraspScenario(CONTACTFUSION_SOURCE_DIR "/tests/predictor/validation/data/grasp_reduced.yaml");
  const predictor::GraspControllerRow open_loop = sc.controllers[0], fused = sc.controllers[1];
  ASSERT_FALSE(open_loop.contacts);
  // Trial 46 of seed 1: the bottle believed 4 cm behind where it is (and 1 cm aside); open loop
  // drives into it and knocks it over. (The server's robot is the shipped one, without the
  // experiment's link-offset errors: the trial checks the interface, not the figures.)
  constexpr int kTrial = 46;
  const predictor::GraspOutcome open = predictor::RunGraspTrial(sc, 1, kTrial, open_loop, nullptr);
  EXPECT_FALSE(open.success) << "open loop knocks it: " << open.push_m;

  ServerOptions o;
  o.config = WriteServiceConfig(sc);
  o.ns = kNs;
  o.domain = kDomain;
  std::ostringstream log;
  PredictionServer server(o, &log);
  std::atomic<bool> stop{false};
  std::thread serving([&] { server.Run(stop); });
  const scene::Robot robot = predictor::LoadRobot(sc.robot);
  predictor::GraspOutcome outcome;
  std::uint64_t received = 0;
  bool tared = false;
  {
    DdsFeed feed(robot, sc.object.name);
    ASSERT_TRUE(feed.Ready()) << log.str();
    const auto start = std::chrono::steady_clock::now();
    outcome = predictor::RunGraspTrial(sc, 1, kTrial, fused, &feed, [&](double t) {
      std::this_thread::sleep_until(start + std::chrono::microseconds(static_cast<std::int64_t>(t * 1e6)));
    });
    received = feed.received();
    tared = feed.tared();
  }
  stop = true;
  serving.join();
  EXPECT_TRUE(tared) << "the tare service answered";
  EXPECT_GT(received, 1000u) << "cycles came back over DDS";
  std::ostringstream acted;
  for (const grasp::ActedContact& a : outcome.acted)
    acted << "  t " << a.t << " s, " << (a.on_palm_side ? "palm side" : "finger") << ", lateral " << a.lateral << " m, shift " << a.shift
          << " m, " << (a.real ? "real" : "nothing touched") << "\n";
  EXPECT_TRUE(outcome.success) << outcome.failure << "\ncontacts acted on:\n" << acted.str() << log.str();
  EXPECT_FALSE(outcome.acted.empty());
  // Open loop pushes it 4 cm; over DDS on a loaded machine the contacts come a few ms later
  // than in-process (1.1 cm was seen with both cores busy), hence the looser bound. How far is
  // a matter of keeping up with the wall clock, which holds only without a sanitizer: under
  // AddressSanitizer beside another test the grasp still succeeded, pushing it 6.0 cm.
  if (!test::kSanitized) {
    EXPECT_LT(outcome.push_m, 0.02);
  }
  EXPECT_GT(open.push_m, 0.03);
}

}  // namespace
}  // namespace contactfusion::server
