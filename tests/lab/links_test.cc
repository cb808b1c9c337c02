// Link faults of a lab's sites (devre/runtime/links.h): a site's link `lost` or `delayed` acts on
// every sample between that site and another, both ways, and on nothing within a site or from
// outside the lab. On the bus with real participants; a lab scenario in lockstep
// (tests/data/scenarios/lab_links_lockstep.yaml) against the fault-free lab_depth_lockstep.yaml,
// deterministic; and at run time, in real time, through `devre fault` with the safety
// supervisor's link_lost rule watching (tests/data/scenarios/lab_link_lost.yaml).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "devre/runtime/bus.h"
#include "devre/runtime/links.h"
#include "devre/runtime/topics.h"
#include "devre/units.h"
#include "eventually.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
using faults::Fault;
using faults::Kind;

system::Health heartbeat() {
  system::Health h;
  h.kind("test");
  h.state(system::STATE_ACTIVE);
  return h;
}

std::vector<double> stamps_s(const std::vector<system::Health>& samples) {
  std::vector<double> out;
  for (const auto& s : samples) out.push_back(ns_to_s(s.header().stamp_ns()));
  return out;
}

// Site a hosts the writer and one reader, site b another reader; a tool (no site) a third.
TEST(Links, ALostLinkDropsWhatCrossesItBothWaysAndNothingWithinASiteOrFromOutside) {
  const int domain = std::stoi(test::domain());
  auto links = std::make_shared<LinkFilter>(
      std::map<std::string, std::string, std::less<>>{{"writer_a", "a"}, {"reader_a", "a"}, {"reader_b", "b"}},
      std::vector<Fault>{{"b", Kind::kLost, s_to_ns(1.0), s_to_ns(2.0), 0.0, -1}});
  ManualClock clock(0);
  clock.set_ns(s_to_ns(3.0));
  Participant pa(domain, "writer_a", Network::kLocal, &clock);
  Participant ra(domain, "reader_a", Network::kLocal, &clock);
  Participant rb(domain, "reader_b", Network::kLocal, &clock);
  Participant tool(domain, "tool", Network::kLocal, &clock);
  pa.set_links(links, "a");
  ra.set_links(links, "a");
  rb.set_links(links, "b");
  auto in_a = ra.reader(topics::kHealth, 16);
  auto in_b = rb.reader(topics::kHealth, 16);
  auto in_tool = tool.reader(topics::kHealth, 16);
  auto out = pa.writer(topics::kHealth, {common::SOURCE_VIRTUAL, "writer_a"}, /*tracked=*/false);
  ASSERT_TRUE(test::eventually([&] { return in_a.matched() > 0 && in_b.matched() > 0 && in_tool.matched() > 0; }, 10s));
  for (double t : {0.5, 1.5, 2.5}) {
    auto h = heartbeat();
    out.write_stamped(h, s_to_ns(t));
  }
  std::vector<system::Health> got_a, got_b, got_tool;
  ASSERT_TRUE(test::eventually(
      [&] {
        for (auto& s : in_a.take()) got_a.push_back(s);
        for (auto& s : in_b.take()) got_b.push_back(s);
        for (auto& s : in_tool.take()) got_tool.push_back(s);
        return got_a.size() == 3 && got_tool.size() == 3 && got_b.size() + rb.counters().link_dropped.load() == 3;
      },
      10s));
  EXPECT_EQ(stamps_s(got_b), (std::vector<double>{0.5, 2.5})) << "the sample stamped in [1, 2) s is lost";
  EXPECT_EQ(rb.counters().link_dropped.load(), 1u);
  EXPECT_EQ(stamps_s(got_a), (std::vector<double>{0.5, 1.5, 2.5})) << "within site a nothing is lost";
  EXPECT_EQ(ra.counters().link_dropped.load(), 0u);
  EXPECT_EQ(stamps_s(got_tool), (std::vector<double>{0.5, 1.5, 2.5})) << "a tool is outside the lab's links";

  // The other way: what b writes is lost to a as well.
  auto back = rb.writer(topics::kHealth, {common::SOURCE_VIRTUAL, "reader_b"}, /*tracked=*/false);
  ASSERT_TRUE(test::eventually([&] { return back.matched() >= 3; }, 10s));  // a's, b's own and the tool's readers
  auto h = heartbeat();
  back.write_stamped(h, s_to_ns(1.2));
  ASSERT_TRUE(test::eventually([&] { return ra.counters().link_dropped.load() == 1; }, 10s));
  ASSERT_TRUE(test::eventually([&] { return !in_tool.take().empty(); }, 10s)) << "the tool got b's sample";
  EXPECT_TRUE(in_a.take().empty());
  EXPECT_EQ(links->dropped(), 2u);
}

