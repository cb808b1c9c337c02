#include "devre/runtime/host.h"

#include <signal.h>
#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "devre/latency.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/security.h"
#include "host_internal.h"
#include "participant_ids.h"
#include "systemPubSubTypes.h"

namespace devre {

Ports heartbeat_ports() { return Ports{{std::string(topics::kHealth.info.name)}, {}}; }

Ports lockstep_ports() {
  const std::string clock(topics::kSimClock.info.name), acks(topics::kLockstep.info.name);
  return Ports{{clock, acks}, {clock, acks}};
}

Ports links_ports() { return Ports{{}, {std::string(topics::kFaults.info.name)}}; }

using host_detail::steady;
using host_detail::wall;
using host_detail::kNever;


ComponentHost::ComponentHost(Instances instances, HostOptions options) : options_(std::move(options)) {
  // Every component's participant, the lockstep protocol's, the links', and room for the tools
  // beside them: discovery on this machine must probe as many ids (a fleet has more than 32).
  participant_ids::widen(static_cast<int>(std::max(instances.size(), options_.clock.expected.size())) + 8);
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
  if (options_.links) {
    // One reader of the run's faults per process, for the links of every component it hosts.
    try {
      links_bus_ = std::make_unique<Participant>(options_.domain_id, std::string(kLinksParticipant) + "@" + options_.clock.site, participant_network(),
                                                 clock_.get());
      const auto& info = topics::kFaults.info;
      auto* t = links_bus_->topic(info, eprosima::fastdds::dds::TypeSupport(new system::FaultListPubSubType()));
      if (links_bus_->subscriber()->create_datareader(t, links_bus_->reader_qos(info), options_.links->listener(),
                                                      eprosima::fastdds::dds::StatusMask::data_available()) == nullptr) {
        throw BusError("cannot create the reader of " + std::string(info.name));
      }
    } catch (const std::exception& e) {
      spdlog::error("links: {}: run-time link faults will not be followed", e.what());
    }
  }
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

const HealthBook& ComponentHost::health(const std::string& name) const {
  for (const auto& slot : slots_) {
    if (slot->config->name == name) return slot->book;
  }
  throw std::out_of_range("this host runs no component named '" + name + "'");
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
  h.site(bus.site());
  h.link_dropped(bus.counters().link_dropped.load());
  h.link_delayed(bus.counters().link_delayed.load());
  std::vector<double> lat = bus.drive().drain_latencies_us();
  const LatencySummary l = summarize(lat);
  h.latency_samples(static_cast<std::uint32_t>(l.n));
  h.latency_p50_us(l.p50);
  h.latency_p99_us(l.p99);
  h.latency_max_us(l.max);
  const security::Refusals refused = security::refusals();
  h.security_refused(refused.count);
  h.last_refusal(refused.last);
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
    if (const Ports* ports = slot.component->ports()) {
      Ports own = *ports;
      slot.bus->set_ports(own.merge(heartbeat_ports()), config.name + " (a " + config.kind + ")");
    }
    if (options_.links) slot.bus->set_links(options_.links, std::string(options_.links->site_of(config.name)));
    slot.bus->set_vehicle(config.vehicle);
    if (lockstep) {
      slot.bus->enable_lockstep(in_process_);
      slot.bus->set_marks(&marks_);
    }
    std::set<std::string, std::less<>> driving;  // as its participant names them: its vehicle's
    for (const auto& name : slot.component->driving_inputs()) {
      const TopicInfo* declared = topics::find(name);
      driving.emplace(declared != nullptr ? slot.bus->scoped(*declared).name : name);
    }
    slot.bus->drive().set_topics(std::move(driving));
    slot.data = config.step.data();
    // In real time a driving sample steps the component at once, in the thread that delivered it.
    if (slot.data && !lockstep) slot.bus->drive().set_trigger([this, &slot] { trigger(slot); });
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", config.name, e.what());
    failed_.store(true);
    mark_activated(false);
    arrive_deactivated();
    arrive_released();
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
  // No component deletes its entities while another still writes (a last zero command is
  // delivered into the reader inside write()), and one at a time: Fast DDS 2.9 can crash when
  // participants of one process remove endpoints at the same moment (seen: a segmentation fault
  // in the intra-process delivery of discovery data during a concurrent deletion). And every
  // endpoint of the host goes before any participant: an endpoint deleted after a participant of
  // this process crashed in the gap its deletion sends a peer's discovery reader, the deleted
  // participant's (StatefulWriter::intraprocess_gap, when the peer had discovered it and not yet
  // heard it go; lockstep_test, about once in 300 runs under load).
  auto teardown = [&] {
    {
      std::lock_guard<std::mutex> lock(teardown_mutex_);
      guarded("shutdown", [&] { slot.component->shutdown(); });
      health.reset();
      slot.bus->release_endpoints();  // the component's readers and writers: it need not reset them
    }
    arrive_released();
    std::lock_guard<std::mutex> lock(teardown_mutex_);
    slot.bus.reset();
  };

  if (!guarded("activation", [&] { slot.component->activate(ctx); })) {
    publish_health(hw, config, bus, book, system::STATE_FAULT, overruns, uptime());
    failed_.store(true);
    mark_activated(false);
    if (hw != nullptr) hw->wait_acknowledged(std::chrono::milliseconds(500));
    arrive_deactivated();
    teardown();
    return;
  }
  publish_health(hw, config, bus, book, system::STATE_ACTIVE, overruns, uptime());
  spdlog::info("{} ({}) active at {} Hz on domain {}{}", config.name, config.kind, slot.component->rate_hz(),
               options_.domain_id, lockstep ? " (lockstep)" : "");
  slot.period_ns = 1e9 / slot.component->rate_hz();
  slot.k = 0;
  slot.next_due_ns = 0;
  slot.watchdog_ns = config.step.watchdog_s > 0 ? s_to_ns(config.step.watchdog_s)
                                                 : static_cast<std::int64_t>(std::llround(2 * slot.period_ns));
  if (slot.data) {
    // Data-triggered: no periodic steps; the first step comes with data, or the watchdog at its time.
    slot.next_due_ns = kNever;
    slot.next_watchdog_ns = slot.watchdog_ns;
  }
  slot.last_step.store(steady::now().time_since_epoch().count());
  slot.live.store(true, std::memory_order_release);
  mark_activated(true);

  const auto heartbeat = wall(options_.heartbeat_period_s);
  auto next_heartbeat = steady::now() + heartbeat;
  auto step_once = [&] {
    std::lock_guard<std::mutex> stepping(slot.step_mutex);
    step_slot(slot);
  };

  if (!lockstep && slot.data) {
    // Data-triggered in real time: driving samples step the component in the thread that delivers
    // them (trigger()); this thread steps it when that thread could not (it was stepping already),
    // on any other wake-up, and when the watchdog finds no step for watchdog_ns.
    const auto watchdog = std::chrono::nanoseconds(slot.watchdog_ns);
    // The last step's time plus the watchdog (a delivering thread's step moves it).
    auto watchdog_due = [&] { return steady::time_point(steady::duration(slot.last_step.load())) + watchdog; };
    bool fault_seen = book.fault();
    while (!stop_.load()) {
      bool due = false;
      while (!stop_.load() && !due) {
        const bool notified = slot.wakeup.wait_until(std::min(watchdog_due(), next_heartbeat));
        const auto now = steady::now();
        if (now >= next_heartbeat || book.fault() != fault_seen) {
          fault_seen = book.fault();
          publish_health(hw, config, bus, book, system::STATE_ACTIVE, overruns, uptime());
          next_heartbeat = now + heartbeat;
        }
        due = notified || now >= watchdog_due();
      }
      if (!stop_.load()) step_once();
    }
  } else if (!lockstep) {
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

  {
    std::lock_guard<std::mutex> stepping(slot.step_mutex);  // no delivered sample steps it from now on
    slot.live.store(false, std::memory_order_release);
  }
  guarded("deactivate", [&] { slot.component->deactivate(ctx); });
  publish_health(hw, config, bus, book, system::STATE_FINISHED, overruns, uptime());
  // The last heartbeat must reach the monitors before its writer goes.
  if (hw != nullptr) hw->wait_acknowledged(std::chrono::milliseconds(1000));
  arrive_deactivated();
  teardown();
  spdlog::info("{} stopped", config.name);
}

void ComponentHost::step_slot(Slot& slot) {
  try {
    slot.component->step(*slot.ctx);
  } catch (const std::exception& e) {
    slot.ctx->error(std::string("step failed: ") + e.what());
  }
  if (lockstep_clock_ == nullptr) slot.last_step.store(steady::now().time_since_epoch().count(), std::memory_order_relaxed);
}

void ComponentHost::trigger(Slot& slot) {
  if (!slot.live.load(std::memory_order_acquire)) return;
  std::unique_lock<std::mutex> stepping(slot.step_mutex, std::try_to_lock);
  // Stepping already (its own thread, or another delivering thread): that step may have taken its
  // inputs before this sample came, so its thread steps once more.
  if (!stepping.owns_lock()) return slot.wakeup.notify();
  if (!slot.live.load(std::memory_order_acquire)) return;
  const bool fault = slot.book.fault();
  step_slot(slot);
  if (slot.book.fault() != fault) slot.wakeup.notify();  // its thread says so at once
}

void ComponentHost::arrive_deactivated() {
  std::unique_lock<std::mutex> lock(barrier_mutex_);
  ++deactivated_;
  barrier_cv_.notify_all();
  // A component stuck in a step never arrives: the others go on after a while.
  barrier_cv_.wait_for(lock, std::chrono::seconds(3), [&] { return deactivated_ >= slots_.size(); });
}

void ComponentHost::arrive_released() {
  {
    // The links' reader of system/faults is the host's endpoint too.
    std::lock_guard<std::mutex> teardown(teardown_mutex_);
    if (links_bus_ != nullptr && !links_released_) {
      links_bus_->subscriber()->delete_contained_entities();
      links_released_ = true;
    }
  }
  std::unique_lock<std::mutex> lock(barrier_mutex_);
  ++released_;
  barrier_cv_.notify_all();
  // Those that passed the deactivation barrier (one stuck in a step never comes).
  barrier_cv_.wait_for(lock, std::chrono::seconds(3), [&] { return released_ >= deactivated_; });
}

void ComponentHost::await_released() {
  std::unique_lock<std::mutex> lock(barrier_mutex_);
  barrier_cv_.wait_for(lock, std::chrono::seconds(3), [&] { return released_ >= slots_.size(); });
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
