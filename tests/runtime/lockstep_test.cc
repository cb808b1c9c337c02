// The lockstep clock with real participants in this process: components step at their own rates
// on the scenario clock, each step sees exactly the samples written before its tick, runs repeat
// bit for bit, and a hung component or a missing site is a reported fault, never a hang.
// Validated reads: bad samples over the bus are counted per topic and reason and never reach a
// component.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "devre/runtime/host.h"
#include "eventually.h"
#include "process.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
using test::eventually;
const int kDomain = std::stoi(test::domain());

// What a consumer saw at one of its steps.
struct Seen {
  std::int64_t now_ns;
  std::vector<std::pair<std::int64_t, double>> samples;  // (stamp, heading)
};

struct Log {
  std::mutex mutex;
  std::vector<std::int64_t> producer_steps;
  std::vector<Seen> consumer;
};

// Writes one compass sample per step: heading = step index, stamped now.
class Producer final : public Component {
 public:
  Producer(Log& log, double rate) : log_(log), rate_(rate) {}
  void configure(const ComponentConfig&) override {}
  void activate(Context& ctx) override { out_ = ctx.bus().writer(topics::kCompass, {common::SOURCE_VIRTUAL, ctx.name()}); }
  void step(Context& ctx) override {
    sensors::Heading h;
    h.heading_deg(static_cast<double>(k_++));
    out_.write(h);
    std::lock_guard<std::mutex> lock(log_.mutex);
    log_.producer_steps.push_back(ctx.now_ns());
  }
  void shutdown() override { out_.reset(); }
  double rate_hz() const override { return rate_; }

 private:
  Log& log_;
  double rate_;
  int k_ = 0;
  Writer<sensors::Heading> out_;
};

// Takes everything at each step and logs it with the step's time.
class Consumer final : public Component {
 public:
  Consumer(Log& log, double rate) : log_(log), rate_(rate) {}
  void configure(const ComponentConfig&) override {}
  void activate(Context& ctx) override { in_ = ctx.bus().reader(topics::kCompass, 64); }
  void step(Context& ctx) override {
    Seen s{ctx.now_ns(), {}};
    for (const auto& m : in_.take()) s.samples.emplace_back(m.header().stamp_ns(), m.heading_deg());
    std::lock_guard<std::mutex> lock(log_.mutex);
    log_.consumer.push_back(std::move(s));
  }
  void shutdown() override { in_.reset(); }
  double rate_hz() const override { return rate_; }

 private:
  Log& log_;
  double rate_;
  Reader<sensors::Heading> in_;
};

// Blocks in step() at its second step until released.
class Hanger final : public Component {
 public:
  void configure(const ComponentConfig&) override {}
  void activate(Context&) override {}
  void step(Context&) override {
    if (++steps_ < 2) return;
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return released; });
  }
  double rate_hz() const override { return 10.0; }
  std::mutex mutex;
  std::condition_variable cv;
  bool released = false;

 private:
  int steps_ = 0;
};

ComponentConfig config(const std::string& name) {
  ComponentConfig c;
  c.name = name;
  c.kind = name;
  return c;
}

HostOptions lockstep_options(std::vector<std::string> expected, double duration_s) {
  HostOptions o{kDomain, Network::kLocal, 0.2};
  o.clock.mode = ClockOptions::Mode::kLockstep;
  o.clock.duration_s = duration_s;
  o.clock.expected = std::move(expected);
  o.clock.timeout_s = 1.0;
  o.clock.startup_timeout_s = 2.0;
  return o;
}

// Runs a producer at 10 Hz and a consumer at 4 Hz for 2 s of scenario time.
void run_pair(Log& log) {
  const ComponentConfig pc = config("producer"), cc = config("consumer");
  ComponentHost::Instances instances;
  instances.emplace_back(&pc, std::make_unique<Producer>(log, 10.0));
  instances.emplace_back(&cc, std::make_unique<Consumer>(log, 4.0));
  ComponentHost host(std::move(instances), lockstep_options({"producer", "consumer"}, 2.0));
  host.start();
  ASSERT_TRUE(eventually([&] { return host.finished(); }, 20s));
  EXPECT_FALSE(host.failed()) << host.reason();
  host.request_stop();
  host.join();
}

TEST(Lockstep, EachComponentStepsAtItsRateOnTheScenarioClock) {
  Log log;
  run_pair(log);
  ASSERT_EQ(log.producer_steps.size(), 21u) << "t = 0, 0.1, ..., 2.0 s";
  for (std::size_t k = 0; k < log.producer_steps.size(); ++k) {
    EXPECT_EQ(log.producer_steps[k], static_cast<std::int64_t>(k) * 100'000'000) << k;
  }
  ASSERT_EQ(log.consumer.size(), 9u) << "t = 0, 0.25, ..., 2.0 s";
  for (std::size_t k = 0; k < log.consumer.size(); ++k) {
    EXPECT_EQ(log.consumer[k].now_ns, static_cast<std::int64_t>(k) * 250'000'000) << k;
  }
}

TEST(Lockstep, AStepSeesExactlyTheSamplesWrittenBeforeItsTick) {
  Log log;
  run_pair(log);
  ASSERT_EQ(log.consumer.size(), 9u);
  std::int64_t previous = std::numeric_limits<std::int64_t>::min();
  for (const auto& seen : log.consumer) {
    // Every producer sample stamped in [previous step, this step) and nothing else: at t = 0.5
    // the one stamped 0.5 (same tick) is not yet visible.
    std::vector<std::int64_t> expected;
    for (const auto t : log.producer_steps) {
      if (t >= previous && t < seen.now_ns) expected.push_back(t);
    }
    std::vector<std::int64_t> got;
    for (const auto& [stamp, heading] : seen.samples) {
      got.push_back(stamp);
      EXPECT_DOUBLE_EQ(heading, static_cast<double>(stamp / 100'000'000));
    }
    EXPECT_EQ(got, expected) << "at t = " << ns_to_s(seen.now_ns) << " s";
    previous = seen.now_ns;
  }
}

