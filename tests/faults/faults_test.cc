// The fault layer's core (faults/faults.h) without a bus: the scenario's faults section and its
// errors, and each kind's effect on a device's readings or commands, reading by reading.

#include <gtest/gtest.h>

#include <cmath>

#include "devre/units.h"
#include "faults/faults.h"

namespace devre::faults {
namespace {

const std::map<std::string, std::string> kDevices{
    {"compass1", "compass"}, {"depth", "depth"}, {"thrusters", "thrusters"}, {"sonar", "sonar"},
    {"onboard", kSiteKind},  {"console", kSiteKind}};

std::vector<Fault> parse(const std::string& text) {
  return read_faults(ConfigNode::load_string(text, "/s/faults.yaml"), kDevices);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultsSection, ReadsEachFaultWithItsInterval) {
  const auto f = parse(
      "- {device: compass1, kind: stuck, at_s: 60, for_s: 30}\n"
      "- {device: depth, kind: bias, at_s: 10, until_s: 20, offset: 0.05}\n"
      "- {device: thrusters, kind: failed, thruster: 1, at_s: 100}\n");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].kind, Kind::kStuck);
  EXPECT_EQ(f[0].start_ns, s_to_ns(60.0));
  EXPECT_EQ(f[0].end_ns, s_to_ns(90.0));
  EXPECT_EQ(f[1].kind, Kind::kBias);
  EXPECT_DOUBLE_EQ(f[1].value, 0.05);
  EXPECT_EQ(f[1].end_ns, s_to_ns(20.0));
  EXPECT_EQ(f[2].thruster, 1);
  EXPECT_EQ(f[2].end_ns, kForever) << "no for_s nor until_s: to the end of the run";
  EXPECT_TRUE(parse("[]").empty());
}

TEST(FaultsSection, BadFaultsAreRefusedNamingTheLineAndKey) {
  EXPECT_NE(error_of("- {device: compas1, kind: stuck, at_s: 1}\n").find("/s/faults.yaml:1:"), std::string::npos);
  EXPECT_NE(error_of("- {device: compas1, kind: stuck, at_s: 1}\n").find("unknown device 'compas1' (allowed: compass1, console, depth, onboard, sonar, thrusters)"),
            std::string::npos);
  EXPECT_NE(error_of("- {device: compass1, kind: frozen, at_s: 1}\n").find("unknown fault kind 'frozen'"), std::string::npos);
  EXPECT_NE(error_of("- {device: compass1, kind: failed, at_s: 1}\n").find("'failed' is not a fault of a sensor's readings"),
            std::string::npos);
  EXPECT_NE(error_of("- {device: thrusters, kind: bias, at_s: 1, offset: 2}\n").find("'bias' is not a fault of the thrusters"),
            std::string::npos);
  EXPECT_NE(error_of("- {device: sonar, kind: off, at_s: 1}\n").find("has no fault layer"), std::string::npos)
      << "refused with its reason, not accepted and ignored";
  EXPECT_NE(error_of("- {device: depth, kind: off, at_s: 1, for_s: 0}\n").find("for_s"), std::string::npos);
  EXPECT_NE(error_of("- {device: depth, kind: off, at_s: 1, for_s: -2}\n").find("for_s"), std::string::npos);
  EXPECT_NE(error_of("- {device: depth, kind: off, at_s: 5, until_s: 4}\n").find("must be after at_s (5 s)"), std::string::npos);
  EXPECT_NE(error_of("- {device: depth, kind: off, at_s: 5, for_s: 1, until_s: 9}\n").find("not both"), std::string::npos);
  EXPECT_NE(error_of("- {device: depth, kind: bias, at_s: 5}\n").find("offset"), std::string::npos) << "its parameter";
  EXPECT_NE(error_of("- {device: depth, kind: intermittent, at_s: 5, probability: 1.5}\n").find("probability"), std::string::npos);
  const std::string overlap = error_of(
      "- {device: depth, kind: off, at_s: 5, for_s: 10}\n"
      "- {device: depth, kind: bias, at_s: 14, for_s: 1, offset: 1}\n");
  EXPECT_NE(overlap.find("/s/faults.yaml:2:"), std::string::npos) << overlap;
  EXPECT_NE(overlap.find("overlaps the fault of depth at line 1"), std::string::npos) << overlap;
  // One after the other is not an overlap; two thrusters at once are not either.
  EXPECT_EQ(error_of("- {device: depth, kind: off, at_s: 5, for_s: 10}\n- {device: depth, kind: off, at_s: 15, for_s: 1}\n"), "");
  EXPECT_EQ(error_of("- {device: thrusters, kind: failed, thruster: 0, at_s: 5}\n"
                     "- {device: thrusters, kind: degraded, thruster: 1, gain: 0.5, at_s: 5}\n"),
            "");
}

