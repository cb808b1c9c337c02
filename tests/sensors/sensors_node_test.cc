// The virtual sensors as DDS participants: fed a synthetic sim/state, each publishes on its own
// topic, marked VIRTUAL with its name; source selection switches one off and on at run time
// without touching the others.

#include <gtest/gtest.h>

#include <filesystem>
#include <atomic>
#include <map>
#include <set>
#include <thread>

#include "devre/runtime/sources.h"
#include "eventually.h"
#include "lockstep_run.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const int kDomain = std::stoi(test::domain());

constexpr const char* kScenario = "tests/data/scenarios/sensors_virtual.yaml";

// The truth the virtual sensors measure: a constant sim/state, written by the probe at each step.
void write_truth(Writer<sim::State>& out) {
  sim::State s;
  s.orientation().yaw_rad(1.0);
  s.position_E_m().z(2.0);
  s.linear_velocity_G_mps().x(0.5);
  out.write(s);
}

// For the real-time test of `devre source`: the same truth at 50 Hz from a thread of its own.
class TruthPublisher {
 public:
  TruthPublisher() : bus_(kDomain, "truth"), writer_(bus_.writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"})) {
    thread_ = std::thread([this] {
      while (!stop_) {
        write_truth(writer_);
        std::this_thread::sleep_for(20ms);  // the stimulus's period, on the wall clock
      }
    });
  }
  ~TruthPublisher() {
    stop_ = true;
    thread_.join();
  }

