// The virtual sensors as DDS participants: fed a synthetic sim/state, each publishes on its own
// topic, marked VIRTUAL with its name; source selection switches one off and on at run time
// without touching the others.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "devre/runtime/sources.h"
#include "eventually.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const int kDomain = std::stoi(test::domain());

// Publishes a constant sim/state at 50 Hz from its own participant.
class TruthPublisher {
 public:
  TruthPublisher() : bus_(kDomain, "truth"), writer_(bus_.writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"})) {
    thread_ = std::thread([this] {
      while (!stop_) {
        sim::State s;
        s.orientation().yaw_rad(1.0);
        s.position_E_m().z(2.0);
        s.linear_velocity_G_mps().x(0.5);
        writer_.write(s);
        std::this_thread::sleep_for(20ms);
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

class SensorsTest : public test::ScenarioHostTest {
 protected:
  SensorsTest() : ScenarioHostTest("tests/data/scenarios/sensors_virtual.yaml") {}
};

template <typename T>
std::map<std::string, std::vector<T>> by_source(std::vector<T> samples) {
  std::map<std::string, std::vector<T>> out;
  for (auto& s : samples) out[s.header().source_id()].push_back(std::move(s));
  return out;
}

TEST_F(SensorsTest, EverySensorPublishesOnItsTopicMarkedVirtual) {
  TruthPublisher truth;
  Participant probe(kDomain, "probe");
  auto compass = probe.reader(topics::kCompass, 1024);
  auto speed = probe.reader(topics::kWaterSpeed, 1024);
  auto depth = probe.reader(topics::kDepthPressure, 1024);
  auto bottle = probe.reader(topics::kBottlePressure, 1024);
  auto sources = probe.reader(topics::kSources, 16);
  // Until every sensor has been heard, each compass more than 20 times (20 Hz, about a second).
  const auto c = by_source(test::collect(compass, [](const auto& all) {
    const auto m = by_source(all);
    return m.count("compass1") && m.count("compass2") && m.at("compass1").size() > 20 && m.at("compass2").size() > 20;
  }));
  const auto v = by_source(test::collect(speed, [](const auto& all) {
    const auto m = by_source(all);
    return m.count("speed1") && m.count("speed2");
  }));
  const auto d = test::collect(depth, [](const auto& all) { return !all.empty(); });
  const auto b = test::collect(bottle, [](const auto& all) { return !all.empty(); });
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
  const auto sel = sources.take();
  ASSERT_FALSE(sel.empty());
  EXPECT_EQ(sel.back().entries().size(), 6u);
  EXPECT_EQ(sel.back().mode(), "virtual");
}

TEST_F(SensorsTest, SwitchingOneSensorOffAndOnLeavesTheOthersAlone) {
  TruthPublisher truth;
  Participant console(kDomain, "console");
  auto compass = console.reader(topics::kCompass, 4096);
  auto selection_writer = console.writer(topics::kSources, {common::SOURCE_REAL, "console"});
  // Samples flowing and the selection writer matched before the first switch.
  ASSERT_TRUE(test::eventually([&] { return selection_writer.matched() >= 1 && !compass.take().empty(); }));
  compass.take();

  auto publish = [&](SourceMode compass1_mode) {
    system::SourceSelection sel = selection_of(*scenario_);
    for (auto& e : sel.entries()) {
      if (e.device_id() == "compass1") e.mode(to_idl(compass1_mode));
    }
    selection_writer.write(sel);
    return sel.header().stamp_ns();
  };

  const std::int64_t off_at = publish(SourceMode::kOff);
  std::this_thread::sleep_for(1500ms);
  const std::int64_t on_at = publish(SourceMode::kVirtual);
  std::this_thread::sleep_for(1500ms);
  const auto got = by_source(compass.take());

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

TEST_F(SensorsTest, DevreSourceSwitchesFromTheCommandLine) {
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
  std::this_thread::sleep_for(300ms);  // the bound on the switch's latency (real-time behaviour)
  speed.take();
  std::this_thread::sleep_for(1s);  // the observation window: speed2 silent, speed1 at 20 Hz
  const auto got = by_source(speed.take());
  EXPECT_EQ(got.count("speed2"), 0u);
  EXPECT_GT(got.at("speed1").size(), 10u);
  // An unknown device is a usage error naming the allowed ones.
  const auto bad = test::run({DEVRE_EXECUTABLE, "source", "sextant", "off", "--domain", test::domain()}, 15s);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("allowed: compass1, compass2, speed1, speed2, depth, bottle"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace devre