// Readings 0, 1, 2, ... at 10 Hz (value = 100 + k), through one fault from 1 s to 2 s; returns
// what came out, as (value, stamp, step at which it came out).
struct Emitted {
  double value;
  std::int64_t stamp_ns;
  int k;
};
std::vector<Emitted> run(const std::string& fault, int n = 30, std::uint64_t seed = 7) {
  ReadingFaults layer(parse(fault), seed);
  std::vector<Emitted> out;
  std::vector<ReadingFaults::Out> o;
  for (int k = 0; k < n; ++k) {
    o.clear();
    const std::int64_t t = static_cast<std::int64_t>(k) * 100'000'000;
    layer.apply(100.0 + k, t, t, o);
    for (const auto& x : o) out.push_back({x.value, x.stamp_ns, k});
  }
  return out;
}
bool in_fault(std::int64_t stamp_ns) { return stamp_ns >= s_to_ns(1.0) && stamp_ns < s_to_ns(2.0); }

TEST(ReadingFaults, OffSilencesExactlyTheInterval) {
  const auto out = run("- {device: depth, kind: off, at_s: 1, for_s: 1}\n");
  ASSERT_EQ(out.size(), 20u);
  for (const auto& e : out) {
    EXPECT_FALSE(in_fault(e.stamp_ns));
    EXPECT_DOUBLE_EQ(e.value, 100.0 + e.k);
  }
}

TEST(ReadingFaults, StuckRepeatsTheLastReadingBeforeIt) {
  const auto out = run("- {device: depth, kind: stuck, at_s: 1, for_s: 1}\n");
  ASSERT_EQ(out.size(), 30u);
  for (const auto& e : out) EXPECT_DOUBLE_EQ(e.value, in_fault(e.stamp_ns) ? 109.0 : 100.0 + e.k) << e.k;
}

TEST(ReadingFaults, BiasDriftAndWrongAreExact) {
  for (const auto& e : run("- {device: depth, kind: bias, at_s: 1, for_s: 1, offset: 2.5}\n")) {
    EXPECT_DOUBLE_EQ(e.value, 100.0 + e.k + (in_fault(e.stamp_ns) ? 2.5 : 0.0)) << e.k;
  }
  for (const auto& e : run("- {device: depth, kind: drift, at_s: 1, for_s: 1, rate_per_s: 3}\n")) {
    EXPECT_NEAR(e.value, 100.0 + e.k + (in_fault(e.stamp_ns) ? 3.0 * (ns_to_s(e.stamp_ns) - 1.0) : 0.0), 1e-12) << e.k;
  }
  for (const auto& e : run("- {device: depth, kind: wrong, at_s: 1, for_s: 1, value: -7}\n")) {
    EXPECT_DOUBLE_EQ(e.value, in_fault(e.stamp_ns) ? -7.0 : 100.0 + e.k) << e.k;
  }
}

TEST(ReadingFaults, GarbageIsNotFiniteInTurn) {
  const auto out = run("- {device: depth, kind: garbage, at_s: 1, for_s: 1}\n");
  ASSERT_EQ(out.size(), 30u);
  int g = 0;
  for (const auto& e : out) {
    if (!in_fault(e.stamp_ns)) continue;
    EXPECT_TRUE(g++ % 2 == 0 ? std::isnan(e.value) : std::isinf(e.value)) << e.k;
  }
  EXPECT_EQ(g, 10);
}

