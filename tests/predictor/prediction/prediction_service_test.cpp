#include "contactfusion/prediction/prediction_service.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/cli/fuse_command.hpp"
#include "contactfusion/io/fuse_records.hpp"
#include "contactfusion/io/service_config_yaml.hpp"
#include "test_utils.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

// A service YAML beside a copy of nothing: paths point into the repository.
std::string ServiceYaml(const std::string& extra, const std::string& robot = kSource + "/config/robots/builtin.yaml") {
  return test::WriteTempFile("service.yaml", "robot: " + robot + "\nobjects: " + kSource +
                                                 "/config/scenes/builtin_objects.yaml\ngenerators: " + kSource +
                                                 "/config/generators.yaml\nfusion: " + kSource +
                                                 "/config/service_fusion.yaml\n" + extra);
}

// Drives the service: the robot in its ready pose, F/T tared, then a 4 N push on the outside of
// finger 1's distal phalanx for 20 ms at 1 kHz.
struct Drive {
  PredictionService service;
  JsonlBatchRecorder recorder;
  Eigen::Vector3d contact_W;
  std::vector<CycleOutput> cycles;

  explicit Drive(const std::string& yaml, std::ostream* record = nullptr)
      : service(LoadServiceSetup(yaml)), recorder(record) {
    const std::vector<std::string> names{"joint2", "joint4", "joint6", "joint7"};
    const std::vector<double> q{0.75, 1.45, 0.4, 0.6};
    generators::HandModel hand(service.mirror().robot(), 0.005);
    std::int64_t t = 1'000'000;
    EXPECT_FALSE(service.OnJointState(Timestamp(t), names, q));
    if (record != nullptr) service.Record(&recorder);
    const scene::KinematicsData& d = service.mirror().kinematics();
    const Eigen::Isometry3d X_WS = hand.SensorPose(d);
    const Eigen::Vector3d g = X_WS.linear().transpose() * (hand.total_mass() * Eigen::Vector3d(0, 0, -9.81));
    const Eigen::Vector3d gt = hand.CenterOfMassInSensor(d).cross(g);
    const int tip = *service.mirror().model().FindLink("finger1_distal");
    contact_W = d.X_WL[tip] * Eigen::Vector3d(0.009, 0, 0.03);
    const Eigen::Vector3d f_W = d.X_WL[tip].linear() * Eigen::Vector3d(-4, 0, 0);
    service.Tare();
    for (int i = 0; i < 30; ++i) {
      t += 1'000'000;
      EXPECT_FALSE(service.OnJointState(Timestamp(t - 500'000), names, q));
      generators::WrenchReading r;
      r.stamp = Timestamp(t);
      r.force_S = g;
      r.torque_S = gt;
      if (i >= 10) {  // contact from the 10th reading on
        const Eigen::Vector3d f_S = X_WS.linear().transpose() * f_W;
        r.force_S += f_S;
        r.torque_S += (X_WS.inverse() * contact_W).cross(f_S);
      }
      EXPECT_FALSE(service.OnWrench(r));
      for (auto& c : service.TakeCycles()) cycles.push_back(std::move(c));
    }
  }
};

TEST(PredictionServiceTest, DetectsAttributesAndReportsTheContact) {
  Drive run(ServiceYaml("simulator: sampled\n"));
  ASSERT_EQ(run.cycles.size(), 30u);  // one per F/T reading: only the F/T gates
  EXPECT_TRUE(run.cycles[5].contacts.empty());
  const CycleOutput& last = run.cycles.back();
  ASSERT_FALSE(last.contacts.empty());
  const AttributedContact& c = last.contacts[0];
  EXPECT_LT((c.contact.centroid_W - run.contact_W).norm(), 0.015);
  EXPECT_EQ(run.service.mirror().model().links()[static_cast<std::size_t>(c.link.value().value())].name, "finger1_distal");
  int made = 0;
  for (const auto& cycle : run.cycles)
    for (const auto& e : cycle.events) made += e.kind == ContactEvent::Kind::kMade;
  EXPECT_GE(made, 1);
  // Nothing in the mirror is near that finger: the contact is a surprise.
  bool unexpected = false;
  for (const auto& s : last.surprises) unexpected |= s.kind == SurpriseEvent::Kind::kUnexpected;
  EXPECT_TRUE(unexpected);
  // Health: every source plugged, the F/T active and gating.
  bool ft_ok = false;
  for (const auto& s : run.service.Health()) ft_ok |= s.name == "ft" && s.active && s.gating && s.batches == 30;
  EXPECT_TRUE(ft_ok);
}

TEST(PredictionServiceTest, ReportsFeltContactsWithTheirConfidenceStrongestFirst) {
  Drive all(ServiceYaml("simulator: sampled\nmin_confidence: 0\nrequire_felt: false\n"));
  // A push on the back of a fingertip, felt by the F/T alone, no camera image, nothing in the
  // mirror near: the model gives it little confidence, and it is still reported (keep_strongest).
  Drive selected(ServiceYaml("simulator: sampled\nconfidence: " + kSource + "/config/confidence.yaml\nmin_confidence: 0.5\n"));
  const CycleOutput& last = selected.cycles.back();
  ASSERT_EQ(last.contacts.size(), 1u);
  EXPECT_LT(last.contacts[0].confidence, 0.5);
  EXPECT_LE(last.contacts.size(), all.cycles.back().contacts.size());
  for (std::size_t i = 0; i < last.contacts.size(); ++i) {
    const AttributedContact& c = last.contacts[i];
    EXPECT_GT(c.confidence, 0.0);
    if (i > 0) {
      EXPECT_LE(c.contact.total_likelihood, last.contacts[i - 1].contact.total_likelihood) << "strongest first";
    }
  }
  EXPECT_LT((last.contacts[0].contact.centroid_W - selected.contact_W).norm(), 0.015);
  // The reported contacts alone explain the measured 4 N.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const AttributedContact& c : last.contacts)
    if (c.force_W) sum += *c.force_W;
  EXPECT_NEAR(sum.norm(), 4.0, 0.5);
  // Without a model every contact is 0.5.
  for (const AttributedContact& c : all.cycles.back().contacts) EXPECT_EQ(c.confidence, 0.5);
}

TEST(PredictionServiceTest, DeterministicAndItsRecordingReplaysThroughFuse) {
  const std::string yaml = ServiceYaml("simulator: mean_pose\ninside_robot_margin: 0\nnull_seen_through: false\n");
  std::ostringstream record_a, record_b;
  Drive a(yaml, &record_a), b(yaml, &record_b);
  EXPECT_EQ(record_a.str(), record_b.str());  // same input, same batches
  ASSERT_FALSE(a.cycles.back().contacts.empty());
  // Replay the recording with the service's condenser and no pre-declared sources.
  const std::string input = test::WriteTempFile("recording.jsonl", record_a.str());
  FuseOptions o;
  o.input = input;
  o.config = kSource + "/config/service_fusion.yaml";  // the service's condenser, no sources
  o.strict = true;
  std::istringstream none;
  std::ostringstream out1, out2, err;
  ASSERT_EQ(RunFuse(o, none, out1, err), 0) << err.str();
  ASSERT_EQ(RunFuse(o, none, out2, err), 0);
  EXPECT_EQ(out1.str(), out2.str());  // byte-identical
  const auto doc = nlohmann::json::parse(out1.str());
  ASSERT_EQ(doc["cycles"].size(), a.cycles.size());
  const auto& replayed = doc["cycles"].back()["contacts"][0]["centroid"];
  const Eigen::Vector3d service_centroid = a.cycles.back().contacts[0].contact.centroid_W;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(replayed[i].get<double>(), service_centroid[i]);
}

TEST(PredictionServiceTest, BadInputIsRefusedWithAReason) {
  PredictionService service(LoadServiceSetup(ServiceYaml("simulator: off\n")));
  EXPECT_EQ(service.OnJointState(Timestamp(1), {"elbow"}, {0.1})->detail, "unknown joint 'elbow'");
  generators::WrenchReading r;
  r.force_S = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_NE(service.OnWrench(r)->detail.find("nan"), std::string::npos);
  EXPECT_NE(service.OnObjectPose("ghost", {})->detail.find("unknown object 'ghost'"), std::string::npos);
  generators::TactileReading t;
  EXPECT_NE(service.OnTactile(t)->detail.find("pad_count"), std::string::npos);
  // Counted by kind: the unknown joint and object, the NaN wrench, the wrong pad count.
  EXPECT_EQ(service.refusals()[RefusalKind::kUnknownName], 2u);
  EXPECT_EQ(service.refusals()[RefusalKind::kNotFinite], 1u);
  EXPECT_EQ(service.refusals()[RefusalKind::kWrongSize], 1u);
  EXPECT_THROWS_MESSAGE(PredictionService(LoadServiceSetup(ServiceYaml("simulator: maybe\n"))), LoadError, "simulator: got .maybe.");
  for (const char* key : {"simulator_rate", "motion_rate", "null_refresh_rate"})
    EXPECT_THROWS_MESSAGE(PredictionService(LoadServiceSetup(ServiceYaml(std::string(key) + ": 0\n"))), LoadError,
                          std::string(key) + ": expected a rate > 0 Hz, got 0");
  EXPECT_THROWS_MESSAGE(PredictionService(LoadServiceSetup(ServiceYaml("surprise_hold: -0.01\n"))), LoadError,
                        "surprise_hold: expected a duration in \\[0, 60\\] s, got -0.01");
}

// A refused wrench has no effect: it ran the simulator at its stamp before it was checked, so
// NaN wrenches stamped in the future put simulator batches there (found by the server's flood
// test: 3000 wrenches gave 9277 cycles).
TEST(PredictionServiceTest, ARefusedWrenchLeavesNoBatchBehind) {
  std::ostringstream record;
  PredictionService service(LoadServiceSetup(ServiceYaml("")));
  JsonlBatchRecorder recorder(&record);
  ASSERT_FALSE(service.OnJointState(Timestamp(1'000'000), {"joint2", "joint4", "joint6", "joint7"}, {0.75, 1.45, 0.4, 0.6}));
  service.Record(&recorder);
  generators::WrenchReading r;
  r.stamp = Timestamp(5'000'000'000'000);
  r.force_S = Eigen::Vector3d(0, 0, -5);
  r.torque_S = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  ASSERT_TRUE(service.OnWrench(r).has_value());
  EXPECT_EQ(record.str().find("\"stamp_ns\": 5000000000000"), std::string::npos) << record.str();
  EXPECT_EQ(record.str().find("5000000000000"), std::string::npos) << record.str();
}

// Motion support predicts at motion_rate. Drive's joint states: one at 1 ms (before the
// recording), then 30 recorded ones at 1.5, 2.5, …, 30.5 ms. At 1000 Hz all but the first
// (0.5 ms after the one before) are due; at 100 Hz, 10.5, 20.5 and 30.5 ms (5 % early counts).
TEST(PredictionServiceTest, MotionSupportPredictsAtItsRate) {
  auto batches = [](const std::string& rate) {
    std::ostringstream record;
    Drive drive(ServiceYaml("simulator: off\nmotion_rate: " + rate + "\n"), &record);
    int n = 0;
    std::istringstream lines(record.str());
    for (std::string line; std::getline(lines, line);) {
      const auto j = nlohmann::json::parse(line);
      if (j.value("source", "") == "motion" && !j.contains("event")) ++n;
    }
    return n;
  };
  EXPECT_EQ(batches("1000"), 29);
  EXPECT_EQ(batches("100"), 3);
}

}  // namespace
}  // namespace contactfusion::predictor

namespace contactfusion::predictor {
namespace {

TEST(PredictionServiceTest, ShippedServiceConfigLoads) {
  PredictionService service(LoadServiceSetup(std::string(CONTACTFUSION_SOURCE_DIR) + "/config/service.yaml"));
  std::vector<std::string> names;
  for (const auto& s : service.Health()) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"finger", "ft", "motion", "range", "simulator", "tactile"}));
}

}  // namespace
}  // namespace contactfusion::predictor

