#pragma once
// Node tests on the scenario clock. A LockstepRun hosts every component of a scenario file in
// this process with the test's own Probe component beside them, all on one lockstep clock: the
// probe writes the stimuli and reads the outputs at its steps, each step sees exactly what was
// written before its tick, and the run ends after the scenario time asked for. A node test
// written this way waits on nothing (no sleep, no wall-clock window) and repeats bit for bit;
// only tests of real-time behaviour (a latency, a deadline on the wall clock) run in real time.
//
//   test::LockstepRun run("tests/data/scenarios/control_nodes.yaml");
//   Writer<sensors::Heading> compass;
//   Reader<nav::NavState> nav;
//   run.probe(50.0,
//             [&](Context& ctx) { compass = ctx.bus().writer(...); nav = ctx.bus().reader(...); },
//             [&](Context& ctx, std::uint64_t k) { ... write at step k, read what came ... });
//   ASSERT_TRUE(run.run(3.0));
//   EXPECT_GE(run.health("navigation").rejected(), 1u);

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "devre/runtime/host.h"
#include "devre/runtime/overrides.h"
#include "devre/units.h"
#include "eventually.h"
#include "process.h"
#include "registry.h"

namespace devre::test {

// The test's component in a lockstep run. Its hooks: activate(ctx) once, to create the test's
// readers and writers on ctx.bus(); step(ctx, k) at its k-th step (k = 0 at scenario time 0,
// then every 1 / rate_hz s). The endpoints it creates are released when the run stops.
class Probe final : public Component {
 public:
  using Activate = std::function<void(Context&)>;
  using Step = std::function<void(Context&, std::uint64_t)>;
  Probe(double rate_hz, Activate activate, Step step) : activate_(std::move(activate)), step_(std::move(step)) {
    rate_hz_ = rate_hz;
  }
  void configure(const ComponentConfig&) override {}
  void activate(Context& ctx) override { activate_(ctx); }
  void step(Context& ctx) override { step_(ctx, k_++); }

 private:
  Activate activate_;
  Step step_;
  std::uint64_t k_ = 0;
};

class LockstepRun {
 public:
  // `scenario` relative to the source tree, with `overrides` (key paths set in place) applied; the
  // run is on the test's private domain.
  explicit LockstepRun(const std::filesystem::path& scenario, double heartbeat_period_s = 1.0, const Overrides& overrides = {})
      : scenario_(Scenario::load(std::filesystem::path(DEVRE_SOURCE_DIR) / scenario, builtin_registry(), overrides)),
        heartbeat_period_s_(heartbeat_period_s) {
    probe_config_.name = "probe";
    probe_config_.kind = "probe";
    probe_config_.role = Role::kControl;
    probe_config_.scenario = scenario_.get();
  }
  ~LockstepRun() { stop(); }
  LockstepRun(const LockstepRun&) = delete;
  LockstepRun& operator=(const LockstepRun&) = delete;

  void probe(double rate_hz, Probe::Activate activate, Probe::Step step) {
    probe_ = std::make_unique<Probe>(rate_hz, std::move(activate), std::move(step));
  }

  // Runs the scenario's components and the probe for duration_s of scenario time; success, or
  // why the run failed. Then every component is stopped, unless After::kKeep: they stay up, their
  // steps over, so that what they latched can still be read by a participant of the test's own;
  // the test then calls stop() itself before its handles go.
  enum class After { kStop, kKeep };
  ::testing::AssertionResult run(double duration_s, After after = After::kStop) {
    ComponentHost::Instances instances = instantiate(*scenario_, builtin_registry());
    HostOptions options{std::stoi(domain()), Network::kLocal, heartbeat_period_s_};
    options.clock.mode = ClockOptions::Mode::kLockstep;
    options.clock.duration_s = duration_s;
    options.clock.timeout_s = 20.0;  // generous: a loaded machine, not a fault
    for (const auto& [config, component] : instances) options.clock.expected.push_back(config->name);
    if (probe_) {
      options.clock.expected.push_back(probe_config_.name);
      instances.emplace_back(&probe_config_, std::move(probe_));
    }
    host_ = std::make_unique<ComponentHost>(std::move(instances), options);
    stopped_ = false;
    host_->start();
    if (host_->failed()) return ::testing::AssertionFailure() << "the run did not start: " << host_->reason();
    const bool finished = eventually([&] { return host_->finished(); }, std::chrono::seconds(300), std::chrono::milliseconds(2));
    const bool failed = host_->failed();
    const std::string why = host_->reason();
    const std::int64_t reached_ns = host_->scenario_ns();
    // The run is over: every component torn down (one at a time, the host's teardown lock) and
    // the probe's endpoints released before the test goes on. Otherwise the test's own handles
    // (a Reader the probe made) would delete their DDS entities at the end of the test body while
    // the host still deleted the components' participants: Fast DDS 2.9 crashed there, in the
    // intra-process discovery of a reader being removed (1 run in about 40 of control_node_test).
    if (after == After::kStop || !finished || failed) stop();
    if (!finished) return ::testing::AssertionFailure() << "the run did not finish in 300 s of wall time";
    if (failed) return ::testing::AssertionFailure() << "the run failed: " << why;
    if (reached_ns < s_to_ns(duration_s)) {
      return ::testing::AssertionFailure() << "the run stopped at " << ns_to_s(reached_ns) << " s of " << duration_s;
    }
    return ::testing::AssertionSuccess();
  }

  // A hosted component's counters, final once run() returned.
  const HealthBook& health(const std::string& name) const { return host_->health(name); }
  const Scenario& scenario() const { return *scenario_; }

  // Stops every component (deactivate, shutdown); the probe's endpoints are released.
  void stop() {
    if (host_ && !stopped_) {
      host_->request_stop();
      host_->join();
      stopped_ = true;
    }
  }

 private:
  std::shared_ptr<Scenario> scenario_;
  double heartbeat_period_s_;
  ComponentConfig probe_config_;
  std::unique_ptr<Probe> probe_;
  std::unique_ptr<ComponentHost> host_;
  bool stopped_ = false;
};

}  // namespace devre::test
