#include "devre/runtime/host.h"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <iterator>
#include <map>
#include <mutex>
#include <set>

namespace devre {

namespace {
using steady = std::chrono::steady_clock;
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

steady::duration wall(double s) { return std::chrono::duration_cast<steady::duration>(std::chrono::duration<double>(s)); }

std::string join_names(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

void add_marks(Marks& marks, const std::vector<system::WriterMark>& list) {
  for (const auto& m : list) marks[m.topic()][m.source_id()] = m.seq();
}

using Totals = std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>>;

void add_counts(Totals& totals, const Totals& more) {
  for (const auto& [topic, wr] : more) {
    totals[topic].first += wr.first;
    totals[topic].second += wr.second;
  }
}

std::vector<system::EndpointCount> to_idl(const Totals& totals) {
  std::vector<system::EndpointCount> out;
  for (const auto& [topic, wr] : totals) {
    system::EndpointCount c;
    c.topic(topic);
    c.writers(wr.first);
    c.readers(wr.second);
    out.push_back(std::move(c));
  }
  return out;
}

Totals from_idl(const std::vector<system::EndpointCount>& list) {
  Totals t;
  for (const auto& c : list) t[c.topic()] = {c.writers(), c.readers()};
  return t;
}
}  // namespace

struct ComponentHost::Slot {
  const ComponentConfig* config;
  std::unique_ptr<Component> component;
  std::thread thread;
  Wakeup wakeup;
  std::mutex mutex;
  std::condition_variable cv;
  bool activated = false;  // activation finished, successfully or not
  bool ok = false;         // activation succeeded
  std::unique_ptr<Participant> bus;
  HealthBook book;
  std::unique_ptr<Context> ctx;
  // Lockstep: the component steps at next_due_ns = round(k * period) on the scenario clock.
  double period_ns = 0.0;
  std::uint64_t k = 0;
  std::int64_t next_due_ns = 0;
  std::uint64_t steps = 0;              // lockstep: steps taken and their wall time
  steady::duration step_time{};
};

// A site of a lockstep run, as the master sees it.
struct ComponentHost::Site {
  std::vector<std::string> components;
  Totals endpoints;
  bool matched = false;
  std::uint64_t acked = 0;
  std::int64_t next_due_ns = 0;
  std::vector<system::WriterMark> marks;
};

ComponentHost::ComponentHost(Instances instances, HostOptions options) : options_(std::move(options)) {
  if (options_.clock.mode == ClockOptions::Mode::kLockstep) {
    auto c = std::make_unique<LockstepClock>(options_.clock.speed);
    lockstep_clock_ = c.get();
    clock_ = std::move(c);
  } else {
    clock_ = std::make_unique<RealTimeClock>();
  }
  std::set<std::string> local;
  for (auto& [config, component] : instances) {
    auto slot = std::make_unique<Slot>();
    slot->config = config;
    slot->component = std::move(component);
    local.insert(config->name);
    slots_.push_back(std::move(slot));
  }
  in_process_ = options_.clock.master;
  for (const auto& name : options_.clock.expected) in_process_ = in_process_ && local.count(name) > 0;
}

ComponentHost::~ComponentHost() {
  request_stop();
  join();
}

void ComponentHost::start() {
  for (auto& slot : slots_) {
    Slot* s = slot.get();
    s->thread = std::thread([this, s] { run(*s); });
  }
  for (auto& slot : slots_) {
    std::unique_lock<std::mutex> lock(slot->mutex);
    slot->cv.wait(lock, [&] { return slot->activated; });
  }
  if (failed_.load()) return;
  if (lockstep_clock_ != nullptr) {
    {
      std::lock_guard<std::mutex> lock(watchdog_mutex_);
      scheduler_started_ = true;
    }
    scheduler_ = std::thread([this] { run_lockstep(); });
  }
}

void ComponentHost::request_stop() {
  stop_.store(true);
  for (auto& slot : slots_) {
    slot->wakeup.notify();
    std::lock_guard<std::mutex> lock(slot->mutex);
    slot->cv.notify_all();
  }
}

void ComponentHost::join() {
  if (scheduler_.joinable()) scheduler_.join();
  for (auto& slot : slots_) {
    if (slot->thread.joinable()) slot->thread.join();
  }
}

std::string ComponentHost::reason() const {
  std::lock_guard<std::mutex> lock(reason_mutex_);
  return reason_;
}

std::vector<ComponentHost::StepProfile> ComponentHost::profile() const {
  std::vector<StepProfile> out;
  for (const auto& slot : slots_) {
    out.push_back({slot->config->name, slot->steps, std::chrono::duration<double>(slot->step_time).count()});
  }
  return out;
}

std::int64_t ComponentHost::scenario_ns() const { return clock_->now_ns() - clock_->epoch_ns(); }

void ComponentHost::finish(bool failed, const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(reason_mutex_);
    if (reason_.empty()) reason_ = why;
  }
  if (failed) {
    spdlog::error("{}", why);
    failed_.store(true);
  } else {
    spdlog::info("{}", why);
  }
  finished_.store(true);
}

namespace {

void publish_health(Writer<system::Health>* writer, const ComponentConfig& config, Participant& bus,
                    const HealthBook& book, system::ComponentState state, std::uint64_t overruns, double uptime_s) {
  if (writer == nullptr || !*writer) return;
  system::Health h;
  h.kind(config.kind);
  h.state(state == system::STATE_ACTIVE && book.fault() ? system::STATE_FAULT : state);
  h.samples_in(bus.counters().samples_in.load());
  h.samples_out(bus.counters().samples_out.load());
  h.rejected(book.rejected());
  h.errors(book.errors());
  h.deadline_missed(bus.counters().deadline_missed.load());
  h.overruns(overruns);
  h.uptime_s(uptime_s);
  h.last_error(book.last_error());
  h.last_reject(book.last_reject());
  for (const auto& [key, n] : book.rejects()) {
    system::RejectCount c;
    c.topic(key.first);
    c.reason(key.second);
    c.count(n);
    h.rejects().push_back(std::move(c));
  }
  h.skipped_s(ns_to_s(book.skipped_ns()));
  h.links(book.links());
  writer->write(h);
}

}  // namespace

void ComponentHost::run(Slot& slot) {
  const ComponentConfig& config = *slot.config;
  auto mark_activated = [&slot](bool ok) {
    std::lock_guard<std::mutex> lock(slot.mutex);
    slot.activated = true;
    slot.ok = ok;
    slot.cv.notify_all();
  };
  const bool lockstep = lockstep_clock_ != nullptr;
  try {
    slot.bus = std::make_unique<Participant>(options_.domain_id, config.name, participant_network(), clock_.get());
    if (lockstep) {
      slot.bus->enable_lockstep(in_process_);
      slot.bus->set_marks(&marks_);
    }
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", config.name, e.what());
    failed_.store(true);
    mark_activated(false);
    arrive_deactivated();
    return;
  }
  Participant& bus = *slot.bus;
  HealthBook& book = slot.book;
  slot.ctx = std::make_unique<Context>(config, bus, book, slot.wakeup);
  Context& ctx = *slot.ctx;
  bus.set_reject_sink([&ctx](const std::string& topic, const std::string& field, const std::string& why) {
    ctx.reject(topic, field, why);
  });
  std::unique_ptr<Writer<system::Health>> health;
  try {
    health = std::make_unique<Writer<system::Health>>(bus.writer(topics::kHealth, ctx.identity(), /*tracked=*/false));
  } catch (const std::exception& e) {
    // The component can still do its work; only its heartbeat is missing.
    ctx.error(std::string("no health heartbeat: ") + e.what());
  }
  Writer<system::Health>* hw = health.get();
  std::uint64_t overruns = 0;
  const auto started = steady::now();
  auto uptime = [&] { return std::chrono::duration<double>(steady::now() - started).count(); };
  auto guarded = [&](const char* hook, auto&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      book.fail(std::string(hook) + " failed: " + e.what());
      spdlog::error("{}: {} failed: {}", config.name, hook, e.what());
      book.error(std::string(hook) + " failed: " + e.what());
      return false;
    }
  };

