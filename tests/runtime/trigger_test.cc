// Data-triggered steps (a section's `step: data`) and the origins samples carry (header.origin_ns):
// - Lockstep: navigation, the low level and the propellers stepping on their driving inputs react
//   within the tick of a sensor sample: the applied speeds' origin is a sensor sample's stamp and
//   no older than the sensor's own sampling age (the dynamics' period); stepping on their periods
//   (`step: period`) they wait a period at each hop. Two runs are bit-identical.
// - The watchdog: with every sensor off, a data-triggered low level still steps, every two of its
//   periods by default, every watchdog_s when given.
// - Real time: a data-triggered low level at 1 Hz answers each of 30 nav/state samples at once
//   (ping-pong: the next is written when the command for the last has come), carrying each one's
//   origin, and its heartbeat reports its own reaction latency.
// - A sample whose origin is negative is rejected and counted, under header.origin_ns.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "devre/runtime/dds.h"
#include "devre/runtime/introspect.h"
#include "eventually.h"
#include "lockstep_run.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;

Overrides steps_on(const char* how) {
  Overrides o;
  for (const char* k : {"components.navigation.step", "components.lowlevel.step", "actuators.thrusters.step"}) {
    o.set.emplace_back(k, YAML::Node(how));
  }
  return o;
}

struct Applied {
  std::int64_t stamp_ns, origin_ns;
  double omega0;
  bool operator==(const Applied& o) const {
    return stamp_ns == o.stamp_ns && origin_ns == o.origin_ns && omega0 == o.omega0;
  }
};

// Experiment 1's loop for 5 s of scenario time; every applied-speed sample.
std::vector<Applied> applied_speeds(const Overrides& overrides) {
  test::LockstepRun run("tests/data/scenarios/virtual_depth_short.yaml", 1.0, overrides);
  Reader<sim::AppliedThrusters> in;
  std::vector<Applied> out;
  run.probe(
      10.0, [&](Context& ctx) { in = ctx.bus().reader(topics::kSimThrusters, 1024); },
      [&](Context&, std::uint64_t) {
        for (const auto& a : in.take()) out.push_back({a.header().stamp_ns(), a.header().origin_ns(), a.omega_radps().at(0)});
      });
  EXPECT_TRUE(run.run(5.0));
  return out;
}

// The reaction of each origin: its first applied sample's stamp minus the origin [ms].
std::vector<double> reactions_ms(const std::vector<Applied>& applied) {
  std::vector<double> out;
  std::int64_t last = -1;
  for (const auto& a : applied) {
    if (a.origin_ns == 0 || a.origin_ns == last) continue;
    last = a.origin_ns;
    out.push_back(static_cast<double>(a.stamp_ns - a.origin_ns) / 1e6);
  }
  return out;
}

TEST(DataTriggeredSteps, InLockstepThePropellersReactInTheTickOfTheSensorSample) {
  const auto data = applied_speeds(steps_on("data"));
  const auto period = applied_speeds(steps_on("period"));
  const auto fast = reactions_ms(data);
  const auto slow = reactions_ms(period);
  ASSERT_GT(fast.size(), 40u);  // 10 Hz sensors for 5 s
  ASSERT_GT(slow.size(), 40u);
  // A virtual sensor at tick T samples the newest truth before T, written one dynamics period
  // (20 ms at 50 Hz) earlier; navigation, the low level and the propellers then step in rounds of
  // the same tick: the reaction is that age, exactly.
  for (double ms : fast) EXPECT_DOUBLE_EQ(ms, 20.0);
  // On their periods each hop sees the sample only at its next step (a step sees what was written
  // before its tick): navigation 50 ms after the sensor, the low level 50 ms after that, the
  // propellers at their next 20 ms period after that: 20 + 50 + 50 + 20 ms.
  for (double ms : slow) EXPECT_DOUBLE_EQ(ms, 140.0);
  // And a second run is the first, sample for sample.
  EXPECT_EQ(applied_speeds(steps_on("data")), data);
}

// Commands written by a data-triggered low level with every sensor off (so no nav/state at all).
// (The overrides are built once, in order: a YAML::Node assigned to another writes into it, so a
// vector of them must not be reshuffled.)
std::size_t commands_without_data(const std::string& watchdog_s) {
  Overrides o;
  for (const char* k : {"components.navigation.step", "actuators.thrusters.step"}) o.set.emplace_back(k, YAML::Node("data"));
  if (watchdog_s.empty()) {
    o.set.emplace_back("components.lowlevel.step", YAML::Node("data"));
  } else {
    YAML::Node step;
    step["on"] = "data";
    step["watchdog_s"] = watchdog_s;
    o.set.emplace_back("components.lowlevel.step", step);
  }
  for (const char* s : {"compass1", "compass2", "speed1", "speed2", "depth"}) {
    o.set.emplace_back("sensors." + std::string(s) + ".source", YAML::Node("off"));
  }
  test::LockstepRun run("tests/data/scenarios/virtual_depth_short.yaml", 1.0, o);
  Reader<actuators::ThrusterCommand> in;
  std::size_t n = 0;
  run.probe(
      10.0, [&](Context& ctx) { in = ctx.bus().reader(topics::kThrusterCommand, 1024); },
      [&](Context&, std::uint64_t) { n += in.take().size(); });
  EXPECT_TRUE(run.run(3.0));
  EXPECT_GT(run.health("lowlevel").errors() + (run.health("lowlevel").fault() ? 1u : 0u), 0u)
      << "the low level should say it has no navigation";
  return n;
}

