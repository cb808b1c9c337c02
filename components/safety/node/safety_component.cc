#include "safety_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>
#include <chrono>

#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_params.h"

namespace devre {
namespace {

safety::SafetyLevel to_idl(safety_core::Level level) {
  switch (level) {
    case safety_core::Level::kOk: return safety::SAFETY_OK;
    case safety_core::Level::kWarn: return safety::SAFETY_WARN;
    case safety_core::Level::kAbort: return safety::SAFETY_ABORT;
    case safety_core::Level::kEmergency: return safety::SAFETY_EMERGENCY;
  }
  return safety::SAFETY_OK;
}

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr std::int64_t kBeamFreshNs = 1'000'000'000;  // a downward beam's altitude is good for 1 s

}  // namespace

void SafetyComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "rules", "sonar_down_min"});
  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  sonar_down_min_ = s.number_or("sonar_down_min", 0.7, {0.0, 1.0, true});
  // Its rules name components as the section sees them: in a fleet, its vehicle's by their own
  // names (navigation for alpha/navigation) and what the fleet shares (console).
  std::set<std::string> components, own;
  std::optional<double> max_depth;
  can_abort_ = false;
  if (config.scenario != nullptr) {
    for (const auto& c : config.scenario->instances()) {
      if (c.vehicle == config.vehicle) {
        const std::string local = config.vehicle.empty() ? c.name : c.name.substr(config.vehicle.size() + 1);
        components.insert(local);
        if (!config.vehicle.empty()) own.insert(local);
        if (c.kind == "execution") can_abort_ = true;
      } else if (c.vehicle.empty()) {
        components.insert(c.name);
      }
    }
    if (config.scenario->vehicle_of(config)) max_depth = dynamics::load_vehicle(*config.scenario->vehicle_of(config)).max_depth_m;
  }
  rules_ = safety_core::rules_from_config(s.find("rules").value_or(ConfigNode{}), components, max_depth, can_abort_);
  for (auto& r : rules_) {
    if (r.name == "sensor_faulted") continue;  // navigation's own names of its vehicle's sensors
    for (auto& n : r.names) {  // heartbeats carry the qualified names
      if (own.count(n) != 0) n = config.vehicle + "/" + n;
    }
  }
}

void SafetyComponent::activate(Context& ctx) {
  supervisor_.emplace(rules_, ctx.now_ns(), wall_now_ns());
  in_ = {};
  down_.clear();
  aborted_ = false;
  nav_in_ = ctx.bus().reader(topics::kNavState, 64);
  sonar_in_ = ctx.bus().reader(topics::kSonar, 256);
  bottle_in_ = ctx.bus().reader(topics::kBottlePressure, 16);
  leak_in_ = ctx.bus().reader(topics::kLeak, 16, &ctx.wakeup());
  health_in_ = ctx.bus().reader(topics::kHealth, 256);
  request_in_ = ctx.bus().reader(topics::kSafetyRequest, 16, &ctx.wakeup());
  status_out_ = ctx.bus().writer(topics::kSafetyStatus, ctx.identity());
  events_out_ = ctx.bus().writer(topics::kMissionEvents, ctx.identity());
  abort_out_ = ctx.bus().writer(topics::kMissionRequest, ctx.identity());
  std::vector<std::string> names;
  for (const auto& r : rules_) names.push_back(r.name + " (" + safety_core::to_string(r.level) + ")");
  spdlog::info("{}: watching {}", ctx.name(), names.empty() ? "nothing" : join(names));
  // The first status goes out with the first step: safety/status is a state at the supervisor's
  // rate (not latched), and a sample written now, before the readers have matched, could be lost.
}

