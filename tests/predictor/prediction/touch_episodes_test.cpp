#include "contactfusion/prediction/touch_episodes.hpp"

#include <gtest/gtest.h>

namespace contactfusion::predictor {
namespace {

const fusion::SourceId kFt(1), kRange(3);

AttributedContact Contact(std::uint64_t id, int object, const Eigen::Vector3d& p, double total,
                          std::vector<fusion::SourceId> sources) {
  AttributedContact a;
  a.id = id;
  if (object >= 0) a.object = scene::ObjectIndex(object);
  a.contact.centroid_W = p + Eigen::Vector3d(0, 0, 0.004);  // 4 mm off the robot's surface
  a.surface_W = p;
  a.contact.total_likelihood = total;
  a.contact.sources = std::move(sources);
  return a;
}

// Two fingers on one object for the whole touch: two places, each the mean of its own
// contact's surface points — not the midpoint, even when which one is strongest alternates.
TEST(TouchEpisodesTest, TwoFeltContactsAreTwoPlacesEachItsOwnMean) {
  TouchEpisodes episodes({kFt});
  for (int i = 0; i < 10; ++i) {
    const double wobble = (i % 2 ? 1 : -1) * 0.002;
    const bool first_strongest = i % 2 == 0;
    EXPECT_FALSE(episodes.Observe({Contact(7, 0, Eigen::Vector3d(0.5 + wobble, 0, 1), first_strongest ? 2.0 : 1.5, {kFt}),
                                   Contact(9, 0, Eigen::Vector3d(0.5, 0.08, 1), first_strongest ? 1.5 : 2.0, {kFt, kRange})}));
  }
  EXPECT_TRUE(episodes.places().empty()) << "a touch counts once it is over";
  EXPECT_TRUE(episodes.Observe({}));
  ASSERT_EQ(episodes.places().count(0), 1u);
  const auto& places = episodes.places().at(0);
  ASSERT_EQ(places.size(), 2u);
  EXPECT_TRUE(places[0].isApprox(Eigen::Vector3d(0.5, 0, 1), 1e-12));
  EXPECT_TRUE(places[1].isApprox(Eigen::Vector3d(0.5, 0.08, 1), 1e-12));
}

// What is not a place: range-only contacts, contacts on no object, weak felt contacts (under
// half the strongest), contacts present in under half the cycles, and a place within 1 cm
// of one already known.
TEST(TouchEpisodesTest, OnlyFeltStrongLastingContactsOnAnObjectArePlaces) {
  TouchEpisodes episodes({kFt});
  for (int i = 0; i < 10; ++i) {
    std::vector<AttributedContact> cycle{Contact(1, 0, Eigen::Vector3d(0, 0, 0), 2.0, {kFt}),
                                         Contact(2, 0, Eigen::Vector3d(0.1, 0, 0), 5.0, {kRange}),   // seen, not felt
                                         Contact(3, -1, Eigen::Vector3d(0.2, 0, 0), 2.0, {kFt}),     // on no object
                                         Contact(4, 1, Eigen::Vector3d(0.3, 0, 0), 0.9, {kFt})};     // < 0.5 × 2.0
    if (i < 4) cycle.push_back(Contact(5, 1, Eigen::Vector3d(0.4, 0, 0), 2.0, {kFt}));          // 4 of 10 cycles
    episodes.Observe(cycle);
  }
  EXPECT_TRUE(episodes.Observe({Contact(2, 0, Eigen::Vector3d(0.1, 0, 0), 5.0, {kRange})})) << "no felt contact: over";
  ASSERT_EQ(episodes.places().size(), 1u);
  ASSERT_EQ(episodes.places().at(0).size(), 1u);
  EXPECT_EQ(episodes.places().at(0)[0], Eigen::Vector3d(0, 0, 0));
  // The same place again (5 mm away) adds nothing; 2 cm away it is a new place.
  episodes.Observe({Contact(11, 0, Eigen::Vector3d(0.005, 0, 0), 1.0, {kFt})});
  EXPECT_FALSE(episodes.Observe({}));
  episodes.Observe({Contact(12, 0, Eigen::Vector3d(0.02, 0, 0), 1.0, {kFt})});
  EXPECT_TRUE(episodes.Observe({}));
  EXPECT_EQ(episodes.places().at(0).size(), 2u);
  EXPECT_FALSE(episodes.Observe({})) << "no episode going on";
}

// A vetting callback drops the places it rejects (the service rejects those its depth-informed
// estimate puts far from the object's surface); the others are kept as usual.
TEST(TouchEpisodesTest, RejectedPlacesAreDropped) {
  TouchEpisodes episodes({kFt});
  std::vector<std::pair<int, Eigen::Vector3d>> asked;
  auto accept = [&](int object, const Eigen::Vector3d& place) {
    asked.emplace_back(object, place);
    return place.y() < 0.05;  // "the object's surface is near y = 0"
  };
  for (int i = 0; i < 4; ++i)
    episodes.Observe({Contact(1, 0, Eigen::Vector3d(0.5, 0, 1), 1.0, {kFt}), Contact(2, 0, Eigen::Vector3d(0.5, 0.08, 1), 1.0, {kFt})},
                     0.01, accept);
  EXPECT_TRUE(episodes.Observe({}, 0.01, accept));
  ASSERT_EQ(asked.size(), 2u) << "each new place is asked about once, when the touch is over";
  EXPECT_EQ(asked[0].first, 0);
  ASSERT_EQ(episodes.places().at(0).size(), 1u);
  EXPECT_TRUE(episodes.places().at(0)[0].isApprox(Eigen::Vector3d(0.5, 0, 1), 1e-12));
}

}  // namespace
}  // namespace contactfusion::predictor