  if (!guarded("activation", [&] { slot.component->activate(ctx); })) {
    publish_health(hw, config, bus, book, system::STATE_FAULT, overruns, uptime());
    failed_.store(true);
    mark_activated(false);
    if (hw != nullptr) hw->wait_acknowledged(std::chrono::milliseconds(500));
    arrive_deactivated();
    std::lock_guard<std::mutex> teardown(teardown_mutex_);
    guarded("shutdown", [&] { slot.component->shutdown(); });
    health.reset();
    slot.bus.reset();
    return;
  }
  publish_health(hw, config, bus, book, system::STATE_ACTIVE, overruns, uptime());
  spdlog::info("{} ({}) active at {} Hz on domain {}{}", config.name, config.kind, slot.component->rate_hz(),
               options_.domain_id, lockstep ? " (lockstep)" : "");
  slot.period_ns = 1e9 / slot.component->rate_hz();
  slot.k = 0;
  slot.next_due_ns = 0;
  mark_activated(true);

  const auto heartbeat = wall(options_.heartbeat_period_s);
  auto next_heartbeat = steady::now() + heartbeat;
  auto step_once = [&] {
    try {
      slot.component->step(ctx);
    } catch (const std::exception& e) {
      ctx.error(std::string("step failed: ") + e.what());
    }
  };

