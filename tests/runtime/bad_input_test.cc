// Bad input on every command and sensor topic of a running closed loop (experiment 1's
// components, real participants, real time): each bad sample is rejected by the reader of the
// component that would use it, counted in that component's health under its topic and reason,
// and nothing derived from it reaches another topic: an observer of every output topic never
// sees a number that is not finite from anyone but the injector.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "devre/runtime/introspect.h"
#include "eventually.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename T>
std::string name(const T& topic) {
  return std::string(topic.info.name);
}

class BadInput : public test::ScenarioHostTest {
 protected:
  BadInput() : ScenarioHostTest("tests/data/scenarios/closed_loop.yaml", 0.2) {}
};

// Any number in a decoded sample that is not finite, by path.
void non_finite(const nlohmann::ordered_json& j, const std::string& path, std::vector<std::string>& out) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) out.push_back(path);
  if (j.is_null()) out.push_back(path);  // NaN and infinities decode to null
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) non_finite(v, path + "." + k, out);
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) non_finite(j[i], path + "[" + std::to_string(i) + "]", out);
  }
}

TEST_F(BadInput, EveryBadSampleIsCountedByItsReaderAndGoesNowhere) {
  const int domain = domain_id();
  // The observer: every topic a bad sample could leak into.
  Participant observer(domain, "observer");
  std::vector<std::pair<const TopicInfo*, Reader<RawSample>>> outputs;
  for (const auto* t : {&topics::kSimState.info, &topics::kSimThrusters.info, &topics::kCompass.info,
                        &topics::kWaterSpeed.info, &topics::kDepthPressure.info, &topics::kThrusterCommand.info,
                        &topics::kNavState.info, &topics::kNavCalibration.info, &topics::kSetpoint.info}) {
    outputs.emplace_back(t, observer.raw_reader(*t, 4096, nullptr, /*best_effort=*/true));
  }
  auto health = observer.reader(topics::kHealth, 1024);
  std::map<std::string, std::size_t> seen;
  std::vector<std::string> leaks;
  auto watch = [&] {
    for (auto& [info, reader] : outputs) {
      const auto* type = introspect::TypeLibrary::embedded().find(info->type_name);
      for (const auto& s : reader.take()) {
        const auto j = introspect::decode(*type, s.bytes.data(), s.bytes.size());
        if (j["header"]["source_id"] == "injector") continue;
        ++seen[std::string(info->name)];
        std::vector<std::string> bad;
        non_finite(j, std::string(info->name), bad);
        for (const auto& b : bad) leaks.push_back(b + " from " + j["header"]["source_id"].get<std::string>());
      }
    }
  };

  RealTimeClock clock;
  Participant injector(domain, "injector", Network::kLocal, &clock);
  const WriterIdentity id{common::SOURCE_REAL, "injector"};
  auto state = injector.writer(topics::kSimState, id);
  auto applied = injector.writer(topics::kSimThrusters, id);
  auto compass = injector.writer(topics::kCompass, id);
  auto speed = injector.writer(topics::kWaterSpeed, id);
  auto depth = injector.writer(topics::kDepthPressure, id);
  auto thrusters = injector.writer(topics::kThrusterCommand, id);
  auto nav = injector.writer(topics::kNavState, id);
  auto setpoint = injector.writer(topics::kSetpoint, id);
  auto teleop = injector.writer(topics::kTeleop, id);
  auto calibration = injector.writer(topics::kCalibrationCommand, id);
  ASSERT_TRUE(test::eventually([&] {
    return state.matched() >= 5 && applied.matched() >= 1 && compass.matched() >= 1 && nav.matched() >= 1 &&
           calibration.matched() >= 1 && teleop.matched() >= 1 && thrusters.matched() >= 1;
  }));

  // Let the loop run, then inject each bad sample a few times while it keeps running.
  ASSERT_TRUE(test::eventually([&] {
    watch();
    return seen[name(topics::kNavState)] > 10 && seen[name(topics::kThrusterCommand)] > 10;
  }));
  const auto before = seen;
  auto inject = [&] {
    sim::State s;
    s.position_E_m().z(kNaN);
    state.write(s);
    sim::AppliedThrusters a;
    a.omega_radps({kNaN, 0.0, 0.0, 0.0});
    applied.write(a);
    sensors::Heading h;
    h.heading_deg(kNaN);
    compass.write(h);
    h.heading_deg(10.0);
    compass.write_stamped(h, clock.now_ns() + 3'600'000'000'000);  // an hour ahead
    sensors::WaterSpeed w;
    w.speed_mps(kInf);
    speed.write(w);
    sensors::Pressure p;
    p.pressure_bar(-1.0);
    depth.write(p);
    actuators::ThrusterCommand c;
    c.omega_radps({kNaN, 0.0, 0.0, 0.0});
    thrusters.write(c);
    nav::NavState n;
    n.heading_deg(10.0);
    n.yaw_rate_degps(kNaN);
    nav.write(n);
    control::Setpoint sp;
    sp.depth_active(true);
    sp.depth_m(kNaN);
    setpoint.write(sp);
    control::Teleop t;
    t.deadman(true);
    t.surge(2.0);
    teleop.write(t);
    nav::Calibration cal;
    cal.kind(static_cast<nav::CalibrationKind>(7));
    calibration.write(cal);
  };

  // Each reject under its component, topic and reason. The bad set is injected again every
  // 0.1 s until every reject has been counted: on keep-last topics (the state and safety
  // profiles, where the latest sample is what matters) a bad sample that good ones from the
  // running components supersede before the reader's listener runs is never delivered, which
  // under CPU load happens (seen: 2 of 3 on actuators/thrusters, 0 of 3 on sim/state at depth).
  const std::map<std::string, std::set<std::pair<std::string, std::string>>> expected{
      {"compass1", {{name(topics::kSimState), "position_E_m: not finite"}}},
      {"depth", {{name(topics::kSimState), "position_E_m: not finite"}}},
      {"dynamics", {{name(topics::kSimThrusters), "omega_radps[0]: not finite"}}},
      {"thrusters", {{name(topics::kThrusterCommand), "omega_radps[0]: not finite"}}},
      {"navigation",
       {{name(topics::kCompass), "heading_deg: not finite"},
        {name(topics::kCompass), "header.stamp_ns: ahead of the scenario clock by more than 0.500000 s"},
        {name(topics::kWaterSpeed), "speed_mps: not finite"},
        {name(topics::kDepthPressure), "pressure_bar: outside (0, 200] bar"},
        {name(topics::kCalibrationCommand), "kind: unknown value 7 (allowed: 0-2)"}}},
      {"lowlevel",
       {{name(topics::kNavState), "yaw_rate_degps: not finite"},
        {name(topics::kSetpoint), "depth_m: not finite"},
        {name(topics::kTeleop), "surge: outside [-1, 1]"}}},
  };
  std::map<std::string, system::Health> last;
  auto all_counted = [&] {
    inject();
    watch();
    for (auto& h : health.take()) last[h.header().source_id()] = h;
    for (const auto& [component, reasons] : expected) {
      if (!last.count(component)) return false;
      std::set<std::pair<std::string, std::string>> got;
      for (const auto& r : last[component].rejects()) got.insert({r.topic(), r.reason()});
      for (const auto& want : reasons) {
        if (!got.count(want)) return false;
      }
    }
    return true;
  };
  const bool all = test::eventually(all_counted,
      std::chrono::seconds(30), std::chrono::milliseconds(100));
  for (const auto& [component, reasons] : expected) {
    std::string got;
    for (const auto& r : last[component].rejects()) got += r.topic() + " | " + r.reason() + " x" + std::to_string(r.count()) + "\n";
    EXPECT_TRUE(all) << component << " rejected:\n" << got;
  }
  EXPECT_TRUE(leaks.empty()) << "first leak: " << (leaks.empty() ? "" : leaks.front());
  for (const std::string& t : {name(topics::kCompass), name(topics::kDepthPressure), name(topics::kNavState),
                               name(topics::kThrusterCommand), name(topics::kSimThrusters)}) {
    EXPECT_GT(seen[t], before.count(t) ? before.at(t) : 0u) << t << " kept flowing";
  }
}

}  // namespace
}  // namespace devre
