// The vehicle's reaction latency: from a sensor's sample to the propellers' applied speeds, DEVRE's
// chain against a bare Fast DDS chain with the same hops, participants, types and QoS, measured in
// the same run (docs/BENCHMARKS.md, "Latency").
//
//   source --sensors/compass|depth--> navigation --nav/state--> lowlevel --actuators/thrusters-->
//     thrusters --sim/thrusters--> sink
//
// DEVRE: the real navigation, lowlevel and thrusters components of tests/bench/latency_chain.yaml
// (`step: data`, or `step: period` as the scenarios had it before), their origins traced by the
// runtime (header.origin_ns). Bare: three relay participants whose listeners write the next topic
// inside on_data_available, carrying the origin by hand. The same source (a sample every 2 ms,
// compass1 every tenth, depth the others) and the same sink (the first sim/thrusters sample whose
// origin reaches a source sample's stamp: that sample's reaction time) serve both, in alternating
// blocks so that both see the same noise.
//
//   bench_latency [--extra-load 1.5] [--fifo PRIORITY] [--samples N] [--keystore DIR] [benchmark flags]
//
// one_process: everything in this process. lab: the lab_depth placement over three processes
// (this one: sensors, propellers, sink; `devre node --site onboard`: navigation, lowlevel,
// set points; `--site console`: a monitor), the bare chain's two relays of the onboard site in a
// child process of this executable. --extra-load: busy threads in a child process keep that many
// cores busy (1.5 = one and a half of this machine's two), under the same scheduler as the chains.
// --fifo: both chains (this process and the sites it starts, which inherit it) under SCHED_FIFO at
// that priority, as `chrt -f PRIORITY devre node ...` runs a site (docs/LAB.md); the load stays
// SCHED_OTHER.
#include <benchmark/benchmark.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "devre/latency.h"
#include "devre/runtime/bus.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/host.h"
#include "devre/runtime/overrides.h"
#include "devre/runtime/security.h"
#include "registry.h"
#include "actuatorsPubSubTypes.h"
#include "navPubSubTypes.h"
#include "sensorsPubSubTypes.h"
#include "simPubSubTypes.h"

namespace {

using namespace devre;  // NOLINT: a benchmark of the runtime
using steady = std::chrono::steady_clock;
namespace dds = eprosima::fastdds::dds;

constexpr int kDomain = 71;
const std::filesystem::path kScenario = std::filesystem::path(DEVRE_SOURCE_DIR) / "tests/bench/latency_chain.yaml";

double g_extra_load = 0.0;
int g_samples = 2000;

// One clock for the source's stamps and the sink's arrivals.
RealTimeClock& bench_clock() {
  static RealTimeClock clock;
  return clock;
}

double q(std::vector<double> v, double p) { return quantile(v, p); }

// Writes compass1 and depth samples at a fixed period, each its own origin.
class Source {
 public:
  explicit Source(int domain) : bus_(domain, "player@bench_source", Network::kLocal, &bench_clock()) {
    compass_ = make<sensors::Heading, sensors::HeadingPubSubType>(topics::kCompass.info);
    depth_ = make<sensors::Pressure, sensors::PressurePubSubType>(topics::kDepthPressure.info);
  }
  std::size_t matched() {
    dds::PublicationMatchedStatus a, b;
    compass_->get_publication_matched_status(a);
    depth_->get_publication_matched_status(b);
    return static_cast<std::size_t>(std::min(a.current_count, b.current_count));
  }
  // Writes `n` samples, one per `period`; `on_write` gets each stamp just before it is written.
  template <typename OnWrite>
  void run(int n, std::chrono::microseconds period, OnWrite&& on_write) {
    auto next = steady::now();
    for (int i = 0; i < n; ++i) {
      std::this_thread::sleep_until(next);
      next += period;
      const std::int64_t now = bench_clock().now_ns();
      on_write(now);
      if (k_++ % 10 == 0) {
        sensors::Heading h;
        fill(h.header(), now, "compass1");
        h.heading_deg(10.0);
        compass_->write(&h);
      } else {
        sensors::Pressure p;
        fill(p.header(), now, "depth");
        p.pressure_bar(1.01325 + 0.1);
        depth_->write(&p);
      }
    }
  }