namespace contactfusion::predictor {
namespace {

// Nothing is tied to the built-in robot: the service on a KUKA iiwa with an Allegro hand
// composed on its flange (the third-party models folder), F/T on the flange.
TEST(PredictionServiceTest, RunsOnIiwaWithAllegroHand) {
  CF_ROBOT_MODEL(iiwa, "kuka_iiwa/model.urdf");
  CF_ROBOT_MODEL(allegro, "allegro_hand/allegro_hand_description_right.urdf");
  const std::string robot = test::WriteTempFile(
      "iiwa_allegro.yaml", "robot:\n  urdfs:\n    - file: " + iiwa + "\n    - file: " + allegro +
                               "\n      attach_to: lbr_iiwa_link_7\n      offset: {xyz: [0, 0, 0.05], rpy: [0, 0, 0]}\n"
                               "  force_torque: {link: lbr_iiwa_link_7, pose: {xyz: [0, 0, 0.045], rpy: [0, 0, 0]}}\n");
  const std::string yaml = test::WriteTempFile(
      "iiwa_service.yaml", "robot: " + robot + "\nfusion: " + std::string(CONTACTFUSION_SOURCE_DIR) +
                               "/config/service_fusion.yaml\nsimulator: off\ninside_robot_margin: 0\n");
  PredictionService service(LoadServiceSetup(yaml));
  const std::vector<std::string> names{"lbr_iiwa_joint_2", "lbr_iiwa_joint_4", "joint_1.0", "joint_5.0"};
  const std::vector<double> q{0.6, -1.2, 0.3, 0.3};
  ASSERT_FALSE(service.OnJointState(Timestamp(1'000'000), names, q));
  generators::HandModel hand(service.mirror().robot(), 0.005);
  const scene::KinematicsData& d = service.mirror().kinematics();
  // A push on the outside of the thumb tip's sphere (link_15.0_tip), along its outward normal.
  const int tip = *service.mirror().model().FindLink("link_15.0_tip");
  const auto& sphere = service.mirror().model().links()[tip].collisions.at(0);
  const Eigen::Vector3d centre = d.X_WL[tip] * sphere.X_BS.translation();
  const Eigen::Vector3d out = (centre - hand.SensorPose(d).translation()).normalized();
  const Eigen::Vector3d contact = centre + sphere.geometry.radius * out;
  const Eigen::Isometry3d X_WS = hand.SensorPose(d);
  const Eigen::Vector3d f_S = X_WS.linear().transpose() * (-4.0 * out);
  service.Tare();
  std::vector<CycleOutput> cycles;
  for (int i = 0; i < 20; ++i) {
    generators::WrenchReading r;
    r.stamp = Timestamp((2 + i) * 1'000'000LL);
    const Eigen::Vector3d g = X_WS.linear().transpose() * (hand.total_mass() * Eigen::Vector3d(0, 0, -9.81));
    r.force_S = g;
    r.torque_S = hand.CenterOfMassInSensor(d).cross(g);
    if (i > 0) {
      r.force_S += f_S;
      r.torque_S += (X_WS.inverse() * contact).cross(f_S);
    }
    ASSERT_FALSE(service.OnWrench(r));
    for (auto& c : service.TakeCycles()) cycles.push_back(std::move(c));
  }
  ASSERT_EQ(cycles.size(), 20u);
  ASSERT_FALSE(cycles.back().contacts.empty());
  const AttributedContact& c = cycles.back().contacts[0];
  EXPECT_LT((c.contact.centroid_W - contact).norm(), 0.02);
  const std::string link = service.mirror().model().links()[static_cast<std::size_t>(c.link.value().value())].name;
  EXPECT_TRUE(link.rfind("link_15", 0) == 0 || link.rfind("link_14", 0) == 0) << link;  // the thumb
}

}  // namespace
}  // namespace contactfusion::predictor

