// Real DDS participants on the test's own domain: typed exchange with header stamping, raw
// (introspected) reading, latched topics, the component host, and recovery from a crash that
// leaves shared-memory files behind.

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include "devre/runtime/dds.h"
#include "devre/runtime/host.h"
#include "devre/runtime/introspect.h"
#include "devre/runtime/shm.h"
#include "eventually.h"
#include "process.h"
#include "registry.h"
#include "monitor_component.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const int kDomain = std::stoi(test::domain());

using test::eventually;

TEST(Bus, TwoParticipantsExchangeStampedSamples) {
  ManualClock clock(1'000'000'000);
  Participant a(kDomain, "writer-side", Network::kLocal, &clock);
  Participant b(kDomain, "reader-side");
  auto writer = a.writer(topics::kSetpoint, {common::SOURCE_REAL, "reactive"});
  auto reader = b.reader(topics::kSetpoint);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1 && reader.matched() == 1; }));
  for (int i = 0; i < 10; ++i) {
    control::Setpoint sp;
    sp.depth_active(true);
    sp.depth_m(1.0 + i);
    clock.advance_ns(100'000'000);
    ASSERT_TRUE(writer.write(sp));
  }
  std::vector<control::Setpoint> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& s : reader.take()) got.push_back(s);
    return got.size() == 10;
  }));
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header().seq(), i + 1);
    EXPECT_EQ(got[i].header().stamp_ns(), 1'000'000'000 + static_cast<std::int64_t>(i + 1) * 100'000'000);
    EXPECT_EQ(got[i].header().source(), common::SOURCE_REAL);
    EXPECT_EQ(got[i].header().source_id(), "reactive");
    EXPECT_DOUBLE_EQ(got[i].depth_m(), 1.0 + static_cast<double>(i));
  }
  EXPECT_EQ(reader.latest()->depth_m(), 10.0);
  EXPECT_EQ(a.counters().samples_out.load(), 10u);
  EXPECT_EQ(b.counters().samples_in.load(), 10u);
}

// Discovery on a machine probes the ports of participant ids 0..31, and Fast DDS 2.9 alone never
// gives a process a freed id again: after 32 participants in one process's life (a test of
// several lockstep runs, a restarted component) a new one met nobody. Ids are reused now, each
// participant with a GUID of its own: after 40 come and gone, two new ones still meet, and
// another process (devre echo) still meets them.
TEST(Bus, AProcessCanOutliveFarMoreParticipantsThanDiscoveryProbes) {
  for (int i = 0; i < 40; ++i) Participant gone(kDomain, "gone-" + std::to_string(i));
  Participant a(kDomain, "after-a");
  Participant b(kDomain, "after-b");
  EXPECT_NE(a.dds()->guid().guidPrefix, b.dds()->guid().guidPrefix);
  auto writer = a.writer(topics::kSetpoint, {common::SOURCE_REAL, "reactive"});
  auto reader = b.reader(topics::kSetpoint);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1 && reader.matched() == 1; }, 10s));
  control::Setpoint sp;
  sp.depth_m(2.5);
  ASSERT_TRUE(writer.write(sp));
  ASSERT_TRUE(eventually([&] { return !reader.take().empty(); }));
  test::Process echo({DEVRE_EXECUTABLE, "echo", std::string(topics::kSetpoint.info.name), "--count", "1", "--json",
                      "--timeout", "10", "--domain", test::domain()});
  ASSERT_TRUE(eventually([&] {
    writer.write(sp);
    return !echo.running() || echo.wait(std::chrono::milliseconds(100));
  }, 15s));
  EXPECT_EQ(echo.exit_code(), 0) << echo.err();
  EXPECT_NE(echo.out().find("2.5"), std::string::npos) << echo.out();
}

// The participant networks as a host picks them: shared memory beside UDP on loopback for a
// machine's processes, UDP alone for a run whose every participant is in this process.
TEST(Bus, ProcessProfileHasNoSharedMemory) {
  auto transports = [](Participant& p) {
    std::vector<std::string> kinds;
    for (const auto& t : p.dds()->get_qos().transport().user_transports) {
      if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) kinds.push_back("shm");
      else if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) kinds.push_back("udp");
      else kinds.push_back("other");
    }
    std::sort(kinds.begin(), kinds.end());
    return kinds;
  };
  Participant local(kDomain, "local", Network::kLocal);
  Participant process(kDomain, "process", Network::kProcess);
  EXPECT_EQ(transports(local), (std::vector<std::string>{"shm", "udp"}));
  EXPECT_EQ(transports(process), (std::vector<std::string>{"udp"}));
  EXPECT_FALSE(process.dds()->get_qos().transport().use_builtin_transports);
  // and the two still talk (inside this process).
  auto writer = process.writer(topics::kSetpoint, {common::SOURCE_VIRTUAL, "p"});
  auto reader = local.reader(topics::kSetpoint);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1 && reader.matched() == 1; }));
  control::Setpoint sp;
  sp.depth_m(2.5);
  ASSERT_TRUE(writer.write(sp));
  ASSERT_TRUE(eventually([&] {
    reader.take();
    return reader.latest().has_value();
  }));
  EXPECT_DOUBLE_EQ(reader.latest()->depth_m(), 2.5);
}