TEST(ReadingFaults, DelayedHoldsEachReadingItsDelayAndKeepsItsStamp) {
  const auto out = run("- {device: depth, kind: delayed, at_s: 1, for_s: 1, delay_s: 0.3}\n");
  ASSERT_EQ(out.size(), 30u) << "nothing lost";
  std::int64_t previous = -1;
  for (const auto& e : out) {
    EXPECT_DOUBLE_EQ(e.value, 100.0 + static_cast<double>(e.stamp_ns / 100'000'000)) << "its own stamp";
    EXPECT_GT(e.stamp_ns, previous) << "in stamp order";
    previous = e.stamp_ns;
    const int measured = static_cast<int>(e.stamp_ns / 100'000'000);
    if (!in_fault(e.stamp_ns)) {
      EXPECT_EQ(e.k, measured);
    } else if (measured <= 16) {
      EXPECT_EQ(e.k, measured + 3) << "0.3 s late";
    } else {
      EXPECT_EQ(e.k, 20) << "held at the end of the fault: out before the first clean reading";
    }
  }
}

TEST(ReadingFaults, NoiseAndIntermittentHaveTheirStatisticsAndRepeatWithTheSeed) {
  const int n = 4000;
  const auto noisy = run("- {device: depth, kind: noise, at_s: 0, sigma: 0.5}\n", n);
  ASSERT_EQ(noisy.size(), static_cast<std::size_t>(n));
  double sum = 0, sum2 = 0;
  for (const auto& e : noisy) sum += e.value - (100.0 + e.k);
  const double mean = sum / n;
  for (const auto& e : noisy) sum2 += std::pow(e.value - (100.0 + e.k) - mean, 2);
  const double sd = std::sqrt(sum2 / (n - 1));
  EXPECT_NEAR(mean, 0.0, 4.5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.5, 4.5 * 0.5 / std::sqrt(2.0 * (n - 1)));
  const auto dropped = run("- {device: depth, kind: intermittent, at_s: 0, probability: 0.3}\n", n);
  const double kept = static_cast<double>(dropped.size()) / n;
  EXPECT_NEAR(kept, 0.7, 4.5 * std::sqrt(0.3 * 0.7 / n));
  const auto again = run("- {device: depth, kind: intermittent, at_s: 0, probability: 0.3}\n", n);
  ASSERT_EQ(again.size(), dropped.size()) << "the same seed, the same drops";
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].stamp_ns, dropped[i].stamp_ns);
  EXPECT_NE(run("- {device: depth, kind: intermittent, at_s: 0, probability: 0.3}\n", n, 8).size(), 0u);
}

TEST(ThrusterFaults, FailedDegradedAndStuckActOnTheirThrusterForTheirInterval) {
  ThrusterFaults layer(parse(
      "- {device: thrusters, kind: failed, thruster: 1, at_s: 1, for_s: 1}\n"
      "- {device: thrusters, kind: degraded, thruster: 0, gain: 0.5, at_s: 1, for_s: 1}\n"
      "- {device: thrusters, kind: stuck, at_s: 3, for_s: 1}\n"));
  EXPECT_EQ(layer.apply({100, 100, 10, 10}, s_to_ns(0.5)), (std::vector<double>{100, 100, 10, 10}));
  EXPECT_EQ(layer.apply({100, 100, 10, 10}, s_to_ns(1.0)), (std::vector<double>{50, 0, 10, 10}));
  EXPECT_EQ(layer.apply({120, 80, 0, 0}, s_to_ns(2.0)), (std::vector<double>{120, 80, 0, 0})) << "cleared on time";
  EXPECT_EQ(layer.apply({60, 60, 5, 5}, s_to_ns(3.5)), (std::vector<double>{120, 80, 0, 0})) << "the last speeds";
  EXPECT_EQ(layer.apply({-60, 60, 5, 5}, s_to_ns(3.9)), (std::vector<double>{120, 80, 0, 0}));
  EXPECT_EQ(layer.apply({-60, 60, 5, 5}, s_to_ns(4.0)), (std::vector<double>{-60, 60, 5, 5}));
}


