#include "devre/runtime/host.h"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <mutex>

namespace devre {

struct ComponentHost::Slot {
  const ComponentConfig* config;
  std::unique_ptr<Component> component;
  std::thread thread;
  Wakeup wakeup;
  std::mutex mutex;
  std::condition_variable cv;
  bool activated = false;  // activation finished, successfully or not
};

ComponentHost::ComponentHost(Instances instances, HostOptions options) : options_(options) {
  for (auto& [config, component] : instances) {
    auto slot = std::make_unique<Slot>();
    slot->config = config;
    slot->component = std::move(component);
    slots_.push_back(std::move(slot));
  }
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
}

void ComponentHost::request_stop() {
  stop_.store(true);
  for (auto& slot : slots_) slot->wakeup.notify();
}

void ComponentHost::join() {
  for (auto& slot : slots_) {
    if (slot->thread.joinable()) slot->thread.join();
  }
}

namespace {

void publish_health(Writer<system::Health>& writer, const ComponentConfig& config, Participant& bus,
                    const HealthBook& book, system::ComponentState state, std::uint64_t overruns,
                    double uptime_s) {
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
  writer.write(h);
}

}  // namespace

void ComponentHost::run(Slot& slot) {
  const ComponentConfig& config = *slot.config;
  auto mark_activated = [&slot] {
    std::lock_guard<std::mutex> lock(slot.mutex);
    slot.activated = true;
    slot.cv.notify_all();
  };
  std::unique_ptr<Participant> bus;
  try {
    bus = std::make_unique<Participant>(options_.domain_id, config.name, options_.network);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", config.name, e.what());
    failed_.store(true);
    mark_activated();
    return;
  }
  HealthBook book;
  Context ctx(config, *bus, book, slot.wakeup);
  Writer<system::Health> health = bus->writer(topics::kHealth, ctx.identity());
  std::uint64_t overruns = 0;
  const auto started = std::chrono::steady_clock::now();
  auto uptime = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };

  try {
    slot.component->activate(ctx);
  } catch (const std::exception& e) {
    spdlog::error("{}: activation failed: {}", config.name, e.what());
    book.error(std::string("activation failed: ") + e.what());
    publish_health(health, config, *bus, book, system::STATE_FAULT, overruns, uptime());
    failed_.store(true);
    mark_activated();
    slot.component->shutdown();
    return;
  }
  publish_health(health, config, *bus, book, system::STATE_ACTIVE, overruns, uptime());
  spdlog::info("{} ({}) active at {} Hz on domain {}", config.name, config.kind, slot.component->rate_hz(),
               options_.domain_id);
  mark_activated();

  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(1.0 / slot.component->rate_hz()));
  const auto heartbeat = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(options_.heartbeat_period_s));
  auto next = clock::now();
  auto next_heartbeat = next + heartbeat;
  bool due = true;
  while (!stop_.load()) {
    try {
      slot.component->step(ctx);
    } catch (const std::exception& e) {
      ctx.error(std::string("step failed: ") + e.what());
    }
    auto now = clock::now();
    if (now >= next_heartbeat) {
      publish_health(health, config, *bus, book, system::STATE_ACTIVE, overruns, uptime());
      next_heartbeat = now + heartbeat;
    }
    if (due) {
      next += period;
      if (next < now) {
        ++overruns;
        next = now + period;
      }
    }
    // Sleep until the next period, or less if a sample wakes the component.
    due = !slot.wakeup.wait_until(std::min(next, next_heartbeat));
    due = due || clock::now() >= next;
  }

  try {
    slot.component->deactivate(ctx);
  } catch (const std::exception& e) {
    ctx.error(std::string("deactivate failed: ") + e.what());
  }
  publish_health(health, config, *bus, book, system::STATE_FINISHED, overruns, uptime());
  slot.component->shutdown();
  health.reset();
  bus.reset();
  spdlog::info("{} stopped", config.name);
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
