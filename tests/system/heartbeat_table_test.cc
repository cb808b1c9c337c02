// The monitor's core (system/heartbeat_table.h), without DDS: which expected components have never
// been heard, which have gone silent, which report a fault, and the one-line summary.

#include "system/heartbeat_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace devre {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

Heartbeat beat(const std::string& state, std::int64_t seen_ns) {
  Heartbeat b;
  b.kind = "test";
  b.state = state;
  b.seen_ns = seen_ns;
  return b;
}

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(), [&](const auto& p) { return p.find(text) != std::string::npos; });
}

TEST(HeartbeatTable, AnExpectedComponentNeverHeardIsAProblem) {
  HeartbeatTable t({"navigation", "lowlevel"});
  t.update("navigation", beat("ACTIVE", 0));
  const auto p = t.problems(kSecond / 2, 3 * kSecond);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "lowlevel: no heartbeat");
}

TEST(HeartbeatTable, SilenceLongerThanTheLimitIsAProblemAndShorterIsNot) {
  HeartbeatTable t({"navigation"});
  t.update("navigation", beat("ACTIVE", 10 * kSecond));
  EXPECT_TRUE(t.problems(13 * kSecond, 3 * kSecond).empty());  // exactly at the limit: not yet
  const auto p = t.problems(13 * kSecond + 1, 3 * kSecond);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(mentions(p, "navigation: silent for 3")) << p[0];
  // A new beat clears it.
  t.update("navigation", beat("ACTIVE", 13 * kSecond));
  EXPECT_TRUE(t.problems(14 * kSecond, 3 * kSecond).empty());
}

TEST(HeartbeatTable, AFinishedComponentIsNeverSilent) {
  HeartbeatTable t({"depth_log"});
  t.update("depth_log", beat("FINISHED", 0));
  EXPECT_TRUE(t.problems(100 * kSecond, kSecond).empty());
}

TEST(HeartbeatTable, AFaultIsAProblemWithItsReasonExpectedOrNot) {
  HeartbeatTable t({"thrusters"});
  Heartbeat f = beat("FAULT", 0);
  f.last_error = "no command for 0.25 s";
  t.update("thrusters", f);
  t.update("extra", beat("FAULT", 0));  // not expected, still reported
  const auto p = t.problems(0, kSecond);
  EXPECT_EQ(p.size(), 2u);
  EXPECT_TRUE(mentions(p, "thrusters: FAULT: no command for 0.25 s"));
  EXPECT_TRUE(mentions(p, "extra: FAULT"));
}

TEST(HeartbeatTable, TheSummaryNamesEveryComponentAndItsCounters) {
  HeartbeatTable t({});
  EXPECT_EQ(t.summary(), "no components seen");
  Heartbeat a = beat("ACTIVE", 0);
  a.samples_in = 3;
  a.samples_out = 50;
  Heartbeat b = beat("ACTIVE", 0);
  b.rejected = 2;
  b.errors = 1;
  t.update("clock", a);
  t.update("navigation", b);
  EXPECT_EQ(t.summary(), "clock ACTIVE in=3 out=50, navigation ACTIVE in=0 out=0 rejected=2 errors=1");
}

}  // namespace
}  // namespace devre