TEST(Links, ADelayedLinkHoldsEachSampleUntilItsStampPlusTheDelayAndARunTimeListEndsIt) {
  const int domain = std::stoi(test::domain());
  auto links = std::make_shared<LinkFilter>(
      std::map<std::string, std::string, std::less<>>{{"writer_a", "a"}, {"reader_b", "b"}},
      std::vector<Fault>{{"a", Kind::kDelayed, 0, faults::kForever, 1.0, -1}});
  ManualClock clock(0);
  clock.set_ns(s_to_ns(1.0));
  Participant pa(domain, "writer_a", Network::kLocal, &clock);
  Participant rb(domain, "reader_b", Network::kLocal, &clock);
  pa.set_links(links, "a");
  rb.set_links(links, "b");
  auto in_b = rb.reader(topics::kHealth, 16);
  auto out = pa.writer(topics::kHealth, {common::SOURCE_VIRTUAL, "writer_a"}, /*tracked=*/false);
  ASSERT_TRUE(test::eventually([&] { return in_b.matched() > 0; }, 10s));
  auto h = heartbeat();
  out.write_stamped(h, s_to_ns(0.5));
  ASSERT_TRUE(test::eventually([&] { return in_b.received() == 1; }, 10s));
  EXPECT_TRUE(in_b.take().empty()) << "arrived, held until 1.5 s";
  clock.set_ns(s_to_ns(1.4));
  EXPECT_TRUE(in_b.take().empty());
  clock.set_ns(s_to_ns(1.5));
  EXPECT_EQ(stamps_s(in_b.take()), (std::vector<double>{0.5}));
  EXPECT_EQ(rb.counters().link_delayed.load(), 1u);

  // A newer list on system/faults with the delay ended at 2 s: a sample stamped after goes at once.
  system::FaultList list;
  list.header().stamp_ns(1);
  system::FaultEntry e;
  e.device("a");
  e.kind("delayed");
  e.start_ns(0);
  e.end_ns(s_to_ns(2.0));
  e.value(1.0);
  e.thruster(-1);
  list.faults().push_back(e);
  system::FaultEntry other = e;  // a device's fault, not a link's: ignored here
  other.device("depth");
  other.kind("stuck");
  list.faults().push_back(other);
  EXPECT_TRUE(links->follow(list));
  ASSERT_EQ(links->faults().size(), 1u);
  EXPECT_EQ(links->faults().front().end_ns, s_to_ns(2.0));
  EXPECT_FALSE(links->follow(list)) << "the same stamp again changes nothing";
  clock.set_ns(s_to_ns(2.5));
  out.write_stamped(h, s_to_ns(2.2));
  std::vector<system::Health> got;
  ASSERT_TRUE(test::eventually(
      [&] {
        for (auto& s : in_b.take()) got.push_back(s);
        return !got.empty();
      },
      10s));
  EXPECT_EQ(stamps_s(got), (std::vector<double>{2.2}));
  EXPECT_EQ(rb.counters().link_delayed.load(), 1u);

  // A link entry the links cannot take is refused (and the list still replaces the faults).
  list.header().stamp_ns(2);
  list.faults().front().kind("stuck");
  EXPECT_TRUE(links->follow(list));
  EXPECT_TRUE(links->faults().empty());
}