  if (!lockstep) {
    const auto period = wall(1.0 / slot.component->rate_hz());
    auto next = steady::now();
    bool periodic = true;
    bool fault_seen = book.fault();
    while (!stop_.load()) {
      step_once();
      auto now = steady::now();
      // A fault that begins or ends (a device lost, data back) is a state change: said at once.
      if (now >= next_heartbeat || book.fault() != fault_seen) {
        fault_seen = book.fault();
        publish_health(hw, config, bus, book, system::STATE_ACTIVE, overruns, uptime());
        next_heartbeat = now + heartbeat;
      }
      // Periods are counted from the start; a periodic step that ends past the next period is an
      // overrun. A step woken by a sample does not use up the period it falls in.
      if (periodic) {
        next += period;
        if (next < now) {
          ++overruns;
          next = now + period;
        }
      }
      periodic = false;
      // Sleep until the next period; a sample that asks for it wakes the component sooner, a
      // heartbeat only publishes and goes back to sleep.
      while (!stop_.load()) {
        const bool notified = slot.wakeup.wait_until(std::min(next, next_heartbeat));
        now = steady::now();
        if (now >= next_heartbeat) {
          publish_health(hw, config, bus, book, system::STATE_ACTIVE, overruns, uptime());
          next_heartbeat = now + heartbeat;
        }
        if (now >= next) {
          periodic = true;
          break;
        }
        if (notified) break;
      }
    }
  } else {
    // Lockstep: the scheduler thread steps the component (step_due); this thread only sends its
    // heartbeats until the stop.
    std::unique_lock<std::mutex> lock(slot.mutex);
    while (!stop_.load()) {
      slot.cv.wait_until(lock, next_heartbeat, [&] { return stop_.load(); });
      if (stop_.load()) break;
      lock.unlock();
      publish_health(hw, config, bus, book, system::STATE_ACTIVE, overruns, uptime());
      lock.lock();
      next_heartbeat = steady::now() + heartbeat;
    }
    lock.unlock();
    // A signal sets stop_ in the middle of a tick: the scheduler may still step this component
    // or read its writers' marks. Deactivate and delete the participant only once it has left
    // (a SIGTERM to a paced lockstep run crashed here), or given up on a step that hangs.
    std::unique_lock<std::mutex> scheduler(watchdog_mutex_);
    while (scheduler_started_ && !scheduler_done_ && !hung_.load()) {
      watchdog_cv_.wait_for(scheduler, std::chrono::milliseconds(50));
    }
  }

  guarded("deactivate", [&] { slot.component->deactivate(ctx); });
  publish_health(hw, config, bus, book, system::STATE_FINISHED, overruns, uptime());
  // The last heartbeat must reach the monitors before its writer goes.
  if (hw != nullptr) hw->wait_acknowledged(std::chrono::milliseconds(1000));
  // No component deletes its entities while another still writes (a last zero command is
  // delivered into the reader inside write()), and one at a time: Fast DDS 2.9 can crash when
  // participants of one process remove endpoints at the same moment (seen: a segmentation fault
  // in the intra-process delivery of discovery data during a concurrent deletion).
  arrive_deactivated();
  std::lock_guard<std::mutex> teardown(teardown_mutex_);
  guarded("shutdown", [&] { slot.component->shutdown(); });
  health.reset();
  slot.bus.reset();
  spdlog::info("{} stopped", config.name);
}

