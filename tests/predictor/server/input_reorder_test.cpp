// The server's inputs put back in stamp order across topics, paced by the F/T's wrenches.
#include "contactfusion/server/input_reorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace contactfusion::server {
namespace {

using namespace std::chrono_literals;
using predictor::Reading;
using Clock = InputReorder::Clock;

TakenReading Taken(Reading::Kind kind, std::int64_t stamp_ms) {
  TakenReading t;
  t.reading.kind = kind;
  t.reading.stamp = Timestamp(stamp_ms * 1'000'000);
  return t;
}

// "w3" for a wrench stamped 3 ms, "j3", "t3" for a joint state, a tactile array.
std::string Names(const std::vector<TakenReading>& v) {
  std::string s;
  for (const TakenReading& t : v) {
    const char k = t.reading.kind == Reading::Kind::kWrench ? 'w' : t.reading.kind == Reading::Kind::kJointState ? 'j' : 't';
    s += (s.empty() ? "" : " ") + std::string(1, k) + std::to_string(t.reading.stamp.ns() / 1'000'000);
  }
  return s;
}

TEST(InputReorderTest, AReadingAheadOfTheWrenchesWaitsForTheWrenchOfItsStamp) {
  // The soak's case: the tactile arrays of 10 and 20 ms taken before the wrenches of 2 to 20.
  InputReorder r(true, 50ms);
  const Clock::time_point t0{};
  std::vector<TakenReading> out;
  r.Add(Taken(Reading::Kind::kJointState, 1), t0);
  r.Add(Taken(Reading::Kind::kWrench, 1), t0);
  r.Add(Taken(Reading::Kind::kTactile, 10), t0);
  r.Add(Taken(Reading::Kind::kTactile, 20), t0);
  r.Release(t0 + 1ms, &out);
  EXPECT_EQ(Names(out), "j1 w1");  // delivered as taken, t10 would stamp the next cycles 10
  out.clear();
  for (int ms = 2; ms <= 10; ++ms) {
    r.Add(Taken(Reading::Kind::kWrench, ms), t0 + 2ms);
    r.Add(Taken(Reading::Kind::kJointState, ms), t0 + 2ms);  // after its wrench: put first
  }
  r.Release(t0 + 2ms, &out);
  EXPECT_EQ(Names(out), "j2 w2 j3 w3 j4 w4 j5 w5 j6 w6 j7 w7 j8 w8 j9 w9 j10 w10 t10");
  EXPECT_EQ(r.held(), 1u);  // t20 waits for the wrench of 20 ms
  // A NaN wrench (the service refuses it) does not pace, however far ahead it is stamped.
  TakenReading nan = Taken(Reading::Kind::kWrench, 5000);
  nan.reading.wrench.torque_S.y() = std::nan("");
  r.Add(std::move(nan), t0 + 3ms);
  out.clear();
  r.Release(t0 + 3ms, &out);
  EXPECT_EQ(Names(out), "");
  EXPECT_EQ(r.held(), 2u);
}

TEST(InputReorderTest, ASilentForceTorqueHoldsTheOthersNoLongerThanTheHold) {
  InputReorder r(true, 50ms);
  const Clock::time_point t0{};
  std::vector<TakenReading> out;
  r.Add(Taken(Reading::Kind::kWrench, 1), t0);
  r.Add(Taken(Reading::Kind::kJointState, 5), t0);
  r.Add(Taken(Reading::Kind::kTactile, 3), t0 + 10ms);
  r.Add(Taken(Reading::Kind::kJointState, 2), t0 + 40ms);
  r.Release(t0, &out);
  EXPECT_EQ(Names(out), "w1");
  out.clear();
  ASSERT_TRUE(r.NextDeadline());
  EXPECT_EQ(*r.NextDeadline(), t0 + 50ms);
  r.Release(t0 + 49ms, &out);
  EXPECT_TRUE(out.empty());
  // j5 has waited its 50 ms: it goes, with everything stamped before it, in stamp order.
  r.Release(t0 + 50ms, &out);
  EXPECT_EQ(Names(out), "j2 t3 j5");
  EXPECT_FALSE(r.NextDeadline());
}

TEST(InputReorderTest, WithoutAForceTorqueNothingWaits) {
  InputReorder r(false, 50ms);
  std::vector<TakenReading> out;
  r.Add(Taken(Reading::Kind::kTactile, 9), Clock::time_point{});
  r.Add(Taken(Reading::Kind::kJointState, 4), Clock::time_point{});
  r.Release(Clock::time_point{}, &out);
  EXPECT_EQ(Names(out), "j4 t9");
  EXPECT_EQ(r.held(), 0u);
}

TEST(InputReorderTest, AtShutdownEverythingHeldGoesOutInOrder) {
  InputReorder r(true, 50ms);
  std::vector<TakenReading> out;
  r.Add(Taken(Reading::Kind::kTactile, 9), Clock::time_point{});
  r.Add(Taken(Reading::Kind::kJointState, 7), Clock::time_point{});
  r.ReleaseAll(&out);
  EXPECT_EQ(Names(out), "j7 t9");
}

}  // namespace
}  // namespace contactfusion::server
