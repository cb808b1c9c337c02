// Crash and restart of every component of experiment 2 (scenarios/virtual_dock.yaml), in real time,
// every component its own process (`devre node --component NAME`), one component killed (-9) per
// run: the others run on; its heartbeat stops (system/health), and where it is critical (the
// scenario's safety rule component_missing: navigation, lowlevel, reactive, execution, thrusters)
// the supervisor goes to EMERGENCY and the propellers stop; restarted, it rejoins (heartbeat and
// ACTIVE) within 3 s and the mission goes on: for a critical one once the operator has reset the
// supervisor (`devre safety reset`), which is accepted as nothing holds any more. What each
// restart means for the mission is in docs/SAFETY.md ("Crash and restart").

#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <memory>
#include <set>

#include "devre/runtime/bus.h"
#include "devre/runtime/scenario.h"
#include "devre/runtime/topics.h"
#include "eventually.h"
#include "process.h"
#include "registry.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
const std::string kScenario = std::string(DEVRE_SOURCE_DIR) + "/scenarios/virtual_dock.yaml";
const std::set<std::string> kCritical{"navigation", "lowlevel", "reactive", "execution", "thrusters"};

// Every process on loopback UDP, without shared memory (DEVRE_SHM=0): a process killed while it
// writes into a reader's shared-memory port can leave that port unusable to every later writer and
// to the reader's restarted successor (Fast DDS 2.9, eProsima/Fast-DDS#5469; seen here as a
// supervisor that never heard four components after the fifth kill). docs/SAFETY.md.
const std::vector<std::string> kEnv{"DEVRE_SHM=0"};

std::unique_ptr<test::Process> start(const std::string& component) {
  return std::make_unique<test::Process>(std::vector<std::string>{DEVRE_EXECUTABLE, "node", "--scenario", kScenario,
                                                                  "--component", component, "--domain", test::domain()},
                                         kEnv);
}

// What the test sees of the run: each component's last heartbeat (when heard, its state), the
// supervisor's level, the newest navigation stamp, the propellers' applied speeds.
struct Watch {
  explicit Watch(Participant& p)
      : health(p.reader(topics::kHealth, 1024)),
        safety(p.reader(topics::kSafetyStatus, 64)),
        nav(p.reader(topics::kNavState, 256)),
        applied(p.reader(topics::kSimThrusters, 256)) {}
  void drain() {
    const auto now = Clock::now();
    for (const auto& h : health.take()) {
      heard[h.header().source_id()] = now;
      // When it became active: heartbeats come once a second, each with the time since.
      active_since[h.header().source_id()] = now - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(h.uptime_s()));
      active[h.header().source_id()] = h.state() == system::STATE_ACTIVE || h.state() == system::STATE_FAULT;
    }
    for (const auto& s : safety.take()) {
      level = s.level();
      trips.clear();
      for (const auto& t : s.trips()) trips += t.rule() + ": " + t.detail() + "; ";
    }
    if (!nav.take().empty()) nav_seen = now;
    for (const auto& a : applied.take()) omega = a.omega_radps();
  }
  bool heard_since(const std::string& c, Clock::time_point t) const {
    const auto it = heard.find(c);
    return it != heard.end() && it->second > t;
  }
  bool propellers_stopped() const {
    return !omega.empty() && std::all_of(omega.begin(), omega.end(), [](double w) { return std::abs(w) < 1e-9; });
  }
  Reader<system::Health> health;
  Reader<safety::SafetyStatus> safety;
  Reader<nav::NavState> nav;
  Reader<sim::AppliedThrusters> applied;
  std::map<std::string, Clock::time_point> heard;
  std::map<std::string, bool> active;
  std::map<std::string, Clock::time_point> active_since;
  int level = -1;
  std::string trips;  // the supervisor's, as last read
  Clock::time_point nav_seen{};
  std::vector<double> omega;
};