void ComponentHost::arrive_deactivated() {
  std::unique_lock<std::mutex> lock(barrier_mutex_);
  ++deactivated_;
  barrier_cv_.notify_all();
  // A component stuck in a step never arrives: the others go on after a while.
  barrier_cv_.wait_for(lock, std::chrono::seconds(3), [&] { return deactivated_ >= slots_.size(); });
}

// ---------------------------------------------------------------------------------------------
// Lockstep

void ComponentHost::run_lockstep() {
  // A component that never returns from step() blocks the clock: the watchdog names it.
  std::thread watchdog([this] {
    const auto limit = wall(options_.clock.timeout_s);
    std::uint64_t seen = progress_.load();
    auto since = steady::now();
    std::unique_lock<std::mutex> lock(watchdog_mutex_);
    while (!scheduler_done_) {
      watchdog_cv_.wait_for(lock, std::chrono::milliseconds(50));
      const std::uint64_t now_progress = progress_.load();
      if (now_progress != seen) {
        seen = now_progress;
        since = steady::now();
        continue;
      }
      const Slot* s = stepping_.load(std::memory_order_acquire);
      if (s != nullptr && steady::now() - since > limit && !hung_.load()) {
        hung_.store(true);
        lock.unlock();
        finish(true, "lockstep: " + s->config->name + " has not returned from its step at t = " +
                         std::to_string(ns_to_s(clock_->now_ns())) + " s for " +
                         std::to_string(static_cast<int>(options_.clock.timeout_s)) + " s: it hangs");
        lock.lock();
      }
    }
  });
  // The protocol's own participant and endpoints live here, so that they are deleted under the
  // teardown lock like every component's (see run()).
  std::unique_ptr<Participant> proto;
  Wakeup wake;
  Reader<system::LockstepAck> acks;
  Writer<system::Clock> ticks_out;
  Reader<system::Clock> ticks_in;
  Writer<system::LockstepAck> ack_out;
  try {
    const ClockOptions& co = options_.clock;
    proto = std::make_unique<Participant>(options_.domain_id, "lockstep@" + co.site, participant_network(), clock_.get());
    proto->enable_lockstep();
    proto->set_stamp_tolerance_ns(kNever / 4);
    if (co.master) {
      acks = proto->reader(topics::kLockstep, 4096, &wake);
      ticks_out = proto->writer(topics::kSimClock, {common::SOURCE_VIRTUAL, "lockstep@" + co.site}, false);
      lockstep_master(wake, acks, ticks_out);
    } else {
      ticks_in = proto->reader(topics::kSimClock, 1 << 16, &wake);
      ack_out = proto->writer(topics::kLockstep, {common::SOURCE_VIRTUAL, co.site}, false);
      lockstep_follower(wake, ticks_in, ack_out);
    }
  } catch (const std::exception& e) {
    finish(true, std::string("lockstep: ") + e.what());
  }
  {
    std::lock_guard<std::mutex> teardown(teardown_mutex_);
    acks.reset();
    ticks_out.reset();
    ticks_in.reset();
    ack_out.reset();
    proto.reset();
  }
  {
    std::lock_guard<std::mutex> lock(watchdog_mutex_);
    scheduler_done_ = true;
  }
  watchdog_cv_.notify_all();
  watchdog.join();
}