namespace contactfusion::predictor {
namespace {

TEST(PredictionServiceTest, PlugAndUnplugAtRunTime) {
  PredictionService service(LoadServiceSetup(ServiceYaml("simulator: off\n")));
  EXPECT_FALSE(service.Unplug("finger", Timestamp(10)));
  EXPECT_EQ(service.Unplug("finger", Timestamp(11))->detail, "unknown_source");
  fusion::SourceSettings s;
  s.type = fusion::HypothesisType::kRegular;
  s.gating = false;
  EXPECT_FALSE(service.Plug("finger", s, Timestamp(12)));
  EXPECT_EQ(service.Plug("finger", s, Timestamp(13))->detail, "already_plugged");
  // A name no generator of the service feeds would never deliver: refused, naming them.
  const auto sonar = service.Plug("sonar", s, Timestamp(14));
  ASSERT_TRUE(sonar);
  EXPECT_EQ(sonar->kind, RefusalKind::kUnknownName);
  EXPECT_NE(sonar->detail.find("ft, tactile"), std::string::npos);
  ASSERT_TRUE(service.BuiltSettings("ft"));
  EXPECT_FALSE(service.BuiltSettings("sonar"));
}

// Three touches of the box along finger 1's distal phalanx (the robot still), each 20 ms and
// followed by 30 ms without contact: a touch counts once it is over (its evidence has
// expired). Returns whether a cycle refined the box; *belief and *pose are then the service's
// ObjectBelief and ObjectPose of it, *sent the mirror's estimate. With `swing` > 0 the arm's
// joint2 turns by that much halfway through each touch and back once it is over: the felt
// contact moves with the hand, so its mean is a point the robot never touched. `seen`, when
// given, gets every cycle with where the service has the box then, in the camera's frame less
// as the robot finds it (ObjectPose − ObjectBelief); `touches` > 3 touches again between them.
struct SeenCycle {
  CycleOutput cycle;
  Eigen::Vector3d pose_minus_belief;
};
bool TouchTheBoxThrice(PredictionService& service, scene::PoseEstimate* belief, scene::PoseEstimate* pose,
                       scene::PoseEstimate* sent, double swing = 0, std::vector<SeenCycle>* seen = nullptr, int touches = 3) {
  const std::vector<std::string> names{"joint2", "joint4", "joint6", "joint7"};
  const std::vector<double> q{0.75, 1.45, 0.4, 0.6};
  EXPECT_FALSE(service.OnJointState(Timestamp(1'000'000), names, q));
  const scene::KinematicsData& d = service.mirror().kinematics();
  generators::HandModel hand(service.mirror().robot(), 0.005);
  const Eigen::Isometry3d X_WS = hand.SensorPose(d);
  const Eigen::Vector3d g = X_WS.linear().transpose() * (hand.total_mass() * Eigen::Vector3d(0, 0, -9.81));
  const int tip = *service.mirror().model().FindLink("finger1_distal");
  // The box, believed (σ = 2 cm) to sit against the outside of finger 1's distal phalanx.
  const int box = *service.mirror().FindObject("box");
  scene::PoseEstimate e;
  e.X_WO = d.X_WL[tip];
  e.X_WO.translation() = d.X_WL[tip] * Eigen::Vector3d(0.009 + 0.04, 0, -0.07);
  e.covariance.diagonal() << 4e-4, 4e-4, 4e-4, 1.2e-3, 1.2e-3, 1.2e-3;
  EXPECT_FALSE(service.OnObjectPose("box", e));
  service.Tare();
  std::int64_t t = 1'000'000;
  for (int i = 0; i < 5; ++i) {  // free of contact: the first reading is the tare
    generators::WrenchReading r;
    r.stamp = Timestamp(t += 1'000'000);
    r.force_S = g;
    r.torque_S = hand.CenterOfMassInSensor(d).cross(g);
    EXPECT_FALSE(service.OnWrench(r));
  }
  service.TakeCycles();
  bool refined = false;
  const std::vector<double> places{0.012, 0.03, 0.048, 0.021, 0.039};  // the first three 18 mm apart
  for (int touch = 0; touch < touches; ++touch) {
    const double z = places.at(static_cast<std::size_t>(touch));
    const Eigen::Vector3d p_W = d.X_WL[tip] * Eigen::Vector3d(0.009, 0, z);
    const Eigen::Vector3d f_S = X_WS.linear().transpose() * (d.X_WL[tip].linear() * Eigen::Vector3d(-4, 0, 0));
    for (int i = 0; i < 50; ++i) {
      if (swing > 0 && (i == 10 || i == 20)) {
        std::vector<double> moved = q;
        if (i == 10) moved[0] += swing;
        EXPECT_FALSE(service.OnJointState(Timestamp(t + 500'000), names, moved));
      }
      generators::WrenchReading r;
      r.stamp = Timestamp(t += 1'000'000);
      r.force_S = g + (i < 20 ? f_S : Eigen::Vector3d::Zero());
      r.torque_S = hand.CenterOfMassInSensor(d).cross(g) +
                   (i < 20 ? Eigen::Vector3d((X_WS.inverse() * p_W).cross(f_S)) : Eigen::Vector3d::Zero());
      EXPECT_FALSE(service.OnWrench(r));
      for (const auto& c : service.TakeCycles()) {
        for (const auto& [object, estimate] : c.refined) refined |= object.value() == box;
        if (seen != nullptr)
          seen->push_back({c, service.ObjectPose(scene::ObjectIndex(box)).X_WO.translation() -
                                  service.ObjectBelief(scene::ObjectIndex(box)).X_WO.translation()});
      }
    }
  }
  *belief = service.ObjectBelief(scene::ObjectIndex(box));
  *pose = service.ObjectPose(scene::ObjectIndex(box));
  *sent = service.mirror().Snapshot().objects[box];  // a copy: the snapshot is a temporary
  return refined;
}

double PositionTrace(const scene::PoseEstimate& e) { return e.covariance.topLeftCorner<3, 3>().trace(); }

// Touches of a mirror object at three distinct places refine its pose in the mirror.
TEST(PredictionServiceTest, TouchesRefineTheObjectPose) {
  PredictionService service(LoadServiceSetup(ServiceYaml("simulator: mean_pose\n")));
  scene::PoseEstimate now, pose, sent;
  EXPECT_TRUE(TouchTheBoxThrice(service, &now, &pose, &sent));
  // The belief the simulator predicts from is less uncertain; the mirror's estimate stays
  // what perception sent (the touches are counted once, in the belief).
  EXPECT_LT(PositionTrace(now), 12e-4);
  EXPECT_GE(PositionTrace(sent), 12e-4);
}

// A place must be where the robot was: a felt contact that moved with the hand through its
// touch (joint2 turned by 0.05 rad, the fingertip about 4 cm) averages to a point off the
// robot, and refining from the robot's surface moved onto that point would bend the pose; such
// places are left out, so nothing refines the box.
TEST(PredictionServiceTest, APlaceTheHandMovedThroughIsNotATouch) {
  PredictionService still(LoadServiceSetup(ServiceYaml("simulator: mean_pose\n"))),
      moving(LoadServiceSetup(ServiceYaml("simulator: mean_pose\n")));
  scene::PoseEstimate now, pose, sent;
  EXPECT_TRUE(TouchTheBoxThrice(still, &now, &pose, &sent));
  EXPECT_FALSE(TouchTheBoxThrice(moving, &now, &pose, &sent, 0.05));
  EXPECT_GE(PositionTrace(now), 12e-4) << "the box's belief was refined from a place off the robot";
}

// contacts_in_camera_frame: a contact on the touched box is moved by the kinematic error its
// touches estimated, at its link and configuration — here the touches' own, so by exactly what
// separates the box in the camera's frame from the box as the robot finds it — and nothing
// else changes: the same contacts, ids and points on the link, the same refinement.
TEST(PredictionServiceTest, ContactsInTheCameraFrameAreMovedByTheTouchesKinematicError) {
  PredictionService kinematic(LoadServiceSetup(ServiceYaml("simulator: mean_pose\n"))),
      camera(LoadServiceSetup(ServiceYaml("simulator: mean_pose\ncontacts_in_camera_frame: true\n")));
  ASSERT_GT(camera.mirror().robot().joint_origin_sigma, 0) << "the built-in robot models its joint origins";
  scene::PoseEstimate belief, pose, sent, belief_k, pose_k;
  std::vector<SeenCycle> seen_k, seen_c;
  ASSERT_TRUE(TouchTheBoxThrice(kinematic, &belief_k, &pose_k, &sent, 0, &seen_k, 5));
  ASSERT_TRUE(TouchTheBoxThrice(camera, &belief, &pose, &sent, 0, &seen_c, 5));
  EXPECT_TRUE(pose.X_WO.isApprox(pose_k.X_WO, 1e-12));
  ASSERT_EQ(seen_k.size(), seen_c.size());
  int moved = 0, same = 0;
  for (std::size_t i = 0; i < seen_k.size(); ++i) {
    const auto& k = seen_k[i].cycle.contacts;
    const auto& c = seen_c[i].cycle.contacts;
    ASSERT_EQ(k.size(), c.size()) << "cycle " << i;
    for (std::size_t j = 0; j < k.size(); ++j) {
      EXPECT_EQ(k[j].id, c[j].id);
      EXPECT_TRUE(k[j].p_L.isApprox(c[j].p_L, 1e-12));
      const Eigen::Vector3d offset = seen_c[i].pose_minus_belief;
      EXPECT_LT((c[j].contact.centroid_W - k[j].contact.centroid_W - offset).norm(), 1e-9) << "cycle " << i;
      EXPECT_LT((c[j].surface_W - k[j].surface_W - offset).norm(), 1e-9) << "cycle " << i;
      (offset.norm() > 1e-6 ? moved : same) += 1;  // the box touched where the prior has it: µm apart
    }
  }
  EXPECT_GT(moved, 0) << "no contact on the box after it was refined";
  EXPECT_GT(same, 0) << "no contact before the box was refined";
}

// The built-in robot with its joint origins uncertain (joint_origin_sigma, no common offset)
// against the same robot taken as exact: each touch's patch gets its chain's offsets, so the
// touches constrain the box less, and where the robot finds it (ObjectBelief) is no longer
// where the camera's frame has it (ObjectPose) — as with exact origins it is.
TEST(PredictionServiceTest, UncertainJointOriginsMakeEachTouchsOffsetTheRobots) {
  std::ifstream in(kSource + "/config/robots/builtin.yaml");
  std::string robot((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* urdf : {"file: builtin/arm.urdf", "file: builtin/hand.urdf"}) {
    const std::size_t at = robot.find(urdf);
    ASSERT_NE(at, std::string::npos) << urdf;
    robot.replace(at, 6, "file: " + kSource + "/config/robots/");
  }
  const auto with = [&](const std::string& hand_eye, const std::string& joint_origin) {
    std::string text = robot;
    for (const auto& [key, value] : {std::pair{std::string("hand_eye_sigma: "), hand_eye}, {std::string("joint_origin_sigma: "), joint_origin}}) {
      const std::size_t at = text.find(key);  // the value up to the line's end
      EXPECT_NE(at, std::string::npos) << key;
      if (at != std::string::npos) text.replace(at + key.size(), text.find('\n', at) - at - key.size(), value);
    }
    return ServiceYaml("simulator: mean_pose\n", test::WriteTempFile("robot_" + joint_origin + ".yaml", text));
  };
  PredictionService exact(LoadServiceSetup(with("0", "0"))), uncertain(LoadServiceSetup(with("0", "0.00115")));
  scene::PoseEstimate belief_exact, pose_exact, belief, pose, sent;
  ASSERT_TRUE(TouchTheBoxThrice(exact, &belief_exact, &pose_exact, &sent));
  ASSERT_TRUE(TouchTheBoxThrice(uncertain, &belief, &pose, &sent));
  EXPECT_TRUE(belief_exact.X_WO.isApprox(pose_exact.X_WO, 1e-12));
  EXPECT_GT((belief.X_WO.translation() - pose.X_WO.translation()).norm(), 1e-5);
  EXPECT_GT(PositionTrace(pose), PositionTrace(pose_exact));
  EXPECT_LT(PositionTrace(pose), PositionTrace(sent));
}

}  // namespace
}  // namespace contactfusion::predictor