 private:
  Participant bus_;
  Writer<sim::State> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class SensorsCli : public test::ScenarioHostTest {
 protected:
  SensorsCli() : ScenarioHostTest(kScenario) {}
};

template <typename T>
std::map<std::string, std::vector<T>> by_source(std::vector<T> samples) {
  std::map<std::string, std::vector<T>> out;
  for (auto& s : samples) out[s.header().source_id()].push_back(std::move(s));
  return out;
}

template <typename T>
void drain(Reader<T>& reader, std::vector<T>& into) {
  for (auto& x : reader.take()) into.push_back(std::move(x));
}

// 2 s of a constant truth at 50 Hz: every sensor heard, each compass 40 times at 20 Hz.
TEST(SensorsTest, EverySensorPublishesOnItsTopicMarkedVirtual) {
  test::LockstepRun run(kScenario);
  Writer<sim::State> truth;
  Reader<sensors::Heading> compass;
  Reader<sensors::WaterSpeed> speed;
  Reader<sensors::Pressure> depth;
  Reader<sensors::BottlePressure> bottle;
  Reader<system::SourceSelection> sources;
  std::vector<sensors::Heading> compass_all;
  std::vector<sensors::WaterSpeed> speed_all;
  std::vector<sensors::Pressure> d;
  std::vector<sensors::BottlePressure> b;
  std::vector<system::SourceSelection> sel;
  run.probe(
      50.0,
      [&](Context& ctx) {
        truth = ctx.bus().writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"});
        compass = ctx.bus().reader(topics::kCompass, 1024);
        speed = ctx.bus().reader(topics::kWaterSpeed, 1024);
        depth = ctx.bus().reader(topics::kDepthPressure, 1024);
        bottle = ctx.bus().reader(topics::kBottlePressure, 1024);
        sources = ctx.bus().reader(topics::kSources, 16);
      },
      [&](Context&, std::uint64_t) {
        write_truth(truth);
        drain(compass, compass_all);
        drain(speed, speed_all);
        drain(depth, d);
        drain(bottle, b);
        drain(sources, sel);
      });
  ASSERT_TRUE(run.run(2.0));
  const auto c = by_source(compass_all);
  const auto v = by_source(speed_all);
  ASSERT_EQ(c.count("compass1"), 1u);
  ASSERT_EQ(c.count("compass2"), 1u);
  ASSERT_EQ(v.count("speed1"), 1u);
  ASSERT_EQ(v.count("speed2"), 1u);
  ASSERT_FALSE(d.empty());
  ASSERT_FALSE(b.empty());
  for (const auto& [id, list] : c) {
    EXPECT_GT(list.size(), 20u) << id;
    for (const auto& s : list) {
      EXPECT_EQ(s.header().source(), common::SOURCE_VIRTUAL);
      EXPECT_NEAR(s.heading_deg(), 57.2958, 25.0);  // yaw 1 rad plus a few sigma of error
    }
  }
  EXPECT_NEAR(v.at("speed1").back().speed_mps(), 0.5, 0.2);
  EXPECT_EQ(d.back().header().source_id(), "depth");
  EXPECT_NEAR(d.back().pressure_bar(), 1.01325 + 0.196, 0.02);
  EXPECT_NEAR(b.back().pressure_bar(), 200.0, 0.05);  // constant depth: no air used
  // The keeper published the scenario's selection.
  ASSERT_FALSE(sel.empty());
  EXPECT_EQ(sel.back().entries().size(), 6u);
  EXPECT_EQ(sel.back().mode(), "virtual");
}

// compass1 switched off at 0.5 s and on again at 2 s; the run ends at 3.5 s.
TEST(SensorsTest, SwitchingOneSensorOffAndOnLeavesTheOthersAlone) {
  test::LockstepRun run(kScenario);
  Writer<sim::State> truth;
  Reader<sensors::Heading> compass;
  Writer<system::SourceSelection> selection_writer;
  std::vector<sensors::Heading> all;
  std::int64_t off_at = 0, on_at = 0;
  auto publish = [&](SourceMode compass1_mode) {
    system::SourceSelection sel = selection_of(run.scenario());
    for (auto& e : sel.entries()) {
      if (e.device_id() == "compass1") e.mode(to_idl(compass1_mode));
    }
    selection_writer.write(sel);
    return sel.header().stamp_ns();
  };
  run.probe(
      50.0,
      [&](Context& ctx) {
        truth = ctx.bus().writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"});
        compass = ctx.bus().reader(topics::kCompass, 4096);
        selection_writer = ctx.bus().writer(topics::kSources, {common::SOURCE_REAL, "console"});
      },
      [&](Context&, std::uint64_t k) {
        write_truth(truth);
        drain(compass, all);
        if (k == 25) off_at = publish(SourceMode::kOff);
        if (k == 100) on_at = publish(SourceMode::kVirtual);
      });
  ASSERT_TRUE(run.run(3.5));
  const auto got = by_source(all);

  // One sample period (50 ms at 20 Hz) plus delivery for the switch to take effect.
  const std::int64_t grace = 100'000'000;
  std::size_t c1_during_off = 0, c1_after_on = 0, c2_during_off = 0;
  // A sample carries the stamp of the sim/state it was measured from, up to one truth period
  // (20 ms) older than its publication: the first one after switching on may predate on_at.
  const std::int64_t truth_period = 40'000'000;
  for (const auto& s : got.at("compass1")) {
    if (s.header().stamp_ns() > off_at + grace && s.header().stamp_ns() < on_at - truth_period) ++c1_during_off;
    if (s.header().stamp_ns() > on_at + grace) ++c1_after_on;
  }
  for (const auto& s : got.at("compass2")) {
    if (s.header().stamp_ns() > off_at + grace && s.header().stamp_ns() < on_at) ++c2_during_off;
  }
  EXPECT_EQ(c1_during_off, 0u) << "compass1 published while switched off";
  EXPECT_GT(c1_after_on, 15u) << "compass1 did not resume";
  EXPECT_GT(c2_during_off, 15u) << "compass2 was disturbed";
}

// Every sample each sensor published in 1.5 s of a constant truth, by sensor: (stamp, value).
struct Published {
  std::map<std::string, std::vector<std::pair<std::int64_t, double>>> by_sensor;
  std::uint64_t rejected_by_probe = 0;
};
Published run_sensors(const std::string& scenario) {
  test::LockstepRun run(scenario);
  Writer<sim::State> truth;
  Reader<sensors::Heading> compass;
  Reader<sensors::WaterSpeed> speed;
  Reader<sensors::Pressure> depth;
  Published out;
  run.probe(
      50.0,
      [&](Context& ctx) {
        truth = ctx.bus().writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"});
        compass = ctx.bus().reader(topics::kCompass, 1024);
        speed = ctx.bus().reader(topics::kWaterSpeed, 1024);
        depth = ctx.bus().reader(topics::kDepthPressure, 1024);
      },
      [&](Context& ctx, std::uint64_t) {
        write_truth(truth);
        for (const auto& m : compass.take()) out.by_sensor[m.header().source_id()].emplace_back(m.header().stamp_ns(), m.heading_deg());
        for (const auto& m : speed.take()) out.by_sensor[m.header().source_id()].emplace_back(m.header().stamp_ns(), m.speed_mps());
        for (const auto& m : depth.take()) out.by_sensor[m.header().source_id()].emplace_back(m.header().stamp_ns(), m.pressure_bar());
        out.rejected_by_probe = ctx.health().rejected();
      });
  EXPECT_TRUE(run.run(1.5));
  return out;
}

// tests/data/scenarios/sensors_faults.yaml is sensors_virtual.yaml with a fault on each sensor from
// 0.5 s to 1 s. Reading by reading against the fault-free run: the same outside the interval, and
// inside it exactly what each kind says.
TEST(SensorFaults, EachKindChangesItsTopicExactlyAsSpecifiedAndClearsOnTime) {
  const Published clean = run_sensors(kScenario);
  const Published faulted = run_sensors("tests/data/scenarios/sensors_faults.yaml");
  const auto inside = [](std::int64_t t) { return t >= 500'000'000 && t < 1'000'000'000; };
  const auto by_stamp = [](const std::vector<std::pair<std::int64_t, double>>& list) {
    return std::map<std::int64_t, double>(list.begin(), list.end());
  };
  for (const std::string sensor : {"compass1", "compass2", "speed2", "depth"}) {
    SCOPED_TRACE(sensor);
    const auto a = by_stamp(clean.by_sensor.at(sensor));
    const auto b = by_stamp(faulted.by_sensor.at(sensor));
    ASSERT_GE(a.size(), 28u) << "20 Hz for 1.5 s";
    std::optional<double> before;  // the last clean reading before the fault
    std::size_t compared = 0;
    for (const auto& [t, v] : a) {
      if (t < 500'000'000) before = v;
      if (!inside(t)) {
        ASSERT_EQ(b.count(t), 1u) << "at " << ns_to_s(t);
        EXPECT_EQ(b.at(t), v) << "outside the fault, the same reading at " << ns_to_s(t);
        ++compared;
        continue;
      }
      if (sensor == "depth") {
        EXPECT_EQ(b.count(t), 0u) << "off: nothing at " << ns_to_s(t);
        continue;
      }
      ASSERT_EQ(b.count(t), 1u) << "at " << ns_to_s(t);
      if (sensor == "compass1") {
        EXPECT_DOUBLE_EQ(b.at(t), v + 5.0) << "bias";
      }
      if (sensor == "compass2") {
        EXPECT_DOUBLE_EQ(b.at(t), *before) << "stuck";
      }
      if (sensor == "speed2") {
        EXPECT_DOUBLE_EQ(b.at(t), 1.5) << "wrong";
      }
      ++compared;
    }
    EXPECT_GE(compared, sensor == "depth" ? 18u : 28u);
  }
  // Garbage: the readers reject each one and count it; nothing else of speed1 changes.
  std::size_t garbage = 0;
  for (const auto& [t, v] : clean.by_sensor.at("speed1")) garbage += inside(t) ? 1 : 0;
  EXPECT_EQ(garbage, 10u);
  EXPECT_EQ(faulted.by_sensor.at("speed1").size() + garbage, clean.by_sensor.at("speed1").size());
  EXPECT_EQ(faulted.rejected_by_probe, clean.rejected_by_probe + garbage);
}

// Real time: `devre source` is a process of its own, on the wall clock.
TEST_F(SensorsCli, DevreSourceSwitchesFromTheCommandLine) {
  TruthPublisher truth;
  Participant probe(kDomain, "probe2");
  auto speed = probe.reader(topics::kWaterSpeed, 4096);
  // Both speed sensors publishing before the switch (discovery is asynchronous).
  std::set<std::string> heard;
  ASSERT_TRUE(test::eventually([&] {
    for (const auto& m : speed.take()) heard.insert(m.header().source_id());
    return heard.count("speed1") && heard.count("speed2");
  }));
  const auto r = test::run({DEVRE_EXECUTABLE, "source", "speed2", "off", "--domain", test::domain()}, 15s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "speed2 -> off\n");
  // Real time: from the command's return, speed2 is silent within 300 ms (the switch's latency
  // bound) while speed1 goes on at 20 Hz. Collected until speed1 has been heard ten times after
  // that bound.
  const std::int64_t settled_ns = probe.clock().now_ns() + 300'000'000;
  const auto got = by_source(test::collect(speed, [&](const auto& all) {
    std::size_t n = 0;
    for (const auto& m : all) n += m.header().source_id() == "speed1" && m.header().stamp_ns() > settled_ns ? 1 : 0;
    return n > 10;
  }));
  std::size_t speed1_after = 0, speed2_after = 0;
  for (const auto& m : got.count("speed1") ? got.at("speed1") : std::vector<sensors::WaterSpeed>{}) {
    speed1_after += m.header().stamp_ns() > settled_ns ? 1 : 0;
  }
  for (const auto& m : got.count("speed2") ? got.at("speed2") : std::vector<sensors::WaterSpeed>{}) {
    speed2_after += m.header().stamp_ns() > settled_ns ? 1 : 0;
  }
  EXPECT_EQ(speed2_after, 0u) << "speed2 published more than 300 ms after it was switched off";
  EXPECT_GT(speed1_after, 10u);
  // An unknown device is a usage error naming the allowed ones.
  const auto bad = test::run({DEVRE_EXECUTABLE, "source", "sextant", "off", "--domain", test::domain()}, 15s);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("allowed: compass1, compass2, speed1, speed2, depth, bottle"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace devre
