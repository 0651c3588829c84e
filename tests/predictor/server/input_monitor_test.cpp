#include "contactfusion/server/input_monitor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace contactfusion::server {
namespace {

Timestamp S(double s) { return TimestampFromSeconds(s); }

TEST(InputMonitorTest, WarnsOnceWhenStampsJumpBackwards) {
  InputMonitor m;
  const int a = m.AddInput("wrench");
  EXPECT_FALSE(m.Received(a, S(1.0)));
  EXPECT_FALSE(m.Received(a, S(1.001)));
  const auto w = m.Received(a, S(0.5));
  ASSERT_TRUE(w);
  EXPECT_NE(w->find("wrench: stamps jump backwards"), std::string::npos);
  EXPECT_FALSE(m.Received(a, S(0.4)));  // once
}

TEST(InputMonitorTest, WarnsWhenAnInputStaysFarFromTheOthersNotOnAJumpTheyAllMake) {
  InputMonitor m;
  const int joints = m.AddInput("joint_states"), depth = m.AddInput("depth/image");
  // Every input jumps 7 s (a pause of the robot): the lagging one catches up, no warning.
  m.Received(joints, S(1.0));
  m.Received(depth, S(1.0));
  EXPECT_FALSE(m.Received(joints, S(8.0)));
  EXPECT_FALSE(m.Received(depth, S(8.0)));
  // A camera whose clock is 5 s behind for good: warned after kFarMessages messages, once.
  InputMonitor n;
  const int arm = n.AddInput("joint_states"), camera = n.AddInput("depth/image");
  int warnings = 0;
  for (int i = 0; i < 3 * InputMonitor::kFarMessages; ++i) {
    n.Received(arm, S(8.0 + 0.001 * (i + 1)));
    if (auto w = n.Received(camera, S(3.0 + 0.001 * (i + 1)))) {
      ++warnings;
      EXPECT_NE(w->find("depth/image: stamps lie -5"), std::string::npos) << *w;
      EXPECT_EQ(i + 1, InputMonitor::kFarMessages);
    }
  }
  EXPECT_EQ(warnings, 1);
}

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

TEST(InputMonitorTest, ReportsAnInputThatFallsSilentAndWhenItResumes) {
  InputMonitor m;
  const int a = m.AddInput("wrench"), b = m.AddInput("depth/image");
  EXPECT_TRUE(m.CheckSilence(Now() + 10).empty());  // nobody sent yet: nothing to miss
  m.Received(a, S(1));
  EXPECT_TRUE(m.CheckSilence(Now()).empty());
  auto w = m.CheckSilence(Now() + InputMonitor::kSilentSeconds + 0.1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("wrench: silent for"), std::string::npos) << w[0];
  EXPECT_TRUE(m.CheckSilence(Now() + 5).empty());  // said once
  m.Received(a, S(2));
  w = m.CheckSilence(Now());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "wrench: resumed");
  (void)b;
}

TEST(InputMonitorTest, QuantileOfTheCycleTimes) {
  EXPECT_EQ(Quantile({}, 0.5), 0);
  EXPECT_EQ(Quantile({3, 1, 2}, 0.5), 2);
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(Quantile(v, 0.99), 99);
  EXPECT_EQ(Quantile(v, 1.0), 100);
  EXPECT_EQ(Quantile(v, 0.0), 1);
}

TEST(InputMonitorTest, HistogramQuantilesWithinOnePercentInConstantMemory) {
  DurationHistogram h;
  EXPECT_EQ(h.Quantile(0.5), 0);
  for (int i = 1; i <= 10000; ++i) h.Add(i);
  EXPECT_EQ(h.count(), 10000u);
  EXPECT_NEAR(h.Quantile(0.5), 5000, 5000 * 0.01);
  EXPECT_NEAR(h.Quantile(0.99), 9900, 9900 * 0.01);
  h.Add(std::nan(""));  // counted at the top, not lost or a crash
  EXPECT_GT(h.Quantile(1.0), 1e7);
}

TEST(InputMonitorTest, CountsRefusalsByReasonAndArrivals) {
  InputMonitor m;
  const int a = m.AddInput("wrench");
  m.Received(a, S(1));
  m.Refused(a, Refusal{RefusalKind::kNotFinite, "NaN"});         // by the service, after arrival
  m.Refused(a, Refusal{RefusalKind::kWrongSize, "x"}, true);     // by the conversion, on arrival
  const auto t = m.totals();
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].received, 2u);
  EXPECT_EQ(t[0].refused, 2u);
}

}  // namespace
}  // namespace contactfusion::server
