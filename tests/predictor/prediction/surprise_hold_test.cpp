#include "contactfusion/prediction/surprise_hold.hpp"

#include <gtest/gtest.h>

namespace contactfusion::predictor {
namespace {

SurpriseEvent Event(SurpriseEvent::Kind kind, std::optional<scene::ObjectIndex> object = std::nullopt) {
  return {kind, Eigen::Vector3d::Zero(), std::nullopt, object, Timestamp(0), 1.0};
}

Timestamp Ms(int ms) { return TimestampFromSeconds(ms * 1e-3); }

const SurpriseEvent kUnexpected = Event(SurpriseEvent::Kind::kUnexpected);

// An unexpected contact held cycle after cycle is a surprise from `hold` after its first
// cycle on, and stays one; a run broken by one cycle without it starts again.
TEST(SurpriseHoldTest, AnUnexpectedContactIsASurpriseOnceItHeldEveryCycleForTheHold) {
  SurpriseHold hold(0.010);
  std::vector<SurpriseEvent> events;
  for (int t = 0; t <= 12; ++t) {
    events = {kUnexpected, kUnexpected};
    hold.Filter(Ms(100 + t), &events);
    EXPECT_EQ(events.size(), t >= 10 ? 2u : 0u) << "at " << t << " ms of the run";
  }
  events.clear();
  hold.Filter(Ms(113), &events);  // one cycle without it
  for (int t = 14; t <= 23; ++t) {
    events = {kUnexpected};
    hold.Filter(Ms(100 + t), &events);
    EXPECT_TRUE(events.empty()) << "at " << t - 14 << " ms of the new run";
  }
  events = {kUnexpected};
  hold.Filter(Ms(124), &events);
  EXPECT_EQ(events.size(), 1u);
}

// Flicker — 5 ms on, 2 off, as the fusion's misplaced contacts do — never gets through.
TEST(SurpriseHoldTest, FlickerShorterThanTheHoldIsNeverASurprise) {
  SurpriseHold hold(0.010);
  std::vector<SurpriseEvent> events;
  int raised = 0;
  for (int t = 0; t < 200; ++t) {
    events.clear();
    if (t % 7 < 5) events.push_back(kUnexpected);
    hold.Filter(Ms(t), &events);
    raised += static_cast<int>(events.size());
  }
  EXPECT_EQ(raised, 0);
}

// A missing contact is a surprise at once, whatever the unexpected run; it neither starts
// nor keeps one.
TEST(SurpriseHoldTest, AMissingContactPassesAtOnce) {
  SurpriseHold hold(0.010);
  const SurpriseEvent missing = Event(SurpriseEvent::Kind::kMissing, scene::ObjectIndex(2));
  std::vector<SurpriseEvent> events{missing, kUnexpected};
  hold.Filter(Ms(0), &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SurpriseEvent::Kind::kMissing);
  for (int t = 1; t <= 10; ++t) {
    events = {missing};  // the unexpected run ends at the first cycle without one
    hold.Filter(Ms(t), &events);
    EXPECT_EQ(events.size(), 1u);
  }
  events = {kUnexpected};
  hold.Filter(Ms(11), &events);
  EXPECT_TRUE(events.empty());
}

// No hold: every disagreement at once; time going back (a replay from its start) begins anew.
TEST(SurpriseHoldTest, NoHoldPassesEverythingAndTimeGoingBackStartsAgain) {
  SurpriseHold none;
  std::vector<SurpriseEvent> events{kUnexpected};
  none.Filter(Ms(5), &events);
  EXPECT_EQ(events.size(), 1u);
  SurpriseHold hold(0.002);
  for (int t : {1000, 1001, 1002}) {
    events = {kUnexpected};
    hold.Filter(Ms(t), &events);
  }
  ASSERT_EQ(events.size(), 1u);
  events = {kUnexpected};
  hold.Filter(Ms(0), &events);
  EXPECT_TRUE(events.empty());
  for (int t : {1, 2}) {
    events = {kUnexpected};
    hold.Filter(Ms(t), &events);
  }
  EXPECT_EQ(events.size(), 1u);
}

}  // namespace
}  // namespace contactfusion::predictor