TEST(Bus, RawReaderDecodesWhatATypedWriterSent) {
  Participant a(kDomain, "typed");
  Participant b(kDomain, "raw");
  auto writer = a.writer(topics::kCompass, {common::SOURCE_VIRTUAL, "compass2"});
  auto reader = b.raw_reader(topics::kCompass.info);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  std::vector<RawSample> got;
  ASSERT_TRUE(eventually([&] {
    sensors::Heading h;
    h.heading_deg(271.5);
    writer.write(h);  // best effort: repeat until one arrives
    for (auto& s : reader.take()) got.push_back(s);
    return !got.empty();
  }));
  const auto* type = introspect::TypeLibrary::embedded().find(topics::kCompass.info.type_name);
  const auto j = introspect::decode(*type, got[0].bytes.data(), got[0].bytes.size());
  EXPECT_EQ(j["heading_deg"], 271.5);
  EXPECT_EQ(j["header"]["source"], "SOURCE_VIRTUAL");
  EXPECT_EQ(j["header"]["source_id"], "compass2");
}

TEST(Bus, LatchedTopicReachesALateReader) {
  Participant a(kDomain, "latched-writer");
  auto writer = a.writer(topics::kSources, {common::SOURCE_REAL, "console"});
  system::SourceSelection sel;
  sel.mode("hybrid");
  system::SourceEntry e;
  e.device_id("compass1");
  e.mode(system::SOURCE_MODE_REAL);
  sel.entries().push_back(e);
  ASSERT_TRUE(writer.write(sel));
  Participant b(kDomain, "late-reader");
  auto reader = b.reader(topics::kSources);
  std::vector<system::SourceSelection> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& s : reader.take()) got.push_back(s);
    return !got.empty();
  }));
  EXPECT_EQ(got[0].mode(), "hybrid");
  ASSERT_EQ(got[0].entries().size(), 1u);
  EXPECT_EQ(got[0].entries()[0].mode(), system::SOURCE_MODE_REAL);
}

// A component whose step fails every other time: it must keep running, with errors counted.
class FlakyComponent final : public Component {
 public:
  void configure(const ComponentConfig&) override {}
  void activate(Context&) override {}
  void step(Context& ctx) override {
    ++steps;
    if (steps % 2 == 0) throw std::runtime_error("flaky");
    ctx.reject("test/input", "value", "out of range");
  }
  double rate_hz() const override { return 50.0; }
  std::atomic<int> steps{0};
};

TEST(Host, ComponentsExchangeSamplesAndReportHealth) {
  const auto scenario = Scenario::load(std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/smoke.yaml",
                                       builtin_registry());
  auto instances = instantiate(*scenario, builtin_registry());
  MonitorComponent* monitor = nullptr;
  for (auto& [cfg, c] : instances) {
    if (cfg->name == "monitor") monitor = dynamic_cast<MonitorComponent*>(c.get());
  }
  ASSERT_NE(monitor, nullptr);
  ComponentHost host(std::move(instances), {kDomain, Network::kLocal, 0.2});
  host.start();
  ASSERT_FALSE(host.failed());
  EXPECT_TRUE(eventually([&] { return monitor->clock_samples() >= 10; }));
  EXPECT_TRUE(eventually([&] {
    const auto beats = monitor->heartbeats();
    auto it = beats.find("clock");
    return it != beats.end() && it->second.state == "ACTIVE" && it->second.samples_out >= 10;
  }));
  EXPECT_TRUE(monitor->problems().empty());
  host.request_stop();
  host.join();
}

TEST(Host, MonitorFaultsWhenAnExpectedComponentIsSilent) {
  // Run the monitor alone: the clock it expects never speaks.
  const auto scenario = Scenario::load(std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/smoke.yaml",
                                       builtin_registry());
  auto instances = instantiate(*scenario, builtin_registry(), {"monitor"});
  auto* monitor = dynamic_cast<MonitorComponent*>(instances[0].second.get());
  ComponentHost host(std::move(instances), {kDomain, Network::kLocal, 0.2});
  host.start();
  EXPECT_TRUE(eventually([&] { return !monitor->problems().empty(); }, 6s));
  EXPECT_EQ(monitor->problems().at(0), "clock: no heartbeat");
}

