#include "contactfusion/prediction/surprise_detector.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace contactfusion::predictor
