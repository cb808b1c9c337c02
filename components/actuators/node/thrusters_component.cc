#include "thrusters_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>

#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_params.h"
#include "devre/runtime/fault_list.h"

namespace devre {

void ThrustersComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "command_timeout_s", "safety_timeout_s", "driver"});
  rate_hz_ = s.number_or("rate_hz", 50.0, {0.0, 1000.0, true});
  timeout_ns_ = s_to_ns(s.number_or("command_timeout_s", 0.25, Range::positive()));
  driver_config_ = driver_section(config, hardware::DeviceKind::kThrusters);
  if (config.scenario == nullptr) throw std::logic_error("thrusters needs its scenario");
  const auto vehicle = dynamics::load_vehicle(config.scenario->require_vehicle(config));
  limits_.clear();
  for (const auto& t : vehicle.thrusters) limits_.push_back({t.max_omega_radps, t.max_slew_radps2});
  actuators_core::Propellers check(limits_);  // the vehicle file's limits are usable
  (void)check;
  source_.emplace(config.name, config.source);
  const auto& instances = config.scenario->instances();
  supervised_ = std::any_of(instances.begin(), instances.end(), [&](const ComponentConfig& c) {
    return c.kind == "safety" && c.vehicle == config.vehicle;  // its vehicle's supervisor
  });
  safety_timeout_ns_ = s_to_ns(s.number_or("safety_timeout_s", 1.0, Range::positive()));
  faults_stamp_ns_ = std::numeric_limits<std::int64_t>::min();
  faults_ = faults::ThrusterFaults(faults::scenario_faults_of(*config.scenario, config.name));
  for (const auto& f : faults_.faults()) {
    if (f.thruster >= static_cast<int>(limits_.size())) {
      config.scenario->root().child("faults").fail("", "a fault of " + config.name + " names thruster " +
                                                            std::to_string(f.thruster) + "; the vehicle has " +
                                                            std::to_string(limits_.size()) + " (0 to " +
                                                            std::to_string(limits_.size() - 1) + ")");
    }
  }
}

void ThrustersComponent::activate(Context& ctx) {
  propellers_.emplace(limits_);
  // The wake-up makes a missed deadline or a lost writer stop the propellers at once.
  in_ = ctx.bus().reader(topics::kThrusterCommand, 16, &ctx.wakeup());
  sources_ = ctx.bus().reader(topics::kSources, 16, &ctx.wakeup());
  out_ = ctx.bus().writer(topics::kSimThrusters, {common::SOURCE_VIRTUAL, ctx.name()});
  faults_in_ = ctx.bus().reader(topics::kFaults, 16, &ctx.wakeup());
  if (supervised_) safety_in_ = ctx.bus().reader(topics::kSafetyStatus, 16, &ctx.wakeup());
  last_ns_ = ctx.now_ns();
  faults_.replace(faults::on_clock(faults_.faults(), ctx.clock().epoch_ns()));  // onto the clock's stamps
  safety_seen_ns_ = last_ns_;  // the supervisor has safety_timeout_s to say its first word
  emergency_ = false;
  if (driver_config_ && !ctx.lockstep()) driver_ = std::make_unique<ThrusterDriver>(ctx.name(), *driver_config_);
  if (source_->mode() == SourceMode::kReal) {
    require_real_time(ctx, ctx.name() + " (source real)");
    driver_->ensure_started();
  }
}

void ThrustersComponent::follow_faults(Context& ctx) {
  faults::follow(ctx, faults_in_, faults_stamp_ns_, faults::Device::kThrusters, static_cast<int>(limits_.size()), faults_);
}

// With a supervisor: SAFETY_EMERGENCY stops the propellers, and so does its silence (in real time
// the DDS deadline would be wall time; the scenario clock decides in both modes, like a set point's
// age in lockstep).
void ThrustersComponent::follow_safety(Context& ctx, std::int64_t now) {
  if (!supervised_) return;
  for (const auto& st : safety_in_.take()) {
    safety_level_ = st.level();
    safety_seen_ns_ = now;
  }
  std::string why;
  if (safety_level_ == safety::SAFETY_EMERGENCY) why = "safety supervisor: EMERGENCY";
  if (now - safety_seen_ns_ > safety_timeout_ns_) {
    why = "no safety/status for " + format_number(ns_to_s(now - safety_seen_ns_)) + " s: the supervisor is gone";
  }
  const bool emergency = !why.empty();
  if (emergency != emergency_) {
    if (emergency) spdlog::warn("{}: propellers to zero: {}", ctx.name(), why);
    else spdlog::info("{}: the safety supervisor allows the propellers again", ctx.name());
  }
  emergency_ = emergency;
  emergency_why_ = why;
}