void SafetyComponent::step(Context& ctx) {
  const std::int64_t now = ctx.now_ns();
  const std::int64_t wall = wall_now_ns();
  // What the rules look at; readers hand over validated samples only.
  for (const auto& n : nav_in_.take()) {
    const auto& c = n.covariance();
    in_.nav = safety_core::Inputs::Nav{now,         n.x_m(), n.y_m(), n.depth_m(), c[2 * 6 + 2], std::max(c[0], c[7]),
                                       n.sensors_faulted()};
  }
  for (const auto& b : sonar_in_.take()) {
    if (b.axis_G().z() < sonar_down_min_) continue;
    Beam& beam = down_[b.transducer()];
    beam.seen_ns = now;
    if (b.status() == sensors::RANGE_ECHO) beam.altitude_m = b.range_m() * b.axis_G().z();
    else if (b.status() == sensors::RANGE_BLANKED) beam.altitude_m = b.min_range_m() * b.axis_G().z();  // closer still
    else beam.altitude_m.reset();
  }
  in_.altitude_m.reset();
  for (const auto& [t, beam] : down_) {
    if (!beam.altitude_m || now - beam.seen_ns > kBeamFreshNs) continue;
    if (!in_.altitude_m || *beam.altitude_m < *in_.altitude_m) in_.altitude_m = beam.altitude_m;
  }
  for (const auto& b : bottle_in_.take()) in_.bottle_bar = b.pressure_bar();
  for (const auto& l : leak_in_.take()) in_.leak = l.water();
  for (const auto& h : health_in_.take()) in_.heartbeat_wall_ns[h.header().source_id()] = wall;
  in_.now_ns = now;
  in_.wall_ns = wall;
  in_.lockstep = ctx.lockstep();

  // The rules on this step's inputs first, so that a reset is judged on what holds now.
  const auto before = supervisor_->level();
  for (const auto& t : supervisor_->step(in_)) {
    spdlog::warn("{}: {} tripped ({}): {}", ctx.name(), t.rule, safety_core::to_string(t.level), t.detail);
    mission::MissionEvent ev;
    ev.kind(mission::EVENT_SAFETY);
    ev.detail(t.rule + ": " + safety_core::to_string(t.level) + ": " + t.detail);
    events_out_.write(ev);
  }
  for (const auto& r : request_in_.take()) {
    std::string why;
    const std::string who = r.header().source_id().empty() ? "the operator" : r.header().source_id();
    if (supervisor_->reset(why)) {
      spdlog::info("{}: reset by {} ({})", ctx.name(), who, r.reason().empty() ? "no reason given" : r.reason());
      mission::MissionEvent ev;
      ev.kind(mission::EVENT_SAFETY);
      ev.detail("reset by " + who + ": level OK");
      events_out_.write(ev);
      aborted_ = false;
    } else {
      spdlog::warn("{}: reset by {} {}", ctx.name(), who, why);
      ctx.reject(request_in_.topic(), "kind", "reset " + why);
    }
  }

  const auto level = supervisor_->level();
  if (level != before) spdlog::warn("{}: level {}", ctx.name(), safety_core::to_string(level));
  // ABORT and above take the vehicle from the mission: it aborts to its surface behaviour.
  if (level >= safety_core::Level::kAbort && !aborted_ && can_abort_) {
    const auto& trips = supervisor_->trips();
    const auto worst = std::find_if(trips.begin(), trips.end(), [&](const safety_core::Trip& t) { return t.level == level; });
    mission::MissionRequest req;
    req.kind(mission::REQUEST_ABORT);
    req.reason("safety: " + (worst != trips.end() ? worst->rule + ": " + worst->detail : std::string("level ") +
                                                                                              safety_core::to_string(level)));
    abort_out_.write(req);
    aborted_ = true;
  }
  ctx.health().set_fault(level != safety_core::Level::kOk,
                         level == safety_core::Level::kOk ? "" : std::string("safety level ") + safety_core::to_string(level));
  publish(ctx);
}

void SafetyComponent::publish(Context& ctx) {
  safety::SafetyStatus st;
  st.level(to_idl(supervisor_->level()));
  for (const auto& t : supervisor_->trips()) {
    st.tripped().push_back(t.rule);
    safety::SafetyTrip trip;
    trip.rule(t.rule);
    trip.level(to_idl(t.level));
    trip.since_ns(t.since_ns - ctx.clock().epoch_ns());  // scenario time (real time stamps count from the epoch)
    trip.detail(t.detail);
    st.trips().push_back(trip);
  }
  st.active(supervisor_->active());
  st.resets(supervisor_->resets());
  status_out_.write(st);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::safety() { return std::make_unique<SafetyComponent>(); }

}  // namespace devre
