#include "contactfusion/predictor/contact_attribution.hpp"

#include <gtest/gtest.h>

#include "contactfusion/predictor/robot_config_yaml.hpp"
#include "contactfusion/predictor/scene_config_yaml.hpp"

namespace contactfusion::predictor {
namespace {

const std::string kSource = CONTACTFUSION_SOURCE_DIR;

class ContactAttributionTest : public ::testing::Test {
 protected:
  ContactAttributionTest()
      : mirror_(LoadRobot(kSource + "/config/robots/builtin.yaml"), LoadObjects(kSource + "/config/scenes/builtin_objects.yaml")) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(mirror_.model().num_positions());
    scene::SetJointPositions(mirror_.model(), {"joint2", "joint4", "joint6"}, {0.75, 1.45, 0.4}, &q);
    mirror_.SetConfiguration(q, Timestamp(1));
    cylinder_ = *mirror_.FindObject("cylinder");
    tip_link_ = *mirror_.model().FindLink("finger1_distal");
    tip_ = mirror_.kinematics().X_WL[tip_link_] * Eigen::Vector3d(0, 0, 0.056);
  }
  // The cylinder's top centre at `top` (r = 4 cm, 18 cm tall), with a 2 cm position σ.
  void PlaceCylinder(const Eigen::Vector3d& top) {
    scene::PoseEstimate e;
    e.X_WO.translation() = top - Eigen::Vector3d(0, 0, 0.18);
    e.covariance.diagonal().head<3>().setConstant(4e-4);
    ASSERT_FALSE(mirror_.SetObjectEstimate(cylinder_, e));
  }
  static fusion::Contact At(const Eigen::Vector3d& p) {
    fusion::Contact c;
    c.centroid_W = p;
    c.total_likelihood = 1.0;
    c.peak_likelihood = 0.8;
    c.voxel_count = 3;
    return c;
  }
  scene::SceneMirror mirror_;
  int cylinder_ = -1, tip_link_ = -1;
  Eigen::Vector3d tip_;
};

TEST_F(ContactAttributionTest, LinkPointNormalObjectAndStableIds) {
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.003));
  ContactAttributor attributor(&mirror_);
  std::vector<AttributedContact> out;
  std::vector<ContactEvent> events;
  attributor.Attribute(Timestamp(10), {At(tip_)}, mirror_.kinematics(), &out, &events);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].link, tip_link_);
  EXPECT_LT((out[0].p_L - Eigen::Vector3d(0, 0, 0.056)).norm(), 1e-9);
  const Eigen::Vector3d tip_axis = mirror_.kinematics().X_WL[tip_link_].linear().col(2);
  EXPECT_GT(out[0].n_W.dot(tip_axis), 0.7);  // the tip face points along the phalanx
  EXPECT_EQ(out[0].object, cylinder_);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, ContactEvent::Kind::kMade);
  const auto id = out[0].id;
  // Next cycle: the same contact 3 mm further — the same id, no event.
  attributor.Attribute(Timestamp(11), {At(tip_ + Eigen::Vector3d(0.003, 0, 0))}, mirror_.kinematics(), &out, &events);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, id);
  EXPECT_TRUE(events.empty());
  // It breaks, and a new contact on the palm is made.
  const Eigen::Vector3d palm = mirror_.kinematics().X_WL[*mirror_.model().FindLink("palm")] * Eigen::Vector3d(0.045, 0, 0.03);
  attributor.Attribute(Timestamp(12), {At(palm)}, mirror_.kinematics(), &out, &events);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, ContactEvent::Kind::kMade);
  EXPECT_NE(events[0].id, id);
  EXPECT_EQ(events[1].kind, ContactEvent::Kind::kBroken);
  EXPECT_EQ(events[1].id, id);
  EXPECT_EQ(out[0].object, -1);  // nothing near the palm's side
}

// A contact condensed 6 mm off the fingertip: its surface point is on the robot's surface,
// reached from the centroid along the normal; a contact far from every link keeps its centroid.
TEST_F(ContactAttributionTest, SurfacePointIsTheCentroidMovedOntoTheRobot) {
  const Eigen::Vector3d tip_axis = mirror_.kinematics().X_WL[tip_link_].linear().col(2);
  const Eigen::Vector3d off = tip_ + 0.006 * tip_axis;
  ContactAttributor attributor(&mirror_);
  std::vector<AttributedContact> out;
  std::vector<ContactEvent> events;
  attributor.Attribute(Timestamp(10), {At(off), At(tip_ + Eigen::Vector3d(0, 0, 0.5))}, mirror_.kinematics(), &out, &events);
  ASSERT_EQ(out.size(), 2u);
  scene::SphereModel spheres(mirror_.model());
  spheres.Update(mirror_.kinematics());
  const AttributedContact& near = out[0].link >= 0 ? out[0] : out[1];
  const AttributedContact& far = out[0].link >= 0 ? out[1] : out[0];
  EXPECT_EQ(near.link, tip_link_);
  EXPECT_NEAR(spheres.SignedDistance(near.surface_W), 0.0, 5e-4) << "on the robot's surface";
  const Eigen::Vector3d moved = off - near.surface_W;
  EXPECT_NEAR(moved.norm(), spheres.SignedDistance(off), 1e-9);
  EXPECT_GT(moved.normalized().dot(near.n_W), 0.999) << "along the normal";
  EXPECT_EQ(far.link, -1);
  EXPECT_EQ(far.surface_W, far.contact.centroid_W);
}

TEST_F(ContactAttributionTest, SurpriseUnexpectedMissingAndNormal) {
  SimulationPredictorConfig config;
  config.mode = SimulationPredictorConfig::Mode::kMeanPose;
  SimulationPredictor predictor(&mirror_, config, fusion::VoxelGrid(0.005));
  ContactAttributor attributor(&mirror_);
  SurpriseDetector detector;
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(mirror_.model().num_positions());
  std::vector<AttributedContact> sensed;
  std::vector<ContactEvent> made;
  std::vector<SurpriseEvent> events;
  fusion::HypothesisBatch support;
  std::vector<SimulationPredictor::Penetration> penetrations;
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
  EXPECT_EQ(events[0].link, tip_link_);
  // An object gone from the world but still in the mirror: the hand is 2 cm inside it and
  // nothing is sensed.
  PlaceCylinder(tip_ + Eigen::Vector3d(0, 0, 0.02));
  run({});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kMissing);
  EXPECT_EQ(events[0].object, cylinder_);
  EXPECT_GT(events[0].magnitude, detector.margin());
}

}  // namespace
}  // namespace contactfusion::predictor