void ThrustersComponent::step(Context& ctx) {
  follow_faults(ctx);
  for (const auto& sel : sources_.take()) {
    const SourceMode before = source_->mode();
    if (!source_->apply(sel)) continue;
    if (source_->mode() == SourceMode::kReal && !driver_) {
      ctx.reject(std::string(topics::kSources.info.name), "entries." + ctx.name(),
                 ctx.lockstep() ? "real refused: real hardware does not run in lockstep"
                                : "real refused: the scenario gives the thrusters no driver: section");
      source_->revert(before);
      continue;
    }
    spdlog::info("{}: source now {}", ctx.name(), to_string(source_->mode()));
    if (source_->mode() == SourceMode::kReal) driver_->ensure_started();
  }
  const std::int64_t now = ctx.now_ns();
  const double dt = ns_to_s(now - last_ns_);
  last_ns_ = now;
  const std::string topic(topics::kThrusterCommand.info.name);
  for (const auto& c : in_.take()) {
    if (c.omega_radps().size() != limits_.size()) {
      ctx.reject(topic, "omega_radps", "has " + std::to_string(c.omega_radps().size()) + " entries for " +
                                           std::to_string(limits_.size()) + " thrusters");
      continue;
    }
    if (!std::all_of(c.omega_radps().begin(), c.omega_radps().end(), [](double w) { return std::isfinite(w); })) {
      ctx.reject(topic, "omega_radps", "not finite");
      continue;
    }
    commanded_.assign(c.omega_radps().begin(), c.omega_radps().end());
    propellers_->command(commanded_);
    target_seen_ns_ = now;
    silent_ = false;
  }
  // The fault layer, between the commands and the propellers, at every step (a fault begins and
  // ends on the scenario clock, not at the next command).
  if (!faults_.empty() && !commanded_.empty()) {
    const auto faulted = faults_.apply(commanded_, now);
    propellers_->command(faulted);
    const bool in_fault = faults_.active(now);
    if (in_fault != in_fault_) {
      if (in_fault) spdlog::warn("{}: fault in force at {:.3f} s", ctx.name(), ns_to_s(now - ctx.clock().epoch_ns()));
      else spdlog::info("{}: fault cleared at {:.3f} s", ctx.name(), ns_to_s(now - ctx.clock().epoch_ns()));
      in_fault_ = in_fault;
    }
  }
  // Silence means stop. In real time the safety profile says so: a missed deadline (no set point
  // for 250 ms) or a writer that lost its liveliness. In lockstep, where DDS deadlines (wall time)
  // are off, the scenario clock does: no set point for command_timeout_s.
  if (!ctx.lockstep()) {
    const std::uint64_t silence = in_.deadline_missed() + in_.liveliness_lost();
    if (silence != silence_seen_) {
      silence_seen_ = silence;
      if (target_seen_ns_ != 0) silent_ = true;
    }
  } else {
    silent_ = now - target_seen_ns_ > timeout_ns_;
  }
  follow_safety(ctx, now);
  const bool stopped = silent_ || target_seen_ns_ == 0 || emergency_;
  if (stopped) propellers_->stop();
  if (stopped != stopped_ && !emergency_) {
    if (stopped) spdlog::warn("{}: no set point on {} for {:.0f} ms: propellers to zero", ctx.name(), topic,
                              static_cast<double>(timeout_ns_) / 1e6);
    else spdlog::info("{}: set points arriving", ctx.name());
  }
  stopped_ = stopped;
  if (emergency_) ctx.health().set_fault(true, emergency_why_ + ": propellers commanded to zero");
  else ctx.health().set_fault(stopped && target_seen_ns_ != 0, "set points stopped: propellers commanded to zero");
  propellers_->advance(dt);
  if (source_->mode() == SourceMode::kReal) {
    driver_->send(propellers_->targets());  // the board slews its propellers itself
    driver_->report(ctx, true);
    const auto status = driver_->status();
    const bool held = status && status->watchdog_stopped;
    if (held != watchdog_reported_) {
      if (held) spdlog::warn("{}: the thruster board's watchdog holds the propellers at zero", ctx.name());
      watchdog_reported_ = held;
    }
    return;
  }
  if (driver_ && driver_->started()) driver_->report(ctx, false);
  if (source_->mode() != SourceMode::kVirtual) return;
  sim::AppliedThrusters out;
  out.omega_radps(propellers_->applied());
  out.limited(propellers_->limited());
  out_.write(out);
}

void ThrustersComponent::shutdown() {
  if (driver_) {
    // The board's watchdog would stop the propellers anyway; say it at once.
    driver_->send(std::vector<double>(limits_.size(), 0.0));
    driver_->stop();
  }
  driver_.reset();
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::thrusters() { return std::make_unique<ThrustersComponent>(); }

}  // namespace devre