TEST(CrashRestart, EveryComponentOfExperiment2KilledAndRestartedRejoinsWithin3s) {
  const auto scenario = Scenario::load(kScenario, builtin_registry());
  std::vector<std::string> names;
  for (const auto& c : scenario->instances()) names.push_back(c.name);
  ASSERT_GE(names.size(), 15u);
  // The test's observer lives through every run and every kill, on UDP too.
  Participant p(std::stoi(test::domain()), "test", Network::kProcess);
  for (const auto& victim : names) {
    SCOPED_TRACE(victim);
    std::map<std::string, std::unique_ptr<test::Process>> procs;
    for (const auto& n : names) procs[n] = start(n);
    Watch w(p);
    // Every component up, the mission under way.
    const auto t_start = Clock::now();
    ASSERT_TRUE(test::eventually(
        [&] {
          w.drain();
          return std::all_of(names.begin(), names.end(), [&](const std::string& n) { return w.heard_since(n, t_start) && w.active[n]; }) &&
                 w.nav_seen > t_start && w.level == safety::SAFETY_OK;
        },
        60s, 20ms))
        << "not every component came up: " << [&] {
             std::string missing;
             for (const auto& n : names) {
               if (!w.heard_since(n, t_start) || !w.active[n]) missing += n + " ";
             }
             return missing + "; level " + std::to_string(w.level) + " (" + w.trips + ")" +
                    (w.nav_seen > t_start ? "" : "; no nav/state");
           }();
    const auto up = Clock::now();
    ASSERT_TRUE(test::eventually([&] { w.drain(); return Clock::now() - up > 2s; }, 5s, 20ms));

    procs[victim]->signal(SIGKILL);
    ASSERT_TRUE(procs[victim]->wait(5s));
    const auto killed = Clock::now();
    // The loss: no heartbeat for 2 s (they come every second), the others heard all along.
    EXPECT_TRUE(test::eventually([&] { w.drain(); return Clock::now() - killed > 2s; }, 5s, 20ms));
    EXPECT_FALSE(w.heard_since(victim, killed + 200ms)) << "a heartbeat after the kill";
    for (const auto& n : names) {
      if (n != victim) {
        EXPECT_TRUE(w.heard_since(n, killed)) << n << " did not run on";
      }
    }
    const bool critical = kCritical.count(victim) > 0;
    if (critical) {
      EXPECT_TRUE(test::eventually([&] { w.drain(); return w.level == safety::SAFETY_EMERGENCY; }, 5s, 20ms))
          << "the supervisor did not react";
    }
    if (victim == "thrusters") {
      // The propellers' own component gone: the dynamics holds the stale command at zero.
      EXPECT_TRUE(test::eventually(
          [&] { return procs["dynamics"]->err().find("no fresh sim/thrusters: propellers held at zero") != std::string::npos; }, 5s,
          20ms))
          << "the propellers turn on";
    } else if (critical || victim == "safety") {
      // EMERGENCY, or the supervisor gone (the thrusters' safety timeout): the propellers stop.
      EXPECT_TRUE(test::eventually([&] { w.drain(); return w.propellers_stopped(); }, 5s, 20ms)) << "the propellers turn on";
    }

    procs[victim] = start(victim);
    const auto restarted = Clock::now();
    const bool rejoined = test::eventually(
        [&] {
          w.drain();
          return w.heard_since(victim, restarted) && w.active[victim];
        },
        10s, 20ms);
    // Rejoined: active again (its participant, readers and writers up), as its first heartbeat
    // says (arrival minus its uptime: the heartbeat's own period is not the component's delay).
    const double took = std::chrono::duration<double>(w.active_since[victim] - restarted).count();
    std::printf("%-12s rejoined %.2f s after its restart (its first heartbeat %.2f s)%s\n", victim.c_str(), took,
                std::chrono::duration<double>(w.heard[victim] - restarted).count(), critical ? " (critical)" : "");
    EXPECT_TRUE(rejoined);
    EXPECT_LT(took, 3.0);
    // The level holds until the operator resets it (a critical component's absence is an
    // EMERGENCY; a sensor navigation left out meanwhile a WARN); once nothing holds, a reset is
    // accepted.
    if (critical) {
      EXPECT_EQ(w.level, safety::SAFETY_EMERGENCY);
    }
    std::string refusal;
    EXPECT_TRUE(test::eventually(
        [&] {
          const auto r = test::run({DEVRE_EXECUTABLE, "safety", "reset", "--domain", test::domain()}, 20s, kEnv);
          refusal = r.err;
          return r.exit_code == 0;
        },
        15s, 200ms))
        << "the reset: " << refusal;
    // The mission goes on: navigation flowing, the supervisor at OK.
    const auto after = Clock::now();
    EXPECT_TRUE(test::eventually([&] { w.drain(); return w.nav_seen > after && w.level == safety::SAFETY_OK; }, 5s, 20ms))
        << "level " << w.level << " (" << w.trips << ")";
    for (auto& [n, proc] : procs) proc->signal(SIGINT);
    for (auto& [n, proc] : procs) {
      EXPECT_TRUE(proc->wait(15s)) << n << " did not stop";
    }
  }
}

}  // namespace
}  // namespace devre