TEST(DataTriggeredSteps, WithoutDataTheWatchdogSteps) {
  // rate_hz 20: every 0.1 s by default, at 0.1, 0.2, ... 3.0 s (the probe reads until 2.9 s).
  const std::size_t by_default = commands_without_data("");
  EXPECT_GE(by_default, 28u);
  EXPECT_LE(by_default, 30u);
  const std::size_t slow = commands_without_data("0.5");
  EXPECT_GE(slow, 5u);
  EXPECT_LE(slow, 6u);
}

class RealTimeLowLevel : public test::ScenarioHostTest {
 protected:
  RealTimeLowLevel() : ScenarioHostTest("tests/data/scenarios/trigger_lowlevel.yaml", 0.2) {}
};

TEST_F(RealTimeLowLevel, EachNavigationSampleIsAnsweredAtOnceWithItsOrigin) {
  RealTimeClock clock;
  Participant tester(domain_id(), "tester", Network::kLocal, &clock);
  auto nav = tester.writer(topics::kNavState, {common::SOURCE_REAL, "navigation"});
  auto commands = tester.reader(topics::kThrusterCommand, 256);
  auto health = tester.reader(topics::kHealth, 256);
  ASSERT_TRUE(test::eventually([&] { return nav.matched() >= 1 && commands.matched() >= 1; }));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::int64_t> written, answered;
  for (int i = 0; i < 30; ++i) {
    nav::NavState n;
    n.heading_deg(10.0);
    n.depth_m(1.0);
    ASSERT_TRUE(nav.write(n));
    written.push_back(n.header().stamp_ns());
    // The command carrying this sample's origin (the low level's first steps may answer none).
    ASSERT_TRUE(test::eventually([&] {
      for (const auto& c : commands.take()) answered.push_back(c.header().origin_ns());
      return std::find(answered.begin(), answered.end(), written.back()) != answered.end();
    }, 5s, 1ms)) << "sample " << i << " was not answered";
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // At 1 Hz on its period the low level would have needed about 30 s.
  EXPECT_LT(wall_s, 10.0);
  // Every origin it wrote is one of the samples', in order.
  for (std::int64_t o : answered) {
    if (o != 0) {
      EXPECT_NE(std::find(written.begin(), written.end(), o), written.end());
    }
  }
  EXPECT_TRUE(std::is_sorted(answered.begin(), answered.end()));
  // Its own latency in its heartbeat.
  EXPECT_TRUE(test::eventually([&] {
    for (const auto& h : health.take()) {
      if (h.header().source_id() == "lowlevel" && h.latency_samples() > 0 && h.latency_p50_us() > 0 &&
          h.latency_p99_us() >= h.latency_p50_us() && h.latency_max_us() >= h.latency_p99_us()) {
        return true;
      }
    }
    return false;
  }, 5s));
}

TEST_F(RealTimeLowLevel, ASampleWithANegativeOriginIsRejected) {
  Participant tester(domain_id(), "tester");
  auto* raw = tester.raw_writer(topics::kNavState.info);
  const auto* type = introspect::TypeLibrary::embedded().find(topics::kNavState.info.type_name);
  ASSERT_NE(type, nullptr);
  ASSERT_TRUE(test::eventually([&] {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    raw->get_publication_matched_status(st);
    return st.current_count >= 1;
  }));
  RealTimeClock clock;
  nlohmann::ordered_json j;
  j["header"] = {{"stamp_ns", clock.now_ns()}, {"seq", 1}, {"source", "SOURCE_REAL"}, {"source_id", "tester"}, {"origin_ns", -5}};
  j["heading_deg"] = 10.0;
  RawSample s;
  s.bytes = introspect::encode(*type, j);
  ASSERT_TRUE(test::eventually([&] {
    raw->write(&s);
    const auto rejects = host_->health("lowlevel").rejects();
    return rejects.count({std::string(topics::kNavState.info.name), "header.origin_ns: negative"}) > 0;
  }, 10s, 50ms));
}

}  // namespace
}  // namespace devre
