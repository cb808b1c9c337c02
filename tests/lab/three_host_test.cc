// A lab of three machines, for real: three network namespaces (onboard, simulator, console), each
// with its own address (10.213.0.0/24), its own loopback and its own /dev/shm, joined by veth
// pairs to a bridge in a fourth namespace; every site a `devre node` on the lab network profile
// (multicast discovery). The test builds the network and removes it; nothing leaves the machine.
// It needs root (network namespaces); where it cannot build them it says so and ctest reports it
// skipped (exit 77).
// - Experiment 1 in lockstep across the three hosts gives the one-process run's depth.csv,
//   byte for byte, each depth held; and so it does with multicast blocked at the switch, through
//   the primary discovery server alone, the backup alone, and initial peers (DEVRE_PEERS).
// - In real time, scenarios/lab_depth.yaml: each of the four depths reached and held.
// - In real time: the console's link cut for 10 s at the bridge; the vehicle holds its depth
//   meanwhile (the onboard control never depends on the surface), the console's data resumes
//   within 5 s of the link's return, and the console's monitor reports the silence in its health.
// - The onboard site killed with SIGKILL: the thrusters stop within the safety deadline (250 ms);
//   restarted, its control is back on actuators/thrusters within 3 s.
// - Both again without multicast, through a discovery server in the simulator's host.
// - A fleet over four hosts (two onboard computers, the simulator, the console): lockstep gives
//   the one-process run's every vehicle state, byte for byte.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>
#include <tuple>

#include "devre/runtime/topics.h"
#include "process.h"

namespace devre {
namespace {

using namespace std::chrono_literals;

const std::string kNetnsScenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/lab_depth_netns.yaml";
const std::string kLockstepScenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/lab_depth_lockstep.yaml";
const char* const kSites[] = {"onboard", "simulator", "console"};
const std::string kNav(topics::kNavState.info.name), kHealth(topics::kHealth.info.name),
    kThrusters(topics::kThrusterCommand.info.name);

std::int64_t epoch_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The hosts (by default the three of kSites) and their switch. Names carry the test's pid so that
// runs never collide.
class Lab {
 public:
  explicit Lab(std::vector<std::string> sites = {std::begin(kSites), std::end(kSites)})
      : prefix_("dv" + std::to_string(::getpid() % 100000)), sites_(std::move(sites)) {}
  ~Lab() { down(); }

  // Builds the network (multicast passing the switch, or not);
  // returns why not, or "" when it is up.
  std::string up(bool multicast = true) {
    if (::geteuid() != 0) return "needs root (network namespaces)";
    if (!ip({"netns", "add", ns("br")})) return "cannot create a network namespace (" + last_ + ")";
    built_ = true;
    for (const auto& cmd : std::vector<std::vector<std::string>>{
             {"-n", ns("br"), "link", "add", "br0", "type", "bridge"},
             {"-n", ns("br"), "link", "set", "br0", "type", "bridge", "mcast_snooping", "0"},
             {"-n", ns("br"), "link", "set", "br0", "up"}}) {
      if (!ip(cmd)) return last_;
    }
    int i = 1;
    for (const auto& site : sites_) {
      const std::string n = ns(site), a = prefix_ + "-" + std::to_string(i), b = a + "b";
      for (const auto& cmd : std::vector<std::vector<std::string>>{
               {"netns", "add", n},
               {"link", "add", a, "type", "veth", "peer", "name", b},
               {"link", "set", a, "netns", n},
               {"link", "set", b, "netns", ns("br")},
               {"-n", ns("br"), "link", "set", b, "master", "br0"},
               {"-n", ns("br"), "link", "set", b, "up"},
               {"-n", n, "link", "set", "lo", "up"},
               {"-n", n, "link", "set", a, "name", "eth0"},
               {"-n", n, "addr", "add", "10.213.0." + std::to_string(i) + "/24", "dev", "eth0"},
               {"-n", n, "link", "set", "eth0", "up"}}) {
        if (!ip(cmd)) return last_;
      }
      if (!ip({"-n", n, "route", "add", "224.0.0.0/4", "dev", "eth0"})) return last_;
      // Multicast disabled at the switch: with snooping off every multicast frame is "unknown",
      // and a port that does not flood unknown multicast passes none (checked: without a
      // discovery server the sites never find each other then).
      if (!multicast && !ip({"-n", ns("br"), "link", "set", "dev", b, "type", "bridge_slave", "mcast_flood", "off"})) {
        return last_;
      }
      ++i;
    }
    return "";
  }

