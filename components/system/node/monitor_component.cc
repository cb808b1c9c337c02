#include "monitor_component.h"

#include "devre/builtin.h"

#include <chrono>

#include "devre/runtime/log.h"

#include "devre/runtime/scenario.h"

namespace devre {
namespace {

std::string state_name(system::ComponentState s) {
  switch (s) {
    case system::STATE_UNCONFIGURED: return "UNCONFIGURED";
    case system::STATE_INACTIVE: return "INACTIVE";
    case system::STATE_ACTIVE: return "ACTIVE";
    case system::STATE_FAULT: return "FAULT";
    case system::STATE_FINISHED: return "FINISHED";
  }
  return "?";
}

}  // namespace

void MonitorComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "expect", "stale_after_s", "report_period_s"});
  rate_hz_ = s.number_or("rate_hz", 2.0, {0.0, 100.0, true});
  stale_after_ns_ = s_to_ns(s.number_or("stale_after_s", 3.0, {0.0, 3600.0, true}));
  report_period_ns_ = s_to_ns(s.number_or("report_period_s", 5.0, Range::between(0.0, 3600.0)));
  std::vector<std::string> expected;
  if (s.has("expect")) {
    for (const auto& item : s.child("expect").items()) {
      const std::string name = item.as_string();
      if (config.scenario != nullptr && config.scenario->instance(name) == nullptr) {
        std::vector<std::string> names;
        for (const auto& i : config.scenario->instances()) names.push_back(i.name);
        item.fail("", "unknown component '" + name + "' (allowed: " + join(names) + ")");
      }
      expected.push_back(name);
    }
  } else if (config.scenario != nullptr) {
    for (const auto& i : config.scenario->instances()) {
      if (i.name != config.name) expected.push_back(i.name);
    }
  }
  table_.emplace(std::move(expected));
}

namespace {
// Heartbeats are a wall-time matter (each host sends one a wall second): in lockstep, where the
// scenario clock may run a thousand times faster, their age is measured on the monotonic clock.
std::int64_t heartbeat_now_ns(const Context& ctx) {
  if (!ctx.lockstep()) return ctx.now_ns();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

void MonitorComponent::activate(Context& ctx) {
  health_ = ctx.bus().reader(topics::kHealth, 256);
  clock_ = ctx.bus().reader(topics::kSimClock, 16);
  started_ns_ = heartbeat_now_ns(ctx);
  next_report_ns_ = started_ns_ + report_period_ns_;
}

void MonitorComponent::step(Context& ctx) {
  const std::int64_t now = heartbeat_now_ns(ctx);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& h : health_.take()) {
    const std::string& name = h.header().source_id();
    if (name.empty()) {
      ctx.reject(std::string(topics::kHealth.info.name), "header.source_id", "empty component name");
      continue;
    }
    Heartbeat beat;
    beat.kind = h.kind();
    beat.state = state_name(h.state());
    beat.samples_in = h.samples_in();
    beat.samples_out = h.samples_out();
    beat.rejected = h.rejected();
    beat.errors = h.errors();
    beat.last_error = h.last_error();
    beat.seen_ns = now;
    table_->update(name, std::move(beat));
  }
  clock_samples_ += clock_.take().size();
  // Grace period: nothing is late before it had the time to start.
  problems_ = now - started_ns_ > stale_after_ns_ ? table_->problems(now, stale_after_ns_) : std::vector<std::string>{};
  const bool fault = !problems_.empty();
  if (fault != ctx.health().fault()) {
    if (fault) spdlog::warn("{}: {}", ctx.name(), join(problems_, "; "));
    else spdlog::info("{}: all expected components alive", ctx.name());
  }
  ctx.health().set_fault(fault, join(problems_, "; "));
  if (report_period_ns_ > 0 && now >= next_report_ns_) {
    const double t = clock_.latest() ? ns_to_s(clock_.latest()->scenario_time_ns()) : -1.0;
    spdlog::info("{}: t={:.1f} s | {}", ctx.name(), t, table_->summary());
    next_report_ns_ = now + report_period_ns_;
  }
}


std::map<std::string, Heartbeat> MonitorComponent::heartbeats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return table_ ? table_->table() : std::map<std::string, Heartbeat>{};
}

std::uint64_t MonitorComponent::clock_samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clock_samples_;
}

std::vector<std::string> MonitorComponent::problems() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return problems_;
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::monitor() { return std::make_unique<MonitorComponent>(); }

}  // namespace devre
