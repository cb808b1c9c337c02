// The vehicle emulator without DDS, on real pseudo-terminals: its sensors speak NMEA with the
// truth plus their noise; its thruster board answers command frames, says ten times a second
// whether its watchdog holds the propellers, and stops them when the frames stop.

#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include "dynamics/vehicle_params.h"
#include "eventually.h"
#include "hardware/emulator.h"
#include "sensors/table1.h"

namespace devre::hardware {
namespace {

using namespace std::chrono_literals;

std::string port(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("devre-emu-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return (d / name).string();
}

EmulatorOptions options() {
  EmulatorOptions o;
  o.vehicle = dynamics::load_vehicle_file(std::string(DEVRE_SOURCE_DIR) + "/scenarios/vehicles/garbi.yaml");
  EmulatedSensor c;
  c.name = "compass1";
  c.kind = DeviceKind::kCompass;
  c.driver.link.port = port("compass1");
  c.driver.sentence = "HDT";
  c.error_mean = table1::kCompass1.mean;
  c.error_sigma = table1::kCompass1.sigma;
  o.sensors.push_back(c);
  DriverConfig t;
  t.link.port = port("thrusters");
  t.watchdog_s = 0.3;
  o.thrusters = t;
  o.seed = 42;
  return o;
}

// Advances the emulator in real time on its own thread.
struct Running {
  explicit Running(EmulatorOptions o) : emulator(std::move(o)) {
    thread = std::thread([this] {
      while (!stop) {
        std::this_thread::sleep_for(10ms);
        std::lock_guard<std::mutex> lock(mutex);
        emulator.advance(0.01);
      }
    });
  }
  ~Running() {
    stop = true;
    thread.join();
  }
  template <typename F>
  auto with(F&& f) {
    std::lock_guard<std::mutex> lock(mutex);
    return f(emulator);
  }
  Emulator emulator;
  std::mutex mutex;
  std::atomic<bool> stop{false};
  std::thread thread;
};

TEST(Emulator, TheCompassSaysTheTruthPlusItsTable1Noise) {
  Running run(options());
  std::vector<double> headings;
  std::mutex m;
  DriverConfig cfg;
  cfg.sentence = "HDT";
  DeviceLink link({port("compass1"), 4800, 0.05}, sensor_decoder(DeviceKind::kCompass, cfg, [&](double v) {
                    std::lock_guard<std::mutex> lock(m);
                    headings.push_back(v);
                  }));
  link.start();
  ASSERT_TRUE(test::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return headings.size() >= 100;
      },
      20s));
  // The vehicle at rest heading north: readings are the compass error, wrapped to [0, 360).
  std::lock_guard<std::mutex> lock(m);
  double sum = 0, sum2 = 0;
  for (double h : headings) {
    const double e = h > 180 ? h - 360 : h;
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(headings.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Mean within 4 standard errors of Table 1's; the sd within 20% (n >= 100, 0.1 deg rounding).
  EXPECT_NEAR(mean, table1::kCompass1.mean, 4 * table1::kCompass1.sigma / std::sqrt(n));
  EXPECT_NEAR(sd, table1::kCompass1.sigma, 0.2 * table1::kCompass1.sigma);
  EXPECT_EQ(link.counts().bad_checksum + link.counts().malformed, 0u);
}

TEST(Emulator, TheThrusterBoardFollowsFramesAndItsWatchdogStopsThePropellers) {
  Running run(options());
  std::mutex m;
  std::vector<ThrusterFrame> statuses;
  DeviceLink link({port("thrusters"), 115200, 0.05}, [&](const Sentence& s) {
    auto r = decode_thruster_status(s);
    if (r.status == LineStatus::kGood) {
      std::lock_guard<std::mutex> lock(m);
      statuses.push_back(r.frame);
    }
    return r.status;
  });
  link.start();
  auto last = [&] {
    std::lock_guard<std::mutex> lock(m);
    return statuses.empty() ? std::optional<ThrusterFrame>() : statuses.back();
  };
  // No command yet: the board says the watchdog holds, ten times a second.
  ASSERT_TRUE(test::eventually([&] { return last() && last()->watchdog_stopped; }, 5s));
  const std::size_t n = run.with([](Emulator& e) { return e.applied_radps().size(); });
  ASSERT_GE(n, 2u);
  ThrusterFrame cmd;
  cmd.omega_radps.assign(n, 0.0);
  cmd.omega_radps[0] = 40.0;
  // Commands at 50 Hz for 1 s: the board runs, answers each, the propeller slews towards 40.
  for (int k = 0; k < 50; ++k) {
    cmd.seq = static_cast<std::uint32_t>(k);
    ASSERT_TRUE(link.send(make_thruster_command(cmd)));
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(test::eventually([&] { return last() && !last()->watchdog_stopped && last()->seq > 0; }, 2s));
  EXPECT_GT(last()->omega_radps[0], 1.0);
  EXPECT_FALSE(run.with([](Emulator& e) { return e.stats().watchdog_stopped; }));
  EXPECT_EQ(run.with([](Emulator& e) { return e.stats().frames_bad; }), 0u);
  // A bad frame is counted, not obeyed.
  ASSERT_TRUE(link.send("$PDVRTC,1,1,5.0*00\r\n"));
  ASSERT_TRUE(test::eventually([&] { return run.with([](Emulator& e) { return e.stats().frames_bad; }) == 1u; }, 2s));
  // The frames stop: within the watchdog's 0.3 s (and the board's 10 ms steps) it holds them.
  const auto stopped = std::chrono::steady_clock::now();
  ASSERT_TRUE(test::eventually([&] { return run.with([](Emulator& e) { return e.stats().watchdog_stopped; }); }, 2s));
  EXPECT_LT(std::chrono::steady_clock::now() - stopped, 500ms);
  ASSERT_TRUE(test::eventually([&] { return last() && last()->watchdog_stopped; }, 2s)) << "and says so";
  ASSERT_TRUE(test::eventually(
      [&] { return run.with([](Emulator& e) { return e.applied_radps()[0] == 0.0; }); }, 3s));
  EXPECT_EQ(run.with([](Emulator& e) { return e.stats().watchdog_trips; }), 1u);
}

TEST(Emulator, AnUnpluggedDeviceSaysNothingAndComesBackAtTheSamePath) {
  Running run(options());
  std::atomic<int> n{0};
  DriverConfig cfg;
  cfg.sentence = "HDT";
  DeviceLink link({port("compass1"), 4800, 0.05}, sensor_decoder(DeviceKind::kCompass, cfg, [&](double) { ++n; }));
  link.start();
  ASSERT_TRUE(test::eventually([&] { return n.load() > 3; }, 5s));
  run.with([](Emulator& e) {
    e.unplug("compass1");
    return 0;
  });
  EXPECT_EQ(run.with([](Emulator& e) { return e.endpoint("compass1"); }), "unplugged");
  ASSERT_TRUE(test::eventually([&] { return !link.counts().connected; }, 2s));
  EXPECT_FALSE(std::filesystem::exists(port("compass1"))) << "the path goes with the cable";
  run.with([](Emulator& e) {
    e.replug("compass1");
    return 0;
  });
  const int before = n.load();
  ASSERT_TRUE(test::eventually([&] { return n.load() > before + 3; }, 5s));
  EXPECT_EQ(link.counts().disconnects, 1u);
  EXPECT_THROW(run.with([](Emulator& e) {
    e.unplug("sonar");
    return 0;
  }),
               std::invalid_argument);
}

int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(Emulator, SpeaksUdpToo) {
  EmulatorOptions o = options();
  const std::string sensor = "udp://0.0.0.0:" + std::to_string(free_udp_port());
  const int board = free_udp_port();
  o.sensors[0].driver.link.port = sensor;
  o.thrusters->link.port = "udp://127.0.0.1:" + std::to_string(board);
  Running run(std::move(o));
  std::atomic<int> headings{0};
  DriverConfig cfg;
  cfg.sentence = "HDT";
  DeviceLink compass({sensor, 4800, 0.05}, sensor_decoder(DeviceKind::kCompass, cfg, [&](double) { ++headings; }));
  compass.start();
  ASSERT_TRUE(test::eventually([&] { return headings.load() >= 5; }, 5s)) << compass.counts().last_error;
  std::atomic<int> running{0};
  DeviceLink thrusters({"udp://127.0.0.1:" + std::to_string(board), 115200, 0.05}, [&](const Sentence& s) {
    const auto r = decode_thruster_status(s);
    if (r.status == LineStatus::kGood && !r.frame.watchdog_stopped) ++running;
    return r.status;
  });
  thrusters.start();
  ASSERT_TRUE(test::eventually([&] { return thrusters.counts().connected; }));
  ThrusterFrame cmd;
  cmd.omega_radps.assign(run.with([](Emulator& e) { return e.applied_radps().size(); }), 10.0);
  ASSERT_TRUE(test::eventually([&] {
    thrusters.send(make_thruster_command(cmd));
    return running.load() > 0;
  }, 5s)) << "the board answers over UDP";
}

}  // namespace
}  // namespace devre::hardware