 private:
  template <typename T, typename P>
  dds::DataWriter* make(const TopicInfo& info) {
    auto* t = bus_.topic(info, dds::TypeSupport(new P()));
    auto* w = bus_.publisher()->create_datawriter(t, bus_.writer_qos(info));
    if (w == nullptr) throw BusError("bench source: no writer for " + std::string(info.name));
    return w;
  }
  void fill(common::Header& h, std::int64_t now, const char* id) {
    h.stamp_ns(now);
    h.origin_ns(now);
    h.seq(++seq_);
    h.source(common::SOURCE_REAL);
    h.source_id(id);
  }
  Participant bus_;
  dds::DataWriter* compass_ = nullptr;
  dds::DataWriter* depth_ = nullptr;
  std::uint64_t seq_ = 0;
  std::uint64_t k_ = 0;
};

// Notes each source stamp and, at each sim/thrusters arrival, the reaction time of every stamp
// its origin reaches.
class Sink final : public dds::DataReaderListener {
 public:
  explicit Sink(int domain) : bus_(domain, "observer@bench_sink", Network::kLocal, &bench_clock()) {
    const auto& info = topics::kSimThrusters.info;
    auto* t = bus_.topic(info, dds::TypeSupport(new sim::AppliedThrustersPubSubType()));
    reader_ = bus_.subscriber()->create_datareader(t, bus_.reader_qos(info), this, dds::StatusMask::data_available());
    if (reader_ == nullptr) throw BusError("bench sink: no reader of sim/thrusters");
  }
  void expect(std::int64_t stamp) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(stamp);
  }
  void on_data_available(dds::DataReader* reader) override {
    sim::AppliedThrusters s;
    dds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = bench_clock().now_ns();
      std::lock_guard<std::mutex> lock(mutex_);
      while (!pending_.empty() && pending_.front() <= s.header().origin_ns()) {
        latencies_us_.push_back(static_cast<double>(now - pending_.front()) / 1e3);
        pending_.pop_front();
      }
    }
  }
  std::size_t matched() {
    dds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return static_cast<std::size_t>(st.current_count);
  }
  // The reaction times since the last call; samples never reacted to are dropped.
  std::vector<double> drain() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> out;
    out.swap(latencies_us_);
    pending_.clear();
    return out;
  }

 private:
  Participant bus_;
  dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::deque<std::int64_t> pending_;
  std::vector<double> latencies_us_;
};

// One hop of the bare chain: a participant whose listeners write the next topic inside
// on_data_available, with the input's origin.
template <typename Out, typename OutP>
class Relay {
 public:
  using Fill = void (*)(Out&);
  Relay(int domain, const std::string& name, const TopicInfo& output, Fill fill)
      : bus_(domain, name, Network::kLocal, &bench_clock()), fill_(fill), name_(name) {
    auto* t = bus_.topic(output, dds::TypeSupport(new OutP()));
    writer_ = bus_.publisher()->create_datawriter(t, bus_.writer_qos(output));
    if (writer_ == nullptr) throw BusError("bench relay " + name + ": no writer");
  }
  ~Relay() {
    for (auto* r : readers_) bus_.subscriber()->delete_datareader(r);
  }
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  // An input of type In on `info`; `forward` false: taken and dropped (a reader the DEVRE
  // component has too, off the chain).
  template <typename In, typename InP>
  void input(const TopicInfo& info, bool forward = true) {
    auto listener = std::make_unique<Input<In>>(*this, forward);
    auto* t = bus_.topic(info, dds::TypeSupport(new InP()));
    auto* r = bus_.subscriber()->create_datareader(t, bus_.reader_qos(info), listener.get(), dds::StatusMask::data_available());
    if (r == nullptr) throw BusError("bench relay " + name_ + ": no reader of " + std::string(info.name));
    readers_.push_back(r);
    listeners_.push_back(std::move(listener));
  }

  void forward(std::int64_t origin) {
    Out out;
    fill_(out);
    auto& h = out.header();
    h.stamp_ns(bench_clock().now_ns());
    h.origin_ns(origin);
    h.seq(++seq_);
    h.source(common::SOURCE_REAL);
    h.source_id(name_);
    writer_->write(&out);
  }

 private:
  template <typename In>
  struct Input final : dds::DataReaderListener {
    Input(Relay& owner, bool forwards) : relay(owner), forward(forwards) {}
    void on_data_available(dds::DataReader* reader) override {
      In sample;
      dds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data && forward) relay.forward(sample.header().origin_ns());
      }
    }
    Relay& relay;
    bool forward;
  };
  Participant bus_;
  Fill fill_;
  std::string name_;
  dds::DataWriter* writer_ = nullptr;
  std::vector<dds::DataReader*> readers_;
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners_;
  std::uint64_t seq_ = 0;
};

void fill_nav(nav::NavState& s) {
  s.heading_deg(10.0);
  s.depth_m(1.0);
}
void fill_command(actuators::ThrusterCommand& c) { c.omega_radps({1.0, 2.0, 3.0, 4.0}); }
void fill_applied(sim::AppliedThrusters& a) {
  a.omega_radps({1.0, 2.0, 3.0, 4.0});
  a.limited({false, false, false, false});
}