  // The link of `site` at the switch: the cable pulled or put back.
  void link(const std::string& site, bool up) {
    const int i = index(site);
    ASSERT_TRUE(ip({"-n", ns("br"), "link", "set", prefix_ + "-" + std::to_string(i) + "b", up ? "up" : "down"})) << last_;
  }

  // `devre node` of one site inside its host: a mount namespace with its own /dev/shm and its own
  // host name, as on a machine of its own.
  std::unique_ptr<test::Process> site(const std::string& site, const std::string& scenario, const std::string& extra,
                                     std::vector<std::string> env = {}) {
    const std::string cmd = "mount -t tmpfs tmpfs /dev/shm && hostname " + site + " && exec " + DEVRE_EXECUTABLE +
                            " node --scenario " + scenario + " --site " + site + " --domain " + test::domain() +
                            " --network lab " + extra;
    return std::make_unique<test::Process>(
        std::vector<std::string>{"/usr/sbin/ip", "netns", "exec", ns(site), "unshare", "-m", "-u", "sh", "-c", cmd},
        std::move(env));
  }

  // A Fast DDS discovery server (fastdds-tools) in `site`'s host: its binary itself, not the
  // `fastdds discovery` wrapper, a Python script whose server child outlived the wrapper's kill
  // (three servers left running after every run of this test).
  std::unique_ptr<test::Process> discovery_server(const std::string& site, int id, const std::string& address) {
    return std::make_unique<test::Process>(std::vector<std::string>{"/usr/sbin/ip", "netns", "exec", ns(site),
                                                                    "/usr/bin/fast-discovery-server", "-i",
                                                                    std::to_string(id), "-l", address, "-p", "11811"});
  }

  std::string ns(const std::string& site) const { return prefix_ + "-" + site; }
  int index(const std::string& site) const {
    return static_cast<int>(std::find(sites_.begin(), sites_.end(), site) - sites_.begin()) + 1;
  }
  std::string address(const std::string& site) const { return "10.213.0." + std::to_string(index(site)); }

 private:
  bool ip(std::vector<std::string> args) {
    args.insert(args.begin(), "/usr/sbin/ip");
    const auto r = test::run(args, 10s);
    last_ = "ip " + args[1] + " ...: " + r.err;
    return r.exit_code == 0;
  }
  void down() {
    if (!built_) return;
    for (const auto& s : sites_) test::run({"/usr/sbin/ip", "netns", "del", ns(s)}, 10s);
    test::run({"/usr/sbin/ip", "netns", "del", ns("br")}, 10s);
  }

