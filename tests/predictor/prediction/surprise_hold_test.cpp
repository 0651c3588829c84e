#include "contactfusion/prediction/surprise_hold.hpp"

#include <gtest/gtest.h>

namespace contactfusion::predictor {
namespace {

SurpriseEvent Event(SurpriseEvent::Kind kind, std::optional<scene::ObjectIndex> object) {
  return {kind, Eigen::Vector3d::Zero(), std::nullopt, object, Timestamp(0), 1.0};
}

Timestamp Ms(int ms) { return TimestampFromSeconds(ms * 1e-3); }

// A disagreement held cycle after cycle is a surprise from `hold` after its first cycle on,
// and stays one; a run broken by one cycle without it starts again.
TEST(SurpriseHoldTest, ADisagreementIsASurpriseOnceItHeldEveryCycleForTheHold) {
  SurpriseHold hold(0.010);
  const SurpriseEvent missing = Event(SurpriseEvent::Kind::kMissing, scene::ObjectIndex(2));
  std::vector<SurpriseEvent> events;
  for (int t = 0; t <= 12; ++t) {
    events = {missing};
    hold.Filter(Ms(100 + t), &events);
    EXPECT_EQ(events.size(), t >= 10 ? 1u : 0u) << "at " << t << " ms of the run";
  }
  events.clear();
  hold.Filter(Ms(113), &events);  // one cycle without it
  for (int t = 14; t <= 23; ++t) {
    events = {missing};
    hold.Filter(Ms(100 + t), &events);
    EXPECT_TRUE(events.empty()) << "at " << t - 14 << " ms of the new run";
  }
  events = {missing};
  hold.Filter(Ms(124), &events);
  EXPECT_EQ(events.size(), 1u);
}

// Flicker — 1–5 ms on, then off, as the fusion's misplaced contacts do — never gets through.
TEST(SurpriseHoldTest, FlickerShorterThanTheHoldIsNeverASurprise) {
  SurpriseHold hold(0.010);
  const SurpriseEvent unexpected = Event(SurpriseEvent::Kind::kUnexpected, std::nullopt);
  std::vector<SurpriseEvent> events;
  int raised = 0;
  for (int t = 0; t < 200; ++t) {
    events.clear();
    if (t % 7 < 5) events.push_back(unexpected);  // 5 ms on, 2 off
    hold.Filter(Ms(t), &events);
    raised += static_cast<int>(events.size());
  }
  EXPECT_EQ(raised, 0);
}

// Runs are per kind and object: one object's held run does not carry another's, and two
// events of one run in a cycle are both kept once it has held.
TEST(SurpriseHoldTest, RunsArePerKindAndObject) {
  SurpriseHold hold(0.005);
  const SurpriseEvent a = Event(SurpriseEvent::Kind::kMissing, scene::ObjectIndex(1));
  const SurpriseEvent b = Event(SurpriseEvent::Kind::kMissing, scene::ObjectIndex(2));
  const SurpriseEvent u = Event(SurpriseEvent::Kind::kUnexpected, std::nullopt);
  std::vector<SurpriseEvent> events;
  for (int t = 0; t <= 5; ++t) {
    events = {a};
    hold.Filter(Ms(t), &events);
  }
  ASSERT_EQ(events.size(), 1u);
  events = {a, b, u, u};
  hold.Filter(Ms(6), &events);
  ASSERT_EQ(events.size(), 1u);  // b and u only began now
  EXPECT_EQ(events[0].object, scene::ObjectIndex(1));
  for (int t = 7; t <= 11; ++t) {
    events = {a, b, u, u};
    hold.Filter(Ms(t), &events);
  }
  EXPECT_EQ(events.size(), 4u);
}

// No hold: every disagreement at once; time going back (a replay from its start) begins anew.
TEST(SurpriseHoldTest, NoHoldPassesEverythingAndTimeGoingBackStartsAgain) {
  SurpriseHold none;
  std::vector<SurpriseEvent> events{Event(SurpriseEvent::Kind::kUnexpected, std::nullopt)};
  none.Filter(Ms(5), &events);
  EXPECT_EQ(events.size(), 1u);
  SurpriseHold hold(0.002);
  const SurpriseEvent u = Event(SurpriseEvent::Kind::kUnexpected, std::nullopt);
  for (int t : {1000, 1001, 1002}) {
    events = {u};
    hold.Filter(Ms(t), &events);
  }
  ASSERT_EQ(events.size(), 1u);
  events = {u};
  hold.Filter(Ms(0), &events);
  EXPECT_TRUE(events.empty());
  for (int t : {1, 2}) {
    events = {u};
    hold.Filter(Ms(t), &events);
  }
  EXPECT_EQ(events.size(), 1u);
}

}  // namespace
}  // namespace contactfusion::predictor