// Faults that arrive at run time (system/faults, `devre fault`) are checked like the scenario's.
TEST(RunTimeFaults, KindsAndParametersAreCheckedPerDeviceClass) {
  EXPECT_EQ(parse_kind("stuck"), Kind::kStuck);
  EXPECT_EQ(parse_kind("frozen"), std::nullopt);
  EXPECT_EQ(kinds_of(Device::kSwitch), (std::vector<std::string>{"delayed", "intermittent", "off", "stuck", "wrong"}));
  EXPECT_EQ(param_of(Kind::kBias, Device::kReadings), "offset");
  EXPECT_EQ(param_of(Kind::kStuck, Device::kThrusters), "");
  Fault f{"compass1", Kind::kBias, 0, s_to_ns(5.0), 3.0, -1};
  EXPECT_EQ(refusal(f, Device::kReadings), "");
  f.kind = Kind::kFailed;
  EXPECT_NE(refusal(f, Device::kReadings).find("'failed' is not a fault of a sensor's readings"), std::string::npos);
  Fault leak{"leak", Kind::kWrong, 0, kForever, 2.0, -1};
  EXPECT_NE(refusal(leak, Device::kSwitch).find("value 2 outside [0, 1]"), std::string::npos) << refusal(leak, Device::kSwitch);
  leak.kind = Kind::kGarbage;
  EXPECT_NE(refusal(leak, Device::kSwitch).find("not a fault of a switch"), std::string::npos);
  Fault t{"thrusters", Kind::kDegraded, 0, kForever, 0.5, 4};
  EXPECT_NE(refusal(t, Device::kThrusters, 4).find("thruster 4: the vehicle has 4 (0 to 3)"), std::string::npos);
  t.thruster = 3;
  EXPECT_EQ(refusal(t, Device::kThrusters, 4), "");
  Fault empty{"depth", Kind::kOff, s_to_ns(5.0), s_to_ns(5.0), 0, -1};
  EXPECT_EQ(refusal(empty, Device::kReadings), "ends before it starts");
  EXPECT_EQ(refusal(Fault{"sonar", Kind::kOff, 0, kForever, 0, -1}, Device::kNone).rfind("'sonar' has no fault layer", 0), 0u);
  EXPECT_EQ(describe(Fault{"depth", Kind::kBias, s_to_ns(10.0), s_to_ns(20.0), 0.05, -1}), "depth bias offset 0.05 from 10 s to 20 s");
  EXPECT_EQ(describe(Fault{"thrusters", Kind::kFailed, s_to_ns(100.0), kForever, 0, 1}), "thrusters failed (thruster 1) from 100 s");
}

TEST(RunTimeFaults, ANewListKeepsWhatAStuckFaultHoldsAndTheCleanHistory) {
  ReadingFaults r({}, 7);
  std::vector<ReadingFaults::Out> out;
  r.apply(1.0, s_to_ns(1.0), s_to_ns(1.0), out);
  r.replace({Fault{"depth", Kind::kStuck, s_to_ns(2.0), s_to_ns(4.0), 0, -1}});  // injected at run time
  r.apply(2.0, s_to_ns(2.0), s_to_ns(2.0), out);
  r.apply(3.0, s_to_ns(3.0), s_to_ns(3.0), out);
  // Cleared early (devre fault depth clear): the list now ends the fault at 3.5 s.
  r.replace({Fault{"depth", Kind::kStuck, s_to_ns(2.0), s_to_ns(3.5), 0, -1}});
  r.apply(3.4, s_to_ns(3.4), s_to_ns(3.4), out);
  r.apply(3.6, s_to_ns(3.6), s_to_ns(3.6), out);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[1].value, 1.0) << "stuck at the last clean reading";
  EXPECT_EQ(out[2].value, 1.0);
  EXPECT_EQ(out[3].value, 1.0) << "the same fault after a new list holds the same value";
  EXPECT_EQ(out[4].value, 3.6) << "cleared on time";

  ThrusterFaults t;
  EXPECT_EQ(t.apply({10.0, 20.0}, s_to_ns(1.0)), (std::vector<double>{10.0, 20.0}));
  t.replace({Fault{"thrusters", Kind::kStuck, s_to_ns(2.0), kForever, 0, 0}});
  EXPECT_EQ(t.apply({30.0, 40.0}, s_to_ns(2.0)), (std::vector<double>{10.0, 40.0}));
  t.replace({Fault{"thrusters", Kind::kStuck, s_to_ns(2.0), kForever, 0, 0},
             Fault{"thrusters", Kind::kFailed, s_to_ns(3.0), kForever, 0, 1}});
  EXPECT_EQ(t.apply({50.0, 60.0}, s_to_ns(3.0)), (std::vector<double>{10.0, 0.0})) << "the stuck speed kept across lists";
}