  std::string prefix_;
  std::vector<std::string> sites_;
  std::string last_;
  bool built_ = false;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Experiment 1 in lockstep, one site per host (with `env`); the console's depth.csv.
std::string lockstep_over(Lab& lab, const std::vector<std::string>& env = {}) {
  const std::filesystem::path out = "out/lab_depth_lockstep";
  std::filesystem::remove_all(out);
  std::vector<std::unique_ptr<test::Process>> sites;
  for (const char* s : kSites) sites.push_back(lab.site(s, kLockstepScenario, "--clock lockstep", env));
  for (auto& p : sites) {
    EXPECT_TRUE(p->wait(120s));
    EXPECT_EQ(p->exit_code(), 0) << p->err();
  }
  return slurp(out / "depth.csv");
}

// The same scenario in one process on this machine.
std::string lockstep_here() {
  const std::filesystem::path out = "out/lab_depth_lockstep";
  std::filesystem::remove_all(out);
  const auto one = test::run({DEVRE_EXECUTABLE, "run", kLockstepScenario, "--domain", test::domain(), "--clock", "lockstep",
                              "--speed", "max"},
                             60s);
  EXPECT_EQ(one.exit_code, 0) << one.err;
  return slurp(out / "depth.csv");
}

// Where the lab cannot be built at all (not root, no network namespaces), the whole test exits
// with 77 before any case runs, which ctest reports as skipped (SKIP_RETURN_CODE), not passed.
class LabAvailable : public ::testing::Environment {
 public:
  void SetUp() override {
    Lab probe;
    if (const auto why = probe.up(); !why.empty()) {
      std::printf("three-host lab: %s: skipped\n", why.c_str());
      std::fflush(stdout);
      std::_Exit(77);
    }
  }
};
[[maybe_unused]] ::testing::Environment* const kLabAvailable = ::testing::AddGlobalTestEnvironment(new LabAvailable);

TEST(ThreeHosts, LockstepExperimentOneGivesTheOneProcessResult) {
  Lab lab;
  if (const auto why = lab.up(); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  const std::string over = lockstep_over(lab);
  ASSERT_GT(over.size(), 20000u);
  // Each depth (1, 3, 4, 1 m, 40 s each) reached and held: the last 10 s of each within 0.2 m.
  std::stringstream rows(over);
  std::string line;
  std::getline(rows, line);
  int held = 0;
  while (std::getline(rows, line)) {
    double t = 0, sensor = 0, setpoint = 0, nav = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &sensor, &setpoint, &nav) != 4) continue;
    const double into = std::fmod(t, 40.0);
    if (into < 30.0 || into >= 39.5) continue;
    EXPECT_LT(std::abs(nav - setpoint), 0.2) << line;
    ++held;
  }
  EXPECT_GT(held, 4 * 90) << "10 Hz rows over 9.5 s of each of the four depths";
  EXPECT_EQ(lockstep_here(), over) << "three hosts and one process, byte for byte";
}

// A lab of a fleet: two onboard computers (each vehicle's control), the simulator (both vehicles'
// dynamics, propellers and sensors, the acoustic channel) and the console (the fleet's record), a
// host each. In lockstep the four hosts give the one-process run's every state of both vehicles
// (truth.csv) byte for byte, each vehicle at its own depth.
TEST(FourHosts, AFleetOverTwoOnboardComputersTheSimulatorAndTheConsoleGivesTheOneProcessResult) {
  const std::vector<std::string> hosts{"onboard-alpha", "onboard-bravo", "simulator", "console"};
  Lab lab(hosts);
  if (const auto why = lab.up(); !why.empty()) GTEST_SKIP() << "four-host lab: " << why;
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/fleet_lab.yaml";
  const std::filesystem::path out = "out/fleet_lab";
  std::filesystem::remove_all(out);
  std::vector<std::unique_ptr<test::Process>> sites;
  for (const auto& s : hosts) sites.push_back(lab.site(s, scenario, "--clock lockstep"));
  for (auto& p : sites) {
    EXPECT_TRUE(p->wait(120s));
    EXPECT_EQ(p->exit_code(), 0) << p->err();
  }
  const std::string over = slurp(out / "truth.csv");
  ASSERT_GT(over.size(), 50000u);
  // Each vehicle at its depth over the last 10 s (alpha 2 m, bravo 4 m), where it started.
  std::stringstream rows(over);
  std::string line;
  std::getline(rows, line);
  std::map<std::string, int> held;
  while (std::getline(rows, line)) {
    double t = 0, x = 0, y = 0, z = 0;
    char vehicle[16] = {};
    if (std::sscanf(line.c_str(), "%lf,%15[^,],%lf,%lf,%lf", &t, vehicle, &x, &y, &z) != 5 || t < 30.0) continue;
    const std::string v(vehicle);
    EXPECT_NEAR(z, v == "alpha" ? 2.0 : 4.0, 0.2) << line;
    ++held[v];
  }
  EXPECT_GT(held["alpha"], 400);
  EXPECT_GT(held["bravo"], 400);
  // The same scenario in one process on this machine.
  std::filesystem::remove_all(out);
  const auto one = test::run({DEVRE_EXECUTABLE, "run", scenario, "--domain", test::domain(), "--clock", "lockstep"}, 60s);
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(slurp(out / "truth.csv"), over) << "four hosts and one process, byte for byte";
}

// With DDS-Security (docs/SECURITY.md): every site's participants authenticate with their own
// identity from one keystore, everything on the lab network encrypted, discovery by unicast to
// the lab's machines (a secured lab's: DEVRE_PEERS); experiment 1 in lockstep over the three
// hosts gives the plain one-process result, byte for byte.
TEST(ThreeHosts, SecuredLockstepExperimentOneGivesThePlainResult) {
  Lab lab;
  if (const auto why = lab.up(); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  const std::filesystem::path keys = std::filesystem::absolute("three_host_keys");
  std::filesystem::remove_all(keys);
  auto r = test::run({DEVRE_EXECUTABLE, "security", "init", keys.string()}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run({DEVRE_EXECUTABLE, "security", "add", keys.string(), "--scenario", kLockstepScenario}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string secured =
      lockstep_over(lab, {"DEVRE_SECURITY_KEYSTORE=" + keys.string(), "DEVRE_PEERS=10.213.0.1,10.213.0.2,10.213.0.3"});
  ASSERT_GT(secured.size(), 20000u);
  EXPECT_EQ(secured, lockstep_here()) << "secured over three hosts and plain in one process";
}

// Without multicast (the switch passes none), through discovery servers, the primary in the
// simulator's host and a backup in the console's: experiment 1 in lockstep gives the one-process
// result with only the primary up, and again with only the backup up.
TEST(ThreeHosts, WithoutMulticastThroughADiscoveryServerAndItsBackup) {
  Lab lab;
  if (const auto why = lab.up(/*multicast=*/false); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  if (!std::filesystem::exists("/usr/bin/fast-discovery-server")) GTEST_SKIP() << "fastdds-tools missing";
  const std::vector<std::string> env{"ROS_DISCOVERY_SERVER=10.213.0.2:11811;10.213.0.3:11811"};
  const std::string here = lockstep_here();
  ASSERT_GT(here.size(), 20000u);
  for (const auto& [site, id, address] : {std::tuple{"simulator", 0, "10.213.0.2"}, std::tuple{"console", 1, "10.213.0.3"}}) {
    SCOPED_TRACE(std::string("only the server in the ") + site + "'s host");
    auto server = lab.discovery_server(site, id, address);
    std::this_thread::sleep_for(1s);
    ASSERT_TRUE(server->running()) << server->err();
    EXPECT_EQ(lockstep_over(lab, env), here);
    server->signal(SIGTERM);
    ASSERT_TRUE(server->wait(5s));
  }
}

// Without multicast and without a server: initial peers (DEVRE_PEERS), every host listed.
TEST(ThreeHosts, WithoutMulticastThroughInitialPeers) {
  Lab lab;
  if (const auto why = lab.up(/*multicast=*/false); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  const std::string over = lockstep_over(lab, {"DEVRE_PEERS=10.213.0.1,10.213.0.2,10.213.0.3"});
  ASSERT_GT(over.size(), 20000u);
  EXPECT_EQ(lockstep_here(), over);
}

// A recording's topic as (stamp, JSON line) pairs.
// A recording's samples of one topic: (header stamp, the JSON line, which also has log_time_ns:
// when the recorder received it).
std::vector<std::pair<std::int64_t, std::string>> messages(const std::string& file, const std::string& topic) {
  const auto r = test::run({DEVRE_EXECUTABLE, "export", file, "--topic", topic, "--json"}, 60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::pair<std::int64_t, std::string>> out;
  std::stringstream in(r.out);
  std::string line;
  const std::regex stamp(R"("stamp_ns":(\d+))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, stamp)) out.emplace_back(std::stoll(m[1]), line);
  }
  return out;
}

double number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\":(-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}

// The real-time run with the cut link and the killed onboard site; `env` for every site, each
// on its lab interface only when `interface`.
void cut_and_kill(Lab& lab, const std::vector<std::string>& env, bool interface) {
  const std::filesystem::path out = "out/lab_netns";
  std::filesystem::remove_all(out);
  std::map<std::string, std::unique_ptr<test::Process>> sites;
  // Each site's participants on its lab interface only (DEVRE_INTERFACE), as on a machine with
  // several networks.
  auto start = [&](const std::string& s) {
    auto e = env;
    if (interface) e.push_back("DEVRE_INTERFACE=" + lab.address(s));
    return lab.site(s, kNetnsScenario, "", e);
  };
  for (const char* s : {"simulator", "onboard", "console"}) sites[s] = start(s);
  std::this_thread::sleep_for(20s);  // discovery, and the dive to 1 m (the vehicle settles in about 15 s)

  // From the console's host, `devre topics` says where each writer and reader runs. (Not through a
  // discovery server: Fast DDS 2.9's servers tell a client only of the endpoints that match its
  // own, and the tool has none.)
  if (interface) {
  // (In the console site's own namespaces: its network, and the /dev/shm its participants share.)
  const auto topics = test::run({"/usr/bin/nsenter", "-t", std::to_string(sites["console"]->pid()), "-m", "-n", "-u",
                                 DEVRE_EXECUTABLE, "topics", "--wait", "3", "--network", "lab", "--domain", test::domain()},
                                20s, env);
  EXPECT_EQ(topics.exit_code, 0) << topics.err;
  std::string nav_row;
  std::stringstream rows(topics.out);
  for (std::string line; std::getline(rows, line);) {
    if (line.rfind(kNav + " ", 0) == 0) nav_row = line;
  }
  EXPECT_NE(nav_row.find("navigation@onboard"), std::string::npos) << topics.out;
  EXPECT_NE(nav_row.find("depth_log@console"), std::string::npos) << nav_row;
  EXPECT_NE(nav_row.find("vehicle_log@simulator"), std::string::npos) << nav_row;
  }

  // The link is down once `ip` has returned, which on a loaded machine can take a while: what
  // crossed before that is no crossing of a cut link.
  const std::int64_t cutting = epoch_ns();
  lab.link("console", false);
  const std::int64_t cut = epoch_ns();
  std::printf("the link went down %.3f s after the command\n", (cut - cutting) / 1e9);
  std::this_thread::sleep_for(10s);
  const std::int64_t restored = epoch_ns();
  lab.link("console", true);
  std::this_thread::sleep_for(8s);

  const std::int64_t killed = epoch_ns();
  sites["onboard"]->signal(SIGKILL);
  ASSERT_TRUE(sites["onboard"]->wait(5s));
  std::this_thread::sleep_for(2s);
  const std::int64_t restarted = epoch_ns();
  sites["onboard"] = start("onboard");
  std::this_thread::sleep_for(8s);
  for (auto& [name, p] : sites) p->signal(SIGINT);
  for (auto& [name, p] : sites) {
    ASSERT_TRUE(p->wait(20s)) << name;
    EXPECT_EQ(p->exit_code(), 0) << name << ": " << p->err();
  }

  const std::string console = (out / "console.mcap").string(), simulator = (out / "simulator.mcap").string();
  // During the cut, seen from the vehicle's side: navigation holds 1 m.
  const auto nav_sim = messages(simulator, kNav);
  int during = 0;
  double worst = 0;
  for (const auto& [stamp, json] : nav_sim) {
    if (stamp < cutting || stamp > restored) continue;
    ++during;
    worst = std::max(worst, std::abs(number(json, "depth_m") - 1.0));
  }
  EXPECT_GT(during, 150) << "20 Hz for 10 s";
  EXPECT_LT(worst, 0.2) << "the vehicle kept its depth while the console was cut off";
  std::printf("during the cut: %d nav/state samples on the vehicle's side, worst depth error %.3f m\n", during, worst);

  // The console: nothing from the vehicle arrives during the cut, data again within 5 s of the
  // return. Judged by arrival (the recorder's log time), not by stamp: what the network held for
  // an unreachable neighbour (the kernel queues a few packets while it asks for the address) is
  // delivered once the link is back, late and with its own stamps; nav/state keeps only its last
  // sample (state profile, keep last 1), so DDS repairs nothing older. The console then has those
  // few stale samples, in order, before the fresh ones (19 in the run issue 28 quotes).
  const auto nav_console = messages(console, kNav);
  ASSERT_FALSE(nav_console.empty());
  std::int64_t first_after = 0, previous = 0;
  int inside = 0, late = 0;
  for (const auto& [stamp, json] : nav_console) {
    const auto arrived = static_cast<std::int64_t>(number(json, "log_time_ns"));
    if (arrived > cut + 500'000'000 && arrived < restored) ++inside;
    if (stamp > cut + 500'000'000 && stamp < restored && arrived >= restored) ++late;
    EXPECT_GE(stamp, previous) << "in stamp order";
    previous = stamp;
    if (stamp >= restored && first_after == 0) first_after = stamp;
  }
  EXPECT_EQ(inside, 0) << "nothing crossed a cut link";
  EXPECT_LE(late, 60) << "stamped during the cut, delivered after it: what a neighbour queue holds, never the cut's 200";
  std::printf("console: %d samples stamped during the cut arrived after it\n", late);
  ASSERT_GT(first_after, 0);
  EXPECT_LT(first_after - restored, 5'000'000'000) << "data resumes within 5 s";
  std::printf("console: nav/state again %.2f s after the link came back\n", (first_after - restored) / 1e9);

  // The gap is reported: the console's monitor goes to FAULT naming a silent component.
  bool reported = false;
  for (const auto& [stamp, json] : messages(console, kHealth)) {
    if (json.find("\"source_id\":\"monitor\"") == std::string::npos || stamp < cut || stamp > restored + 5'000'000'000) continue;
    if (json.find("\"state\":\"STATE_FAULT\"") != std::string::npos) reported = true;
  }
  EXPECT_TRUE(reported) << "the console's monitor reports the silence in its health";

  // The onboard computer killed: the thrusters stop (FAULT, set points to zero) within the
  // deadline; restarted, lowlevel's set points are back within 3 s.
  std::int64_t stop_at = 0;
  for (const auto& [stamp, json] : messages(simulator, kHealth)) {
    if (stamp < killed || json.find("\"source_id\":\"thrusters\"") == std::string::npos) continue;
    if (json.find("\"state\":\"STATE_FAULT\"") != std::string::npos) {
      stop_at = stamp;
      break;
    }
  }
  ASSERT_GT(stop_at, 0) << "the thrusters never reported the silence";
  EXPECT_LT(stop_at - killed, 400'000'000) << "deadline 250 ms, its detection and the heartbeat";
  std::printf("onboard killed: thrusters stopped after %.0f ms\n", (stop_at - killed) / 1e6);
  std::int64_t back_at = 0;
  for (const auto& [stamp, json] : messages(simulator, kThrusters)) {
    if (stamp > restarted) {
      back_at = stamp;
      break;
    }
  }
  ASSERT_GT(back_at, 0) << "control never came back";
  EXPECT_LT(back_at - restarted, 3'000'000'000) << "control resumes within 3 s of the restart";
  std::printf("onboard restarted: set points again after %.2f s\n", (back_at - restarted) / 1e9);
}

TEST(ThreeHosts, ACutSurfaceLinkAndAKilledOnboardComputer) {
  Lab lab;
  if (const auto why = lab.up(); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  cut_and_kill(lab, {}, /*interface=*/true);
}

// The same without multicast, through a discovery server in the simulator's host.
TEST(ThreeHosts, ACutSurfaceLinkAndAKilledOnboardComputerThroughADiscoveryServer) {
  Lab lab;
  if (const auto why = lab.up(/*multicast=*/false); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  if (!std::filesystem::exists("/usr/bin/fast-discovery-server")) GTEST_SKIP() << "fastdds-tools missing";
  auto server = lab.discovery_server("simulator", 0, "10.213.0.2");
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(server->running()) << server->err();
  cut_and_kill(lab, {"ROS_DISCOVERY_SERVER=10.213.0.2:11811"}, /*interface=*/false);
  server->signal(SIGTERM);
}

// Experiment 1 in real time over the three hosts (scenarios/lab_depth.yaml as a lab runs it):
// each depth (1, 3, 4, 1 m, 40 s each) reached and held, within 0.2 m from 30 s into it to 1.5 s
// before the next (the sites' clocks start up to a second apart).
TEST(ThreeHosts, RealTimeExperimentOneHoldsEachDepth) {
  Lab lab;
  if (const auto why = lab.up(); !why.empty()) GTEST_SKIP() << "three-host lab: " << why;
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/scenarios/lab_depth.yaml";
  const std::filesystem::path out = "out/lab_depth";
  std::filesystem::remove_all(out);
  std::vector<std::unique_ptr<test::Process>> sites;
  for (const char* s : {"simulator", "onboard", "console"}) sites.push_back(lab.site(s, scenario, "--duration 163"));
  for (auto& p : sites) {
    ASSERT_TRUE(p->wait(200s));
    EXPECT_EQ(p->exit_code(), 0) << p->err();
  }
  std::stringstream rows(slurp(out / "depth.csv"));
  std::string line;
  std::getline(rows, line);
  int held = 0;
  double worst = 0;
  while (std::getline(rows, line)) {
    double t = 0, sensor = 0, setpoint = 0, nav = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &sensor, &setpoint, &nav) != 4 || t >= 160.0) continue;
    const double into = std::fmod(t, 40.0);
    if (into < 30.0 || into >= 38.5) continue;  // the sites start up to a second apart
    worst = std::max(worst, std::abs(nav - setpoint));
    ++held;
  }
  EXPECT_GT(held, 4 * 80) << "10 Hz rows over 8.5 s of each of the four depths";
  EXPECT_LT(worst, 0.2) << "each depth held from 30 s into its 40";
  std::printf("real time over three hosts: worst depth error %.3f m from 30 s into each depth\n", worst);
}

}  // namespace
}  // namespace devre