// The rows of a depth log: t_s, depth_sensor_m, setpoint_m, nav_depth_m.
std::vector<std::vector<double>> depth_rows(const std::filesystem::path& csv) { return test::read_numbers(csv, 4); }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Links, InALockstepLabADelayedLinkChangesTheControlAndALostOneLeavesAHoleDeterministically) {
  const std::string data = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/";
  const auto clean_dir = std::filesystem::current_path() / "out/lab_depth_lockstep";
  const auto links_dir = std::filesystem::current_path() / "out/lab_links_lockstep";
  std::filesystem::remove_all(clean_dir);
  auto r = test::run({DEVRE_EXECUTABLE, "run", data + "lab_depth_lockstep.yaml", "--domain", test::domain(), "--duration",
                      "60", "--speed", "max"},
                     120s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto clean = depth_rows(clean_dir / "depth.csv");
  std::string first;
  for (int run = 0; run < 2; ++run) {
    std::filesystem::remove_all(links_dir);
    r = test::run({DEVRE_EXECUTABLE, "run", data + "lab_links_lockstep.yaml", "--domain", test::domain()}, 120s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (run == 0) first = slurp(links_dir / "depth.csv");
  }
  EXPECT_EQ(slurp(links_dir / "depth.csv"), first) << "two lockstep runs with link faults, byte for byte";
  const auto faulted = depth_rows(links_dir / "depth.csv");
  ASSERT_GT(clean.size(), 550u);  // 60 s of a 10 Hz depth sensor

  auto count = [](const std::vector<std::vector<double>>& rows, double from, double to) {
    return std::count_if(rows.begin(), rows.end(), [&](const auto& row) { return row[0] >= from && row[0] < to; });
  };
  // Before the first fault: the fault-free run, sample by sample (the navigation's depth the log
  // pairs with a reading is the newest it has taken, up to a step later: from 9.5 s on it may be
  // one that the delay holds).
  std::size_t i = 0;
  for (; i < clean.size() && clean[i][0] < 10.0; ++i) {
    ASSERT_LT(i, faulted.size());
    for (int c = 0; c < (clean[i][0] < 9.5 ? 4 : 3); ++c) {
      if (std::isnan(clean[i][c])) EXPECT_TRUE(std::isnan(faulted[i][c])) << "row " << i;
      else EXPECT_EQ(clean[i][c], faulted[i][c]) << "row " << i << " column " << c;
    }
  }
  EXPECT_GT(i, 90u);
  // The onboard link delayed 0.5 s from 10 s: the control loop sees old readings, so the depth
  // the simulator's sensor reads departs from the fault-free run's; nothing is lost.
  double largest = 0.0;
  for (std::size_t k = i; k < clean.size() && k < faulted.size() && clean[k][0] < 30.0; ++k) {
    largest = std::max(largest, std::abs(clean[k][1] - faulted[k][1]));
  }
  EXPECT_GT(largest, 0.05) << "a 0.5 s delay on the onboard link changed nothing";
  EXPECT_EQ(count(faulted, 0.0, 30.0), count(clean, 0.0, 30.0));
  // The console link lost from 30 s to 40 s: the depth log there has no reading stamped in it,
  // and every one after.
  EXPECT_EQ(count(faulted, 30.0, 40.0), 0);
  EXPECT_GE(count(clean, 30.0, 40.0), 99);
  EXPECT_EQ(count(faulted, 40.0, 60.0), count(clean, 40.0, 60.0));
}

test::Result devre(std::vector<std::string> args) { return test::devre_on_run(std::move(args)); }

// Real time: `devre fault console lost --for 5` cuts the console site off; the supervisor onboard
// misses the depth log's heartbeat and warns (link_lost, 2 s), while the test, outside the lab,
// still hears it; the depth log counts what it lost; the link comes back on time.
TEST(Links, AtRunTimeALostSurfaceLinkTripsTheSupervisorsLinkLostRule) {
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/lab_link_lost.yaml";
  test::Process run({DEVRE_EXECUTABLE, "run", scenario, "--domain", test::domain(), "--duration", "60"});
  Participant p(std::stoi(test::domain()), "test", Network::kLocal);
  auto status = p.reader(topics::kSafetyStatus, 64);
  auto health = p.reader(topics::kHealth, 512);
  std::optional<system::Health> depth_log;
  ASSERT_TRUE(test::eventually(
      [&] {
        for (auto& h : health.take()) {
          if (h.header().source_id() == "depth_log") depth_log = h;
        }
        for (const auto& s : status.take()) (void)s;
        return depth_log && status.latest();
      },
      30s))
      << run.err();
  EXPECT_EQ(depth_log->site(), "console");
  EXPECT_EQ(status.latest()->level(), safety::SAFETY_OK);

  // What a link cannot take is refused; an unknown device names the sites.
  auto r = devre({"fault", "console", "stuck"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'stuck' is not a fault of a site's link (allowed: delayed, lost)"), std::string::npos) << r.err;
  r = devre({"fault", "consol", "lost"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("console (site)"), std::string::npos) << r.err;

  r = devre({"fault", "console", "lost", "--for", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("console lost from"), std::string::npos) << r.out;
  const auto cut = std::chrono::steady_clock::now();  // after the CLI returned
  // The supervisor warns, naming the silent component, 2 s (after_s) into the silence.
  std::optional<safety::SafetyStatus> warned;
  std::uint64_t heard_during = 0;
  ASSERT_TRUE(test::eventually(
      [&] {
        for (auto& h : health.take()) {
          if (h.header().source_id() == "depth_log") {
            ++heard_during;
            depth_log = h;
          }
        }
        for (auto& s : status.take()) {
          if (s.level() == safety::SAFETY_WARN) warned = s;
        }
        return warned.has_value();
      },
      15s))
      << run.err();
  // On the run's clock: the fault from the time `devre fault` printed, the trip 2 s (after_s) after
  // the last heartbeat that got through, which came up to 1 s (the heartbeat period) before the fault.
  std::smatch from;
  ASSERT_TRUE(std::regex_search(r.out, from, std::regex(R"(from ([0-9.]+) s)"))) << r.out;
  const double fault_s = std::stod(from[1]);
  std::string tripped;
  double trip_s = -1.0;
  for (const auto& t : warned->trips()) {
    tripped += t.rule() + ";";
    if (t.rule() == "link_lost") trip_s = ns_to_s(t.since_ns());
  }
  EXPECT_NE(tripped.find("link_lost"), std::string::npos) << tripped;
  EXPECT_GE(trip_s - fault_s, 2.0 - 1.0 - 0.1) << "after_s of silence, less a heartbeat period";
  EXPECT_LE(trip_s - fault_s, 2.0 + 0.1 + 1.0) << "after_s, the supervisor's period, and slack for a busy machine";
  std::cout << "measured: link_lost tripped " << trip_s - fault_s << " s after the cut\n";
  EXPECT_GE(heard_during, 1u) << "outside the lab, the test still hears the depth log";
  // The link returns after 5 s: the depth log hears the depth sensor again, and counts what it lost.
  ASSERT_TRUE(test::eventually(
      [&] {
        for (auto& h : health.take()) {
          if (h.header().source_id() == "depth_log") depth_log = h;
        }
        return std::chrono::steady_clock::now() - cut > 7s && depth_log->link_dropped() > 0;
      },
      20s));
  const auto dropped = depth_log->link_dropped();
  EXPECT_GE(dropped, 40u) << "5 s of a 10 Hz depth sensor, the heartbeats besides";
  const auto in_then = depth_log->samples_in();
  ASSERT_TRUE(test::eventually(
      [&] {
        for (auto& h : health.take()) {
          if (h.header().source_id() == "depth_log") depth_log = h;
        }
        return depth_log->samples_in() > in_then + 5;
      },
      10s))
      << "the link is back";
  EXPECT_EQ(depth_log->link_dropped(), dropped) << "nothing lost once the fault ended";
  run.signal(SIGINT);
  ASSERT_TRUE(run.wait(20s));
  EXPECT_EQ(run.exit_code(), 0) << run.err();
  EXPECT_NE(run.err().find("links: faults now console lost"), std::string::npos) << run.err();
}

}  // namespace
}  // namespace devre