void ComponentHost::relax_local_topics(const Totals& totals) {
  if (in_process_) return;  // already best effort
  // Through a discovery server (Fast DDS 2.9) endpoints made after the first discovery are not
  // always relayed: three_host_test's discovery-server case saw the simulator site's recreated
  // reader of sim/thrusters never match its writer beside it (in 1 of 3 runs after the lockstep
  // case, either order of recreation), and the run stopped at start-up. Such a lab keeps its
  // site-local topics reliable: slower, and every endpoint discovered once.
  if (const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
      options_.network == Network::kLab && servers != nullptr && *servers != '\0') {
    spdlog::info("lockstep: through a discovery server: this site's own topics stay reliable");
    return;
  }
  Totals local;
  for (const auto& slot : slots_) add_counts(local, slot->bus->endpoint_counts());
  // A reader whose topic is written in this process only is served inside write() (best effort,
  // lossless); a writer whose readers are all here too needs the reliable protocol for nobody. So
  // a topic written here and read elsewhere as well (a recorder on the surface site records
  // everything) keeps a reliable writer for its remote readers and best-effort readers here.
  std::set<std::string, std::less<>> readers, writers;
  for (const auto& [topic, counts] : local) {
    const auto it = totals.find(topic);
    const TopicInfo* info = topics::find(topic);
    if (it == totals.end() || info == nullptr || info->profile == qos::kLatched) continue;
    const auto [local_writers, local_readers] = counts;
    if (local_writers > 0 && it->second.first == local_writers && local_readers > 0) readers.insert(topic);
    if (it->second == counts) writers.insert(topic);
  }
  auto list = [](const std::set<std::string, std::less<>>& topics) {
    std::string out;
    for (const auto& t : topics) out += (out.empty() ? "" : ", ") + t;
    return out;
  };
  if (!writers.empty()) spdlog::info("lockstep: topics of this site only, best effort: {}", list(writers));
  std::set<std::string, std::less<>> read_only;
  std::set_difference(readers.begin(), readers.end(), writers.begin(), writers.end(),
                      std::inserter(read_only, read_only.end()));
  if (!read_only.empty()) {
    spdlog::info("lockstep: written on this site and read elsewhere too, best-effort readers here: {}", list(read_only));
  }
  // Every reader before any writer (Participant::relax says why).
  for (const auto& slot : slots_) slot->bus->relax(readers, Participant::Endpoints::kReaders);
  for (const auto& slot : slots_) slot->bus->relax(writers, Participant::Endpoints::kWriters);
}

std::string ComponentHost::step_due(std::int64_t t) {
  const auto timeout = wall(options_.clock.timeout_s);
  std::vector<Slot*> due;
  for (auto& slot : slots_) {
    if (slot->next_due_ns == t) due.push_back(slot.get());
  }
  // One after another in this thread: a step sees only samples written before the tick, so the
  // order does not change what any component computes, and no thread hand-off is paid.
  for (Slot* s : due) {
    std::string missing;
    const auto t0 = steady::now();
    if (!s->bus->wait_marks(marks_, t0 + timeout, &missing)) {
      return s->config->name + " waited " + std::to_string(static_cast<int>(options_.clock.timeout_s)) +
             " s for its inputs: " + missing;
    }
    stepping_.store(s, std::memory_order_release);
    try {
      s->component->step(*s->ctx);
    } catch (const std::exception& e) {
      s->ctx->error(std::string("step failed: ") + e.what());
    }
    stepping_.store(nullptr, std::memory_order_release);
    progress_.fetch_add(1, std::memory_order_relaxed);
    s->step_time += steady::now() - t0;
    ++s->steps;
  }
  for (Slot* s : due) {
    ++s->k;
    s->next_due_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(s->k) * s->period_ns));
  }
  return "";
}