TEST(Host, AFailingStepIsCountedNotFatal) {
  ComponentConfig cfg;
  cfg.name = "flaky";
  cfg.kind = "flaky";
  ComponentHost::Instances instances;
  auto flaky = std::make_unique<FlakyComponent>();
  FlakyComponent* raw = flaky.get();
  instances.emplace_back(&cfg, std::move(flaky));
  Participant observer(kDomain, "observer");
  auto health = observer.reader(topics::kHealth, 256);
  ComponentHost host(std::move(instances), {kDomain, Network::kLocal, 0.1});
  host.start();
  std::optional<system::Health> last;
  EXPECT_TRUE(eventually([&] {
    for (auto& h : health.take()) {
      if (h.header().source_id() == "flaky") last = h;
    }
    return last && last->errors() >= 3 && last->rejected() >= 3;
  }));
  EXPECT_GE(raw->steps.load(), 6);
  host.request_stop();
  host.join();
  EXPECT_TRUE(eventually([&] {
    for (auto& h : health.take()) {
      if (h.header().source_id() == "flaky") last = h;
    }
    return last->state() == system::STATE_FINISHED;
  }));
  EXPECT_NE(last->last_error().find("flaky"), std::string::npos);
}

// A process killed with SIGKILL leaves Fast DDS shared-memory files; the next start must clean
// them and work.
TEST(SharedMemory, StaleFilesFromACrashNeverBreakALaterStart) {
  const std::string domain = test::domain();
  {
    test::Process crashed({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/smoke.yaml",
                           "--domain", domain});
    ASSERT_TRUE(test::eventually([&] { return crashed.err().find("info running ") != std::string::npos; }, 10s))
        << crashed.err();
    ASSERT_TRUE(crashed.running()) << crashed.err();
    crashed.signal(SIGKILL);
    ASSERT_TRUE(crashed.wait(5s));
  }
  const ShmCleanReport report = clean_stale_shm();
  EXPECT_FALSE(report.removed.empty()) << "the killed process left no shared-memory files to clean";
  for (const auto& f : report.removed) EXPECT_EQ(f.rfind("fastrtps_", 0) == 0 || f.rfind("sem.fastrtps_", 0) == 0, true) << f;
  // A new run on the same domain works: the echo sees the clock.
  test::Process again({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/smoke.yaml", "--domain",
                       domain, "--duration", "6"});
  const auto echo = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kSimClock.info.name), "--count", "3",
                               "--timeout", "5", "--domain", domain},
                              10s);
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  again.signal(SIGTERM);
  EXPECT_TRUE(again.wait(5s));
  EXPECT_EQ(again.exit_code(), 0) << again.err();
}

}  // namespace
}  // namespace devre

namespace devre {
namespace {

std::string topic_name(const TopicInfo& t) { return std::string(t.name); }

// A component's participant creates only the endpoints its kind's ports declare (the ports the
// keystore's permissions are drawn from, docs/SECURITY.md).
TEST(Ports, AnEndpointOutsideTheComponentsPortsIsRefused) {
  Participant p(kDomain, "ports-test");
  p.set_ports(Ports{{topic_name(topics::kNavState.info)}, {topic_name(topics::kCompass.info)}}, "nav1 (a navigation)");
  EXPECT_NO_THROW(p.writer(topics::kNavState, {}));
  EXPECT_NO_THROW(p.reader(topics::kCompass));
  try {
    p.writer(topics::kThrusterCommand, {});
    ADD_FAILURE() << "a writer outside the ports was created";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("nav1 (a navigation) may not write actuators/thrusters"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(p.raw_reader(topics::kSonar.info), BusError);
  // A participant without ports (a tool's) is not checked.
  Participant tool(kDomain, "ports-tool");
  EXPECT_NO_THROW(tool.writer(topics::kThrusterCommand, {}));
}

TEST(Ports, EveryKindDeclaresPortsOfTheContract) {
  const Ports any{{"*"}, {"sensors/*"}};
  EXPECT_TRUE(any.allows_write(topic_name(topics::kThrusterCommand.info)));
  EXPECT_TRUE(any.allows_read(topic_name(topics::kSonar.info)));
  EXPECT_FALSE(any.allows_read(topic_name(topics::kNavState.info)));
  for (const auto& [kind, entry] : builtin_registry().entries()) {
    EXPECT_FALSE(entry.ports.writes.empty() && entry.ports.reads.empty()) << kind << " declares no ports";
    for (const auto* list : {&entry.ports.writes, &entry.ports.reads}) {
      for (const auto& t : *list) {
        EXPECT_TRUE(t.find('*') != std::string::npos || topics::find(t) != nullptr)
            << kind << ": '" << t << "' is neither a topic of the contract nor a pattern";
      }
    }
  }
  // A device played from a recording writes what the device would.
  ComponentConfig compass;
  compass.kind = "compass";
  compass.source = SourceMode::kReplay;
  EXPECT_EQ(builtin_registry().ports_of(compass).writes, std::vector<std::string>{topic_name(topics::kCompass.info)});
}

}  // namespace
}  // namespace devre