TEST(LinkFaults, ASitesLinkIsLostOrDelayedBothWaysByTheSamplesStampAndNothingElse) {
  const auto f = parse(
      "- {device: onboard, kind: delayed, delay_s: 0.5, at_s: 10, until_s: 20}\n"
      "- {device: console, kind: lost, at_s: 30, for_s: 10}\n");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(describe(f[0]), "onboard delayed delay_s 0.5 from 10 s to 20 s");
  EXPECT_NE(error_of("- {device: console, kind: stuck, at_s: 1}\n").find("'stuck' is not a fault of a site's link (allowed: delayed, lost)"),
            std::string::npos);
  EXPECT_NE(error_of("- {device: console, kind: lost, at_s: 1, delay_s: 2}\n").find("delay_s"), std::string::npos);
  EXPECT_NE(error_of("- {device: compass1, kind: lost, at_s: 1}\n").find("'lost' is not a fault of a sensor's readings"),
            std::string::npos);
  EXPECT_NE(error_of("- {device: console, kind: delayed, delay_s: -1, at_s: 1}\n").find("delay_s"), std::string::npos);

  const LinkFaults links(f);
  auto at = [](double s) { return s_to_ns(s); };
  // Within the delayed window, both ways across the onboard site's link, due at stamp + 0.5 s.
  EXPECT_EQ(links.judge("onboard", "simulator", at(12.0)).due_ns, at(12.5));
  EXPECT_EQ(links.judge("simulator", "onboard", at(12.0)).due_ns, at(12.5));
  EXPECT_FALSE(links.judge("simulator", "onboard", at(12.0)).drop);
  // Outside it, within a site, between two other sites, or from outside the lab: at once.
  EXPECT_EQ(links.judge("onboard", "simulator", at(9.99)).due_ns, 0);
  EXPECT_EQ(links.judge("onboard", "simulator", at(20.0)).due_ns, 0) << "until_s is exclusive";
  EXPECT_EQ(links.judge("onboard", "onboard", at(12.0)).fault, nullptr);
  EXPECT_EQ(links.judge("simulator", "console", at(12.0)).fault, nullptr);
  EXPECT_EQ(links.judge("", "onboard", at(12.0)).fault, nullptr);
  // Lost: dropped both ways, by the stamp.
  EXPECT_TRUE(links.judge("simulator", "console", at(30.0)).drop);
  EXPECT_TRUE(links.judge("console", "onboard", at(39.9)).drop);
  EXPECT_FALSE(links.judge("console", "onboard", at(40.0)).drop);
  // A sample from onboard to console while both hold: lost wins over delayed.
  const LinkFaults both({Fault{"onboard", Kind::kDelayed, 0, kForever, 1.0, -1}, Fault{"console", Kind::kLost, 0, kForever, 0, -1}});
  EXPECT_TRUE(both.judge("onboard", "console", at(1.0)).drop);
  EXPECT_EQ(both.judge("onboard", "simulator", at(1.0)).due_ns, at(2.0));
  EXPECT_EQ(refusal(Fault{"console", Kind::kLost, 0, kForever, 0, -1}, Device::kLink), "");
  EXPECT_NE(refusal(Fault{"console", Kind::kLost, 0, kForever, 0, 2}, Device::kLink).find("thruster"), std::string::npos);
}

}  // namespace
}  // namespace devre::faults