// The onboard site of the bare chain: navigation's and the low level's relays.
struct BareOnboard {
  explicit BareOnboard(int domain)
      : nav(domain, "navigation@bare", topics::kNavState.info, fill_nav),
        lowlevel(domain, "lowlevel@bare", topics::kThrusterCommand.info, fill_command) {
    nav.input<sensors::Heading, sensors::HeadingPubSubType>(topics::kCompass.info);
    nav.input<sensors::Pressure, sensors::PressurePubSubType>(topics::kDepthPressure.info);
    // The model-aided heading filter reads the commands: so does the bare navigation.
    nav.input<actuators::ThrusterCommand, actuators::ThrusterCommandPubSubType>(topics::kThrusterCommand.info, false);
    lowlevel.input<nav::NavState, nav::NavStatePubSubType>(topics::kNavState.info);
  }
  Relay<nav::NavState, nav::NavStatePubSubType> nav;
  Relay<actuators::ThrusterCommand, actuators::ThrusterCommandPubSubType> lowlevel;
};
struct BareSimulator {
  explicit BareSimulator(int domain) : thrusters(domain, "thrusters@bare", topics::kSimThrusters.info, fill_applied) {
    thrusters.input<actuators::ThrusterCommand, actuators::ThrusterCommandPubSubType>(topics::kThrusterCommand.info);
  }
  Relay<sim::AppliedThrusters, sim::AppliedThrustersPubSubType> thrusters;
};

// A child process of this executable (fork + exec), stopped with SIGTERM.
class Child {
 public:
  explicit Child(std::vector<std::string> argv) {
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      std::_Exit(127);
    }
  }
  ~Child() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 100 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, 0);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

 private:
  pid_t pid_ = -1;
};

std::string self_path() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

std::unique_ptr<Child> extra_load() {
  if (g_extra_load <= 0) return nullptr;
  return std::make_unique<Child>(std::vector<std::string>{self_path(), "--burn", std::to_string(g_extra_load)});
}

// --burn X: keeps X cores busy: floor(X) spinning threads and one busy the rest of each 10 ms.
[[noreturn]] void burn(double cores) {
  // The load is ordinary work whatever the chains run as.
  sched_param normal{};
  ::sched_setscheduler(0, SCHED_OTHER, &normal);
  std::vector<std::thread> threads;
  const int full = static_cast<int>(cores);
  const double part = cores - full;
  for (int i = 0; i < full; ++i) {
    threads.emplace_back([] {
      volatile std::uint64_t x = 0;
      for (;;) x = x + 1;
    });
  }
  if (part > 0) {
    threads.emplace_back([part] {
      volatile std::uint64_t x = 0;
      const auto busy = std::chrono::microseconds(static_cast<int>(part * 10000));
      for (;;) {
        const auto until = steady::now() + busy;
        while (steady::now() < until) x = x + 1;
        std::this_thread::sleep_for(std::chrono::microseconds(10000) - busy);
      }
    });
  }
  for (;;) ::pause();
}

// --bare-onboard: the bare chain's onboard site, until SIGTERM.
[[noreturn]] void bare_onboard_site() {
  StopSignal::install();
  {
    BareOnboard site(kDomain);
    while (StopSignal::wait_for(std::chrono::milliseconds(1000)) == 0) {
    }
  }
  std::_Exit(0);
}