void ComponentHost::lockstep_master(Wakeup& wake, Reader<system::LockstepAck>& acks, Writer<system::Clock>& ticks_out) {
  const ClockOptions& co = options_.clock;

  std::map<std::string, Site> sites;
  std::set<std::string> local;
  for (const auto& slot : slots_) local.insert(slot->config->name);
  std::string fault;
  auto handle = [&](const system::LockstepAck& a, bool running) {
    const std::string& name = a.header().source_id();
    switch (a.phase()) {
      case system::LOCKSTEP_READY: {
        if (running && !sites.count(name)) {
          spdlog::warn("lockstep: site {} came up after the start; ignored", name);
          return;
        }
        Site& s = sites[name];
        s.components = a.components();
        s.endpoints = from_idl(a.endpoints());
        break;
      }
      case system::LOCKSTEP_MATCHED:
      case system::LOCKSTEP_DONE: {
        auto it = sites.find(name);
        if (it == sites.end()) return;
        it->second.matched = true;
        it->second.acked = a.tick();
        it->second.next_due_ns = a.next_due_ns();
        it->second.marks = a.marks();
        break;
      }
      case system::LOCKSTEP_FAULT:
        if (fault.empty()) fault = "site " + name + ": " + a.error();
        break;
    }
  };
  auto drain = [&](bool running) {
    for (const auto& a : acks.take()) handle(a, running);
  };
  auto publish = [&](system::Clock& c) {
    c.lockstep(true);
    c.rate(co.speed);
    c.epoch_ns(0);
    ticks_out.write_stamped(c, c.scenario_time_ns());
  };
  std::optional<steady::time_point> ticking_since;
  auto stop_all = [&](const std::string& why, bool failed) {
    if (ticking_since) tick_wall_s_.store(std::chrono::duration<double>(steady::now() - *ticking_since).count());
    system::Clock c;
    c.phase(system::CLOCK_STOP);
    c.scenario_time_ns(clock_->now_ns());
    c.tick(ticks_.load());
    c.reason((failed ? "fault: " : "") + why);
    publish(c);
    ticks_out.wait_acknowledged(std::chrono::milliseconds(2000));
    finish(failed, "lockstep: " + why);
  };

  // 1. Every instance of the run is hosted somewhere.
  const auto startup_deadline = steady::now() + wall(co.startup_timeout_s);
  for (;;) {
    drain(false);
    std::vector<std::string> missing;
    std::map<std::string, std::string> where;
    for (const auto& n : local) where[n] = co.site;
    for (const auto& [site, s] : sites) {
      for (const auto& n : s.components) {
        if (where.count(n) && where[n] != site) {
          stop_all("instance " + n + " is hosted twice (sites " + where[n] + " and " + site + ")", true);
          return;
        }
        where[n] = site;
      }
    }
    for (const auto& n : co.expected) {
      if (!where.count(n)) missing.push_back(n);
    }
    if (!fault.empty()) return stop_all(fault, true);
    if (missing.empty()) break;
    if (stop_.load()) return stop_all("stopped before the start", false);
    if (steady::now() > startup_deadline) {
      return stop_all("no site hosts " + join_names(missing) + " after " + std::to_string(static_cast<int>(co.startup_timeout_s)) +
                          " s: start their sites (devre node --scenario S --site NAME --clock lockstep)",
                      true);
    }
    wake.wait_until(steady::now() + std::chrono::milliseconds(20));
  }

  // 2. Every endpoint matches its peers (else the first samples could be lost to discovery).
  Totals totals;
  for (const auto& slot : slots_) add_counts(totals, slot->bus->endpoint_counts());
  for (const auto& [name, s] : sites) add_counts(totals, s.endpoints);
  relax_local_topics(totals);
  auto publish_match = [&] {
    system::Clock c;
    c.phase(system::CLOCK_MATCH);
    c.endpoints(to_idl(totals));
    publish(c);
  };
  const auto match_deadline = steady::now() + wall(co.startup_timeout_s);
  while (ticks_out.matched() < sites.size()) {
    if (steady::now() > match_deadline || stop_.load()) return stop_all("the other sites never subscribed to sim/clock", true);
    wake.wait_until(steady::now() + std::chrono::milliseconds(5));
  }
  publish_match();
  for (;;) {
    std::size_t ready_again = 0;
    for (const auto& a : acks.take()) {
      if (a.phase() == system::LOCKSTEP_READY) ++ready_again;  // it missed the match: say it again
      handle(a, true);
    }
    if (ready_again > 0) publish_match();
    if (!fault.empty()) return stop_all(fault, true);
    std::string why;
    bool all = true;
    for (const auto& slot : slots_) all = all && slot->bus->endpoints_matched(totals, &why);
    for (const auto& [name, s] : sites) {
      if (!s.matched) {
        all = false;
        why = "site " + name + " has not matched";
      }
    }
    if (all) break;
    if (stop_.load()) return stop_all("stopped before the start", false);
    if (steady::now() > match_deadline) return stop_all("endpoints never matched: " + why, true);
    wake.wait_until(steady::now() + std::chrono::milliseconds(2));
  }
  spdlog::info("lockstep: {} site(s) matched; clock starts{}", sites.size() + 1,
               co.speed > 0 ? " at " + std::to_string(co.speed) + "x real time" : " (as fast as possible)");

  // 3. Ticks.
  const std::int64_t end_ns = co.duration_s > 0 ? s_to_ns(co.duration_s) : kNever;
  const auto wall_start = steady::now();
  ticking_since = wall_start;
  const auto timeout = wall(co.timeout_s);
  for (std::uint64_t tick = 1;; ++tick) {
    std::int64_t t = kNever;
    for (const auto& slot : slots_) t = std::min(t, slot->next_due_ns);
    for (const auto& [name, s] : sites) t = std::min(t, s.next_due_ns);
    if (t > end_ns) return stop_all("duration reached (" + std::to_string(co.duration_s) + " s of scenario time)", false);
    if (stop_.load()) return stop_all("stopped at t = " + std::to_string(ns_to_s(clock_->now_ns())) + " s", false);
    if (co.speed > 0) std::this_thread::sleep_until(wall_start + wall(ns_to_s(t) / co.speed));

    marks_.clear();
    for (const auto& slot : slots_) add_marks(marks_, slot->bus->writer_marks());
    std::vector<std::string> due_sites;
    for (const auto& [name, s] : sites) {
      add_marks(marks_, s.marks);
      if (s.next_due_ns == t) due_sites.push_back(name);
    }
    lockstep_clock_->set_ns(t);
    system::Clock c;
    c.phase(system::CLOCK_TICK);
    c.tick(tick);
    c.scenario_time_ns(t);
    c.due(due_sites);
    for (const auto& [topic, writers] : marks_) {
      for (const auto& [source, seq] : writers) {
        system::WriterMark m;
        m.topic(topic);
        m.source_id(source);
        m.seq(seq);
        c.marks().push_back(std::move(m));
      }
    }
    if (!due_sites.empty()) publish(c);

    // Local components that are due.
    if (const std::string e = step_due(t); !e.empty()) return stop_all(e, true);
    // Remote sites that were due.
    const auto site_deadline = steady::now() + timeout;
    for (;;) {
      drain(true);
      if (!fault.empty()) return stop_all(fault, true);
      std::vector<std::string> late;
      for (const auto& n : due_sites) {
        if (sites[n].acked < tick) late.push_back(n);
      }
      if (late.empty()) break;
      if (stop_.load()) return stop_all("stopped at t = " + std::to_string(ns_to_s(t)) + " s", false);
      if (steady::now() > site_deadline) {
        std::string who;
        for (const auto& n : late) who += (who.empty() ? "" : "; ") + n + " (" + join_names(sites[n].components) + ")";
        return stop_all("site " + who + " did not finish tick " + std::to_string(tick) + " (t = " +
                            std::to_string(ns_to_s(t)) + " s) within " + std::to_string(static_cast<int>(co.timeout_s)) +
                            " s: it died or hangs",
                        true);
      }
      wake.wait_until(std::min(site_deadline, steady::now() + std::chrono::milliseconds(50)));
    }
    ticks_.store(tick);
  }
}

