#include "contactfusion/prediction/contact_attribution.hpp"

#include <gtest/gtest.h>

#include "predictor/prediction/builtin_mirror_fixture.hpp"

namespace contactfusion::predictor {
namespace {

using ContactAttributionTest = BuiltinMirrorTest;

TEST_F(ContactAttributionTest, LinkPointNormalObjectAndStableIds) {
  PlaceCylinder(tip_ - Eigen::Vector3d(0, 0, 0.003));
  ContactAttributor attributor(&mirror_);
  std::vector<AttributedContact> out;
  std::vector<ContactEvent> events;
  attributor.Attribute(Timestamp(10), {At(tip_)}, mirror_.kinematics(), &out, &events);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].link, scene::LinkIndex(tip_link_));
  EXPECT_LT((out[0].p_L - Eigen::Vector3d(0, 0, 0.056)).norm(), 1e-9);
  const Eigen::Vector3d tip_axis = mirror_.kinematics().X_WL[tip_link_].linear().col(2);
  EXPECT_GT(out[0].n_W.dot(tip_axis), 0.7);  // the tip face points along the phalanx
  EXPECT_EQ(out[0].object, scene::ObjectIndex(cylinder_));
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
  EXPECT_FALSE(out[0].object);  // nothing near the palm's side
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
  const AttributedContact& near = out[0].link.has_value() ? out[0] : out[1];
  const AttributedContact& far = out[0].link.has_value() ? out[1] : out[0];
  EXPECT_EQ(near.link, scene::LinkIndex(tip_link_));
  EXPECT_NEAR(spheres.SignedDistance(near.surface_W), 0.0, 5e-4) << "on the robot's surface";
  const Eigen::Vector3d moved = off - near.surface_W;
  EXPECT_NEAR(moved.norm(), spheres.SignedDistance(off), 1e-9);
  EXPECT_GT(moved.normalized().dot(near.n_W), 0.999) << "along the normal";
  EXPECT_FALSE(far.link);
  EXPECT_EQ(far.surface_W, far.contact.centroid_W);
}

// The touch model of refinement: the robot's surface around a place, passing through it. At a
// place 4 mm off the fingertip (the robot has since moved away) the patch is the fingertip's
// surface moved out by those 4 mm: every point on the moved surface, within the radius, the
// place among them; where no robot surface is near there is no patch.
TEST_F(ContactAttributionTest, SurfacePatchIsTheRobotsSurfaceAroundThePlaceThroughIt) {
  ContactAttributor attributor(&mirror_);
  std::vector<AttributedContact> out;
  std::vector<ContactEvent> events;
  attributor.Attribute(Timestamp(10), {At(tip_)}, mirror_.kinematics(), &out, &events);
  ASSERT_EQ(out.size(), 1u);
  scene::SphereModel spheres(mirror_.model());
  spheres.Update(mirror_.kinematics());
  const Eigen::Vector3d shift = 0.004 * out[0].n_W;
  const Eigen::Vector3d place = out[0].surface_W + shift;
  std::vector<Eigen::Vector3d> patch;
  attributor.SurfacePatch(place, 0.03, 0.003, &patch);
  ASSERT_GT(patch.size(), 100u) << "a 3 cm disc at 3 mm spacing has about 300 points";
  EXPECT_LE(patch.size(), 320u);
  double nearest = 1.0;
  for (const Eigen::Vector3d& q : patch) {
    nearest = std::min(nearest, (q - place).norm());
    EXPECT_LT((q - place).norm(), 0.045) << "a point far beyond the radius";
    EXPECT_NEAR(spheres.SignedDistance(q - shift), 0.0, 1e-3) << "a point off the robot's (moved) surface";
  }
  EXPECT_LT(nearest, 1e-3) << "the patch passes through the place";
  attributor.SurfacePatch(tip_ + Eigen::Vector3d(0, 0, 0.5), 0.03, 0.003, &patch);
  EXPECT_TRUE(patch.empty()) << "no robot surface within reach";
}

}  // namespace
}  // namespace contactfusion::predictor
