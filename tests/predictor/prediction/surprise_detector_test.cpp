#include "contactfusion/prediction/surprise_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "predictor/prediction/builtin_mirror_fixture.hpp"

namespace contactfusion::predictor {
namespace {

using SurpriseDetectorTest = BuiltinMirrorTest;

TEST_F(SurpriseDetectorTest, UnexpectedMissingAndNormal) {
  generators::SimulatorSupportConfig config;
  config.mode = generators::SimulatorSupportConfig::Mode::kMeanPose;
  generators::SimulatorSupportGenerator predictor(&mirror_, config, fusion::VoxelGrid(0.005));
  ContactAttributor attributor(&mirror_);
  SurpriseDetector detector;
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(mirror_.model().num_positions());
  std::vector<AttributedContact> sensed;
  std::vector<ContactEvent> made;
  std::vector<SurpriseEvent> events;
  fusion::HypothesisBatch support;
  std::vector<generators::SimulatorSupportGenerator::Penetration> penetrations;
  auto run = [&](const std::vector<fusion::Contact>& contacts) {
    attributor.Attribute(Timestamp(20), contacts, mirror_.kinematics(), &sensed, &made);
    predictor.Predict(Timestamp(20), mirror_.kinematics(), still, &support);
    predictor.Penetrations(mirror_.kinematics(), detector.margin(), &penetrations);
    detector.Detect(Timestamp(20), sensed, support, penetrations, &events);
  };
  // Normal: the cylinder where the fingertip senses it.
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.003));
  run({At(tip_)});
  EXPECT_TRUE(events.empty());
  // An obstacle absent from the mirror: sensed, not predicted.
  PlaceCylinder(tip_ + Eigen::Vector3d(0.5, 0.5, -0.3));
  run({At(tip_)});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kUnexpected);
  EXPECT_EQ(events[0].link, scene::LinkIndex(tip_link_));
  // An object gone from the world but still in the mirror: the hand is 2 cm inside it and
  // nothing is sensed.
  PlaceCylinder(tip_ + Eigen::Vector3d(0, 0, 0.02));
  run({});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kMissing);
  EXPECT_EQ(events[0].object, scene::ObjectIndex(cylinder_));
  EXPECT_GT(events[0].magnitude, detector.margin());
}

// Each rule scales with the belief's own σ: a disagreement within 3σ of what the mirror claims
// is no surprise; an object the camera found absent is missing at the bare margin.
TEST(SurpriseRulesTest, TheRulesWidenWithTheBeliefsSigmaAndAnAbsentObjectIsMissingAtTheMargin) {
  const SurpriseDetector detector;  // radius 3 cm, margin 5 mm
  std::vector<SurpriseEvent> events;
  fusion::HypothesisBatch support;
  fusion::Hypothesis h;
  h.p_W = Eigen::Vector3d(0, 0, 0);
  support.hypotheses.push_back(h);
  AttributedContact sensed;
  sensed.contact.centroid_W = Eigen::Vector3d(0.045, 0, 0);  // 4.5 cm from the predicted Support
  // Unexpected at σ = 0 (beyond 3 cm), not when the beliefs are uncertain by 1 cm (3 + 3 cm).
  detector.Detect(Timestamp(1), {sensed}, support, {}, {{0.0, 0.0}, {false, false}, {false, false}}, &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kUnexpected);
  detector.Detect(Timestamp(1), {sensed}, support, {}, {{0.0, 0.01}, {false, false}, {false, false}}, &events);
  EXPECT_TRUE(events.empty());

  // The hand 2 cm inside object 1, nothing sensed.
  std::vector<generators::SimulatorSupportGenerator::Penetration> inside{
      {Eigen::Vector3d(1, 0, 0), scene::LinkIndex(3), scene::ObjectIndex(1), 0.02}};
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.0}, {false, false}, {false, false}}, &events);  // 2 cm > 5 mm
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kMissing);
  EXPECT_EQ(events[0].object, scene::ObjectIndex(1));
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.01}, {false, false}, {false, false}}, &events);  // 2 cm < 5 mm + 3 cm
  EXPECT_TRUE(events.empty());
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.01}, {false, true}, {false, false}}, &events);  // absent: the margin alone
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kMissing);
  // A contact sensed within 3 cm + 3σ of the point explains it.
  AttributedContact near;
  near.contact.centroid_W = Eigen::Vector3d(1.05, 0, 0);
  detector.Detect(Timestamp(1), {near}, {}, inside, {{0.0, 0.01}, {false, true}, {false, false}}, &events);  // 5 cm > 3 cm + 0 (absent)
  EXPECT_EQ(std::count_if(events.begin(), events.end(), [](const SurpriseEvent& e) { return e.kind == SurpriseEvent::Kind::kMissing; }), 1);
  // Shallower than the margin: nothing, whatever else.
  inside[0].depth = 0.004;
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.0}, {false, true}, {false, false}}, &events);
  EXPECT_TRUE(events.empty());
}

// An object the camera found absent and never found since its estimate came is missing as
// soon as the robot is inside it: the volume the hand enters is the one the camera saw
// through, so no present object there is still to be felt. Found once, the margin holds.
TEST(SurpriseRulesTest, AnObjectNeverFoundWhereTheCameraSawThroughIsMissingAtAnyDepth) {
  const SurpriseDetector detector;  // radius 3 cm, margin 5 mm
  std::vector<SurpriseEvent> events;
  std::vector<generators::SimulatorSupportGenerator::Penetration> inside{
      {Eigen::Vector3d(1, 0, 0), scene::LinkIndex(3), scene::ObjectIndex(1), 0.0005}};  // 0.5 mm deep
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.02}, {false, true}, {false, true}}, &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kMissing);
  EXPECT_EQ(events[0].object, scene::ObjectIndex(1));
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.02}, {false, true}, {false, false}}, &events);
  EXPECT_TRUE(events.empty());  // absent, but found since: 0.5 mm < the 5 mm margin
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.02}, {false, false}, {false, false}}, &events);
  EXPECT_TRUE(events.empty());
  // A contact within 3 cm of the point still explains it.
  AttributedContact near;
  near.contact.centroid_W = Eigen::Vector3d(1.02, 0, 0);
  detector.Detect(Timestamp(1), {near}, {}, inside, {{0.0, 0.02}, {false, true}, {false, true}}, &events);
  EXPECT_TRUE(std::none_of(events.begin(), events.end(), [](const SurpriseEvent& e) { return e.kind == SurpriseEvent::Kind::kMissing; }));
  // Not inside at all: nothing.
  inside[0].depth = 0.0;
  detector.Detect(Timestamp(1), {}, {}, inside, {{0.0, 0.02}, {false, true}, {false, true}}, &events);
  EXPECT_TRUE(events.empty());
}

}  // namespace
}  // namespace contactfusion::predictor
