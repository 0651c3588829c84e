// The grasp primitive's rules (predictor/grasp/README.md "Rules"), on scripted contacts.
#include "contactfusion/grasp/grasp_controller.hpp"

#include <gtest/gtest.h>

#include "contactfusion/common/error.hpp"

namespace contactfusion::grasp {
namespace {

constexpr double kDt = 0.001;

GraspControllerConfig Config() {
  GraspControllerConfig c;
  c.fingers = {{"f1", "f1_distal", 0.5, 1.0}, {"f3", "", 0.5, 2.0}};
  return c;
}

GraspTarget Target() {
  GraspTarget t;
  t.centre_W = Eigen::Vector3d(0.6, 0.0, 0.85);
  t.radius = 0.03;
  t.approach_W = Eigen::Vector3d::UnitX();
  return t;
}

// A contact at p_W on the hand: reported on a link, on the hand's surface.
predictor::AttributedContact OnHand(const Eigen::Vector3d& p_W, double confidence = 0.9) {
  predictor::AttributedContact c;
  c.contact.centroid_W = p_W;
  c.surface_W = p_W;
  c.link = scene::LinkIndex(3);
  c.confidence = confidence;
  return c;
}

// The controller stepped with the palm exactly where it is commanded (a perfect arm).
struct Primitive {
  GraspController controller;
  double t{0};
  std::vector<double> fingers{-1.0, -1.0};
  Primitive(const GraspControllerConfig& c, bool contacts) : controller(c, Target(), contacts) {}
  const GraspCommand& Step(const std::vector<predictor::AttributedContact>& contacts = {}) {
    t += kDt;
    const Eigen::Isometry3d X = controller.grasp_point_W().allFinite() ? Palm() : Eigen::Isometry3d::Identity();
    return controller.Step(t, X, fingers, contacts);
  }
  Eigen::Isometry3d Palm() const {
    Eigen::Isometry3d X = controller.Start().X_WP;  // the orientation never changes
    X.translation() = controller.grasp_point_W() - X.linear() * Config().grasp_point;
    return X;
  }
  // The grasp point in the palm frame of a world point, for building contacts.
  Eigen::Vector3d InHand(const Eigen::Vector3d& p_P) const { return Palm() * (Config().grasp_point + p_P); }
};

TEST(GraspControllerTest, StartsBeforeTheBelievedFrontWithThePalmAlongTheApproachAndTheFingersOpen) {
  const GraspControllerConfig c = Config();
  GraspController g(c, Target(), true);
  const GraspCommand& start = g.Start();
  EXPECT_TRUE(start.X_WP.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));  // palm z: the approach
  EXPECT_TRUE(start.X_WP.linear().col(0).isApprox(Eigen::Vector3d::UnitY()));  // fingers close along y (z × x)
  const Eigen::Vector3d front(0.6 - 0.03, 0, 0.85);
  EXPECT_TRUE((start.X_WP * c.grasp_point).isApprox(front - c.standoff * Eigen::Vector3d::UnitX(), 1e-12));
  for (double a : start.actuated) EXPECT_EQ(a, c.open);
  EXPECT_EQ(start.coupled[0], 0.0);  // coupled × max(0, open)
}

TEST(GraspControllerTest, OpenLoopIgnoresContactsAndClosesAtTheBelievedPose) {
  const GraspControllerConfig c = Config();
  Primitive run(c, false);
  const Eigen::Vector3d start = run.controller.grasp_point_W();
  const auto contact = OnHand(run.InHand(Eigen::Vector3d(0.05, 0, 0.01)));
  while (run.controller.phase() == GraspPhase::kApproach) run.Step({contact});
  EXPECT_TRUE(run.controller.acted().empty());
  EXPECT_EQ(run.controller.corrections(), 0);
  const double travelled = (run.controller.grasp_point_W() - start).norm();
  EXPECT_NEAR(travelled, c.standoff + c.grasp_depth, 1e-3);  // believed front + grasp_depth
  EXPECT_NEAR(run.t, travelled / c.speed, 0.01) << "at the approach speed";
}

TEST(GraspControllerTest, AFingerContactMovesTheHandTowardItByItsOffsetLessARadiusThenReapproaches) {
  const GraspControllerConfig c = Config();
  Primitive run(c, true);
  for (int i = 0; i < 500; ++i) run.Step();
  const Eigen::Vector3d at = run.controller.grasp_point_W();
  // On a finger (deeper than palm_depth), 7 cm to the +y side: the object's axis is 4 cm over.
  run.Step({OnHand(run.InHand(Eigen::Vector3d(0.07, 0, c.palm_depth + 0.03)))});
  ASSERT_EQ(run.controller.phase(), GraspPhase::kCorrect);
  ASSERT_EQ(run.controller.acted().size(), 1u);
  EXPECT_FALSE(run.controller.acted()[0].on_palm_side);
  EXPECT_NEAR(run.controller.acted()[0].shift, 0.07 - 0.03, 1e-9);
  while (run.controller.phase() == GraspPhase::kCorrect) run.Step();
  const Eigen::Vector3d moved = run.controller.grasp_point_W() - at;
  EXPECT_NEAR(moved.y(), 0.04, 1e-3) << "toward the contact's side";
  EXPECT_NEAR(moved.x(), -c.back_off, 1e-3) << "backed off";
  EXPECT_EQ(run.controller.phase(), GraspPhase::kApproach);
  EXPECT_EQ(run.controller.corrections(), 1);
  // The re-approach goes on along the approach from there.
  for (int i = 0; i < 100; ++i) run.Step();
  EXPECT_GT(run.controller.grasp_point_W().x(), at.x() - c.back_off + 0.001);
  EXPECT_NEAR(run.controller.grasp_point_W().y(), 0.04, 1e-3);
}

TEST(GraspControllerTest, APalmSideContactOrASmallCorrectionClosesTheHandWhereItIs) {
  const GraspControllerConfig c = Config();
  {
    Primitive run(c, true);
    for (int i = 0; i < 300; ++i) run.Step();
    run.Step({OnHand(run.InHand(Eigen::Vector3d(0.02, 0, 0.02)))});  // palm side, within palm_centred
    EXPECT_EQ(run.controller.phase(), GraspPhase::kClose);
    EXPECT_NEAR(run.controller.closing_since(), run.t, 1e-12);
    EXPECT_EQ(run.controller.corrections(), 0);
  }
  {
    Primitive run(c, true);
    for (int i = 0; i < 300; ++i) run.Step();
    run.Step({OnHand(run.InHand(Eigen::Vector3d(-0.04, 0, 0.02)))});  // at the palm side's edge
    EXPECT_EQ(run.controller.phase(), GraspPhase::kCorrect);
    ASSERT_EQ(run.controller.acted().size(), 1u);
    EXPECT_NEAR(run.controller.acted()[0].shift, -0.04, 1e-9) << "the object's axis is about where its front was felt";
  }
  {
    Primitive run(c, true);
    for (int i = 0; i < 300; ++i) run.Step();
    run.Step({OnHand(run.InHand(Eigen::Vector3d(-0.045, 0, 0.06)))});  // finger: a 1.5 cm correction
    EXPECT_EQ(run.controller.phase(), GraspPhase::kClose) << "within `centred`";
  }
}

TEST(GraspControllerTest, AContactNoLongerOnTheHandIsNotActedOn) {
  Primitive run(Config(), true);
  for (int i = 0; i < 300; ++i) run.Step();
  predictor::AttributedContact stale = OnHand(run.InHand(Eigen::Vector3d(0.07, 0, 0.06)));
  stale.surface_W += Eigen::Vector3d(0, 0, 0.02);  // the hand has left it
  predictor::AttributedContact off_robot = OnHand(run.InHand(Eigen::Vector3d(0.07, 0, 0.06)));
  off_robot.link.reset();
  run.Step({stale, off_robot});
  EXPECT_EQ(run.controller.phase(), GraspPhase::kApproach);
  EXPECT_TRUE(run.controller.acted().empty());
}

TEST(GraspControllerTest, AfterTheCorrectionsAreSpentTheNextContactCloses) {
  GraspControllerConfig c = Config();
  c.max_corrections = 1;
  Primitive run(c, true);
  for (int i = 0; i < 300; ++i) run.Step();
  run.Step({OnHand(run.InHand(Eigen::Vector3d(0.08, 0, 0.06)))});
  while (run.controller.phase() == GraspPhase::kCorrect) run.Step();
  run.Step({OnHand(run.InHand(Eigen::Vector3d(-0.08, 0, 0.06)))});
  EXPECT_EQ(run.controller.phase(), GraspPhase::kClose);
  EXPECT_EQ(run.controller.corrections(), 1);
}

TEST(GraspControllerTest, FingersCloseAtTheirSpeedUntilStoppedThenPressWithTheirSqueeze) {
  const GraspControllerConfig c = Config();
  Primitive run(c, false);
  while (run.controller.phase() == GraspPhase::kApproach) run.Step();
  // Free: the command rises at close_speed from open.
  run.fingers = {0.0, 0.0};
  for (int i = 0; i < 100; ++i) run.Step();
  const GraspCommand& free = run.Step();
  EXPECT_NEAR(free.actuated[0], c.open + c.close_speed * 0.101, 2e-3);
  // Stopped by the object at 0.2 rad: it presses with squeeze / stiffness beyond it.
  run.fingers = {0.2, 0.2};
  for (int i = 0; i < 2000; ++i) run.Step();
  const GraspCommand& held = run.Step();
  EXPECT_NEAR(held.actuated[0], 0.2 + 1.0 / c.finger_stiffness, 1e-9);
  EXPECT_NEAR(held.actuated[1], 0.2 + 2.0 / c.finger_stiffness, 1e-9);
  EXPECT_NEAR(held.coupled[0], c.fingers[0].coupling * held.actuated[0], 1e-12);
}

TEST(GraspControllerTest, LiftsByTheLiftAndMakesUpForTheArmSaggingUnderTheLoad) {
  const GraspControllerConfig c = Config();
  GraspController g(c, Target(), false);
  std::vector<double> fingers{0.2, 0.2};
  double t = 0;
  Eigen::Isometry3d X = g.Start().X_WP;
  // A perfect arm until the lift; then the measured palm hangs 1 cm under the command.
  double z_close = 0;
  while (g.phase() != GraspPhase::kDone && t < 30) {
    t += kDt;
    const bool loaded = g.phase() == GraspPhase::kLift || g.phase() == GraspPhase::kHold;
    Eigen::Isometry3d measured = X;
    if (loaded) measured.translation().z() -= 0.01;
    const GraspCommand& cmd = g.Step(t, measured, fingers, {});
    if (cmd.phase == GraspPhase::kClose) z_close = (cmd.X_WP * c.grasp_point).z();
    X = cmd.X_WP;
  }
  ASSERT_EQ(g.phase(), GraspPhase::kDone);
  const double measured_end = (X * c.grasp_point).z() - 0.01;
  EXPECT_NEAR(measured_end - z_close, c.lift, 2e-3) << "the measured hand ends lift above where it closed";
  EXPECT_NEAR(g.lift_since() - g.closing_since(), c.close_time, 2e-3);
}

TEST(GraspControllerTest, BadConfigurationsAreErrorsNamingTheKey) {
  auto expect = [](GraspControllerConfig c, const std::string& words) {
    try {
      ValidateGraspControllerConfig(c, "grasp.yaml: controller");
      ADD_FAILURE() << "accepted: " << words;
    } catch (const LoadError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  GraspControllerConfig c = Config();
  c.speed = 0;
  expect(c, "controller.speed");
  c = Config();
  c.fingers.clear();
  expect(c, "controller.fingers");
  c = Config();
  c.fingers[1].squeeze = std::nan("");
  expect(c, "controller.fingers[1]");
  c = Config();
  c.open = 2.5;
  expect(c, "open < closed");
  GraspTarget t = Target();
  t.approach_W = Eigen::Vector3d::UnitZ();
  EXPECT_THROW(GraspController(Config(), t, true), LoadError);
}

}  // namespace
}  // namespace contactfusion::grasp