template <typename Ready>
void wait_for(Ready&& ready, const char* what) {
  const auto deadline = steady::now() + std::chrono::seconds(30);
  while (!ready()) {
    if (steady::now() > deadline) throw std::runtime_error(std::string("bench: ") + what + " never matched");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Alternating blocks of DEVRE and bare, `blocks` of each; the counters of both.
struct Figures {
  std::vector<double> devre, bare;
};

void report(benchmark::State& state, const Figures& f) {
  state.counters["p50_us"] = q(f.devre, 0.50);
  state.counters["p99_us"] = q(f.devre, 0.99);
  state.counters["max_us"] = q(f.devre, 1.0);
  state.counters["bare_p50_us"] = q(f.bare, 0.50);
  state.counters["bare_p99_us"] = q(f.bare, 0.99);
  state.counters["bare_max_us"] = q(f.bare, 1.0);
  state.counters["ratio_p50"] = q(f.bare, 0.5) > 0 ? q(f.devre, 0.5) / q(f.bare, 0.5) : 0.0;
  state.counters["samples"] = static_cast<double>(f.devre.size());
  state.counters["bare_samples"] = static_cast<double>(f.bare.size());
}

// Runs the blocks: each chain is started for its block only, so the other is idle meanwhile.
template <typename StartDevre, typename StartBare>
Figures measure(StartDevre&& start_devre, StartBare&& start_bare) {
  Source source(kDomain);
  Sink sink(kDomain);
  Figures f;
  constexpr int kBlocks = 4;
  const int per_block = std::max(50, g_samples / kBlocks);
  const auto period = std::chrono::microseconds(2000);
  auto block = [&](std::vector<double>& into, auto&& start) {
    auto running = start();
    wait_for([&] { return source.matched() >= 1 && sink.matched() >= 1; }, "the chain");
    // Let the chain settle: discovery goes on for a while after the chain's own endpoints have
    // matched (the other participants of the sites find each other: heartbeats, health, latched
    // topics), and its traffic held the chain up to 0.2 s in 1 lab run of 5 when only 0.2 s had
    // passed. Then navigation has had its first compass too.
    source.run(750, period, [](std::int64_t) {});
    sink.drain();
    source.run(per_block, period, [&](std::int64_t stamp) { sink.expect(stamp); });
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last samples' reactions
    auto got = sink.drain();
    into.insert(into.end(), got.begin(), got.end());
  };
  for (int b = 0; b < kBlocks; ++b) {
    block(f.devre, start_devre);
    block(f.bare, start_bare);
  }
  return f;
}

std::shared_ptr<Scenario> load_chain(bool data) {
  Overrides o;
  if (!data) {
    for (const char* k : {"components.navigation.step", "components.lowlevel.step", "actuators.thrusters.step"}) {
      o.set.emplace_back(k, YAML::Node("period"));
    }
  }
  return Scenario::load(kScenario, builtin_registry(), o);
}

void BM_OneProcess(benchmark::State& state, bool data) {
  auto scenario = load_chain(data);
  for (auto _ : state) {
    auto load = extra_load();
    const Figures f = measure(
        [&] {
          auto host = std::make_unique<ComponentHost>(instantiate(*scenario, builtin_registry()),
                                                      HostOptions{kDomain, Network::kLocal, 1.0});
          host->start();
          return host;
        },
        [&] {
          struct Both {
            BareOnboard onboard{kDomain};
            BareSimulator simulator{kDomain};
          };
          return std::make_unique<Both>();
        });
    report(state, f);
  }
}

// The lab with `step: data` (as the scenario file has it: the children read the file).
void BM_Lab(benchmark::State& state) {
  auto scenario = load_chain(true);
  const std::string devre = DEVRE_EXECUTABLE;
  const std::string file = kScenario.string();
  for (auto _ : state) {
    auto load = extra_load();
    const Figures f = measure(
        [&] {
          struct Lab {
            std::unique_ptr<Child> onboard, console;
            std::unique_ptr<ComponentHost> simulator;
          };
          auto lab = std::make_unique<Lab>();
          auto site = [&](const char* name) {
            return std::make_unique<Child>(
                std::vector<std::string>{devre, "node", "--scenario", file, "--site", name, "--domain", std::to_string(kDomain)});
          };
          lab->onboard = site("onboard");
          lab->console = site("console");
          const auto* sim = scenario->site("simulator");
          lab->simulator = std::make_unique<ComponentHost>(instantiate(*scenario, builtin_registry(), sim->components),
                                                           HostOptions{kDomain, Network::kLocal, 1.0});
          lab->simulator->start();
          return lab;
        },
        [&] {
          struct Both {
            std::unique_ptr<Child> onboard;
            BareSimulator simulator{kDomain};
          };
          auto both = std::make_unique<Both>();
          both->onboard = std::make_unique<Child>(std::vector<std::string>{self_path(), "--bare-onboard"});
          return both;
        });
    report(state, f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // --keystore DIR: both chains secured (docs/SECURITY.md), every participant with the identity
  // of the component it stands for; passed to the sites and the bare onboard relays it starts
  // through the environment, as a lab's sites get it.
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--keystore") ::setenv("DEVRE_SECURITY_KEYSTORE", argv[i + 1], 1);
  }
  if (const char* keys = std::getenv("DEVRE_SECURITY_KEYSTORE"); keys != nullptr && *keys != '\0') {
    security::configure({keys, ""});
  }
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--keystore" && i + 1 < argc) {
      ++i;
      continue;
    }
    if (a == "--burn" && i + 1 < argc) burn(std::stod(argv[i + 1]));
    if (a == "--bare-onboard") bare_onboard_site();
    if (a == "--extra-load" && i + 1 < argc) {
      g_extra_load = std::stod(argv[++i]);
      continue;
    }
    if (a == "--fifo" && i + 1 < argc) {
      sched_param p{};
      p.sched_priority = std::stoi(argv[++i]);
      if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
        std::fprintf(stderr, "bench_latency: --fifo: %s (needs CAP_SYS_NICE)\n", std::strerror(errno));
        return 2;
      }
      continue;
    }
    if (a == "--samples" && i + 1 < argc) {
      g_samples = std::stoi(argv[++i]);
      continue;
    }
    rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::RegisterBenchmark("latency/one_process/step_data", BM_OneProcess, true)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("latency/one_process/step_period", BM_OneProcess, false)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("latency/lab/step_data", BM_Lab)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