void ComponentHost::lockstep_follower(Wakeup& wake, Reader<system::Clock>& ticks_in,
                                      Writer<system::LockstepAck>& ack_out) {
  const ClockOptions& co = options_.clock;

  auto local_marks = [&] {
    std::vector<system::WriterMark> out;
    for (const auto& slot : slots_) {
      auto m = slot->bus->writer_marks();
      out.insert(out.end(), m.begin(), m.end());
    }
    return out;
  };
  auto next_due = [&] {
    std::int64_t t = kNever;
    for (const auto& slot : slots_) t = std::min(t, slot->next_due_ns);
    return t;
  };
  auto send = [&](system::LockstepPhase phase, std::uint64_t tick, const std::string& error = "") {
    system::LockstepAck a;
    a.phase(phase);
    a.tick(tick);
    a.next_due_ns(next_due());
    if (phase == system::LOCKSTEP_READY) {
      for (const auto& slot : slots_) a.components().push_back(slot->config->name);
      Totals t;
      for (const auto& slot : slots_) add_counts(t, slot->bus->endpoint_counts());
      a.endpoints(to_idl(t));
    }
    if (phase == system::LOCKSTEP_MATCHED || phase == system::LOCKSTEP_DONE) a.marks(local_marks());
    a.error(error);
    ack_out.write_stamped(a, clock_->now_ns());
  };
  auto fail = [&](const std::string& why) {
    send(system::LOCKSTEP_FAULT, ticks_.load(), why);
    ack_out.wait_acknowledged(std::chrono::milliseconds(1000));
    finish(true, "lockstep: " + why);
  };
  auto is_master = [](const system::Clock& c) { return c.lockstep() && c.phase() != system::CLOCK_RUNNING; };

  // 1. Say who we are until the master answers with the match.
  const auto startup_deadline = steady::now() + wall(co.startup_timeout_s);
  std::optional<system::Clock> match;
  auto next_ready = steady::now();
  while (!match) {
    if (stop_.load()) return fail("stopped by signal before the start");
    if (steady::now() > startup_deadline) {
      return finish(true, "lockstep: no lockstep master answered within " +
                              std::to_string(static_cast<int>(co.startup_timeout_s)) +
                              " s: start the site that hosts the dynamics engine (or a clock component) with --clock lockstep");
    }
    if (steady::now() >= next_ready) {
      send(system::LOCKSTEP_READY, 0);
      next_ready = steady::now() + std::chrono::milliseconds(50);
    }
    for (auto& c : ticks_in.take()) {
      if (!is_master(c)) continue;
      if (c.phase() == system::CLOCK_MATCH) match = c;
      else if (c.phase() == system::CLOCK_STOP) return finish(c.reason().rfind("fault", 0) == 0, "lockstep: master: " + c.reason());
    }
    wake.wait_until(std::min(next_ready, steady::now() + std::chrono::milliseconds(20)));
  }
  const Totals totals = from_idl(match->endpoints());
  relax_local_topics(totals);
  for (;;) {
    std::string why;
    bool all = true;
    for (const auto& slot : slots_) all = all && slot->bus->endpoints_matched(totals, &why);
    if (all) break;
    if (stop_.load()) return fail("stopped by signal before the start");
    if (steady::now() > startup_deadline) return fail("endpoints never matched: " + why);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  send(system::LOCKSTEP_MATCHED, 0);

  // 2. Ticks.
  const auto timeout = wall(co.timeout_s);
  auto last_heard = steady::now();
  for (;;) {
    if (stop_.load()) return fail("stopped by signal at t = " + std::to_string(ns_to_s(clock_->now_ns())) + " s");
    auto got = ticks_in.take();
    if (got.empty()) {
      if (steady::now() - last_heard > timeout) {
        return finish(true, "lockstep: no tick from the master for " + std::to_string(static_cast<int>(co.timeout_s)) +
                                " s (last t = " + std::to_string(ns_to_s(clock_->now_ns())) + " s): it died or hangs");
      }
      wake.wait_until(steady::now() + std::chrono::milliseconds(50));
      continue;
    }
    last_heard = steady::now();
    for (auto& c : got) {
      if (!is_master(c)) continue;
      if (c.phase() == system::CLOCK_MATCH) {
        send(system::LOCKSTEP_MATCHED, 0);  // the master asked again (another site was late)
        continue;
      }
      if (c.phase() == system::CLOCK_STOP) {
        return finish(c.reason().rfind("fault", 0) == 0, "lockstep: master: " + c.reason());
      }
      if (std::find(c.due().begin(), c.due().end(), co.site) == c.due().end()) continue;
      const std::int64_t t = c.scenario_time_ns();
      marks_.clear();
      for (const auto& m : c.marks()) marks_[m.topic()][m.source_id()] = m.seq();
      lockstep_clock_->set_ns(t);
      bool any = false;
      for (const auto& slot : slots_) any = any || slot->next_due_ns == t;
      if (!any) return fail("tick " + std::to_string(c.tick()) + " at t = " + std::to_string(ns_to_s(t)) +
                            " s names this site but none of its components is due");
      if (const std::string e = step_due(t); !e.empty()) return fail(e);
      ticks_.store(c.tick());
      send(system::LOCKSTEP_DONE, c.tick());
    }
  }
}

void StopSignal::install() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int StopSignal::wait_for(std::chrono::milliseconds timeout) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  ts.tv_nsec = static_cast<long>((timeout.count() % 1000) * 1000000);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

}  // namespace devre