TEST(Lockstep, RunsRepeatBitForBit) {
  Log a, b;
  run_pair(a);
  run_pair(b);
  ASSERT_EQ(a.consumer.size(), b.consumer.size());
  for (std::size_t k = 0; k < a.consumer.size(); ++k) {
    EXPECT_EQ(a.consumer[k].now_ns, b.consumer[k].now_ns);
    EXPECT_EQ(a.consumer[k].samples, b.consumer[k].samples);
  }
}

TEST(Lockstep, AHungComponentIsAReportedFaultNotAHang) {
  const ComponentConfig hc = config("hanger");
  auto hanger = std::make_unique<Hanger>();
  Hanger* raw = hanger.get();
  ComponentHost::Instances instances;
  instances.emplace_back(&hc, std::move(hanger));
  ComponentHost host(std::move(instances), lockstep_options({"hanger"}, 10.0));
  const auto t0 = std::chrono::steady_clock::now();
  host.start();
  ASSERT_TRUE(eventually([&] { return host.failed(); }, 10s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s) << "timeout 1 s";
  EXPECT_TRUE(host.hung());
  EXPECT_NE(host.reason().find("hanger"), std::string::npos) << host.reason();
  EXPECT_NE(host.reason().find("hangs"), std::string::npos) << host.reason();
  {
    std::lock_guard<std::mutex> lock(raw->mutex);
    raw->released = true;
  }
  raw->cv.notify_all();
  host.request_stop();
  host.join();
}

TEST(Lockstep, AMissingInstanceIsNamedAfterTheStartupTimeout) {
  Log log;
  const ComponentConfig pc = config("producer");
  ComponentHost::Instances instances;
  instances.emplace_back(&pc, std::make_unique<Producer>(log, 10.0));
  ComponentHost host(std::move(instances), lockstep_options({"producer", "ghost"}, 10.0));
  host.start();
  ASSERT_TRUE(eventually([&] { return host.failed(); }, 10s));
  EXPECT_NE(host.reason().find("ghost"), std::string::npos) << host.reason();
  EXPECT_TRUE(log.producer_steps.empty()) << "the clock never started";
  host.request_stop();
  host.join();
}

// A consumer in real time behind a writer of bad samples: none reaches it, each is counted
// under its topic and reason in the consumer's health.
TEST(ValidatedReads, BadSamplesAreCountedPerReasonAndNeverTaken) {
  Log log;
  const ComponentConfig cc = config("consumer");
  ComponentHost::Instances instances;
  instances.emplace_back(&cc, std::make_unique<Consumer>(log, 50.0));
  Participant observer(kDomain, "observer");
  auto health = observer.reader(topics::kHealth, 256);
  ComponentHost host(std::move(instances), {kDomain, Network::kLocal, 0.1});
  host.start();
  RealTimeClock clock;
  Participant injector(kDomain, "injector", Network::kLocal, &clock);
  auto writer = injector.writer(topics::kCompass, {common::SOURCE_REAL, "compass1"});
  ASSERT_TRUE(eventually([&] { return writer.matched() >= 1; }));
  auto send = [&](double heading, std::int64_t ahead_ns = 0) {
    sensors::Heading h;
    h.heading_deg(heading);
    writer.write_stamped(h, clock.now_ns() + ahead_ns);
  };
  // Discovery is asymmetric: the writer can have matched the reader before the reader knows the
  // writer, and a best-effort sample (the sensor profile) sent then is dropped. So a good sample
  // goes out until the consumer has taken one: the path is up both ways.
  auto consumer_took_one = [&] {
    std::lock_guard<std::mutex> lock(log.mutex);
    for (const auto& seen : log.consumer) {
      if (!seen.samples.empty()) return true;
    }
    return false;
  };
  ASSERT_TRUE(eventually([&] {
    send(10.0);
    return consumer_took_one();
  }));
  send(std::nan(""));
  send(std::numeric_limits<double>::infinity());
  send(400.0);
  send(20.0, 3'600'000'000'000);  // an hour ahead of the scenario clock
  send(30.0);
  std::optional<system::Health> last;
  ASSERT_TRUE(eventually([&] {
    for (auto& h : health.take()) {
      if (h.header().source_id() == "consumer") last = h;
    }
    return last && last->rejected() == 4;
  }));
  std::map<std::string, std::uint64_t> reasons;
  for (const auto& r : last->rejects()) {
    EXPECT_EQ(r.topic(), topics::kCompass.info.name);
    reasons[r.reason()] = r.count();
  }
  EXPECT_EQ(reasons["heading_deg: not finite"], 2u);
  EXPECT_EQ(reasons["heading_deg: outside [0, 360)"], 1u);
  ASSERT_EQ(reasons.size(), 3u);
  EXPECT_NE(last->last_reject().find(topics::kCompass.info.name), std::string::npos);
  EXPECT_TRUE(last->last_error().empty()) << "a rejection is not an error: " << last->last_error();
  host.request_stop();
  host.join();
  std::vector<double> taken;
  for (const auto& seen : log.consumer) {
    for (const auto& s : seen.samples) taken.push_back(s.second);
  }
  // The good samples only: the 10s of the handshake, then 30.
  ASSERT_GE(taken.size(), 2u);
  EXPECT_EQ(taken.back(), 30.0);
  taken.pop_back();
  for (double h : taken) EXPECT_EQ(h, 10.0);
}

}  // namespace
}  // namespace devre
