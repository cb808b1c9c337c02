#include "reactive_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>

#include "devre/runtime/scenario.h"

namespace devre {
namespace {

control::Setpoint to_idl(const reactive_core::SetpointOut& out) {
  control::Setpoint sp;
  sp.heading_active(out.heading_deg.has_value());
  sp.heading_deg(out.heading_deg.value_or(0.0));
  sp.depth_active(out.depth_m.has_value());
  sp.depth_m(out.depth_m.value_or(0.0));
  sp.surge_active(out.surge_mps.has_value());
  sp.surge_mps(out.surge_mps.value_or(0.0));
  return sp;
}

}  // namespace

namespace {

const std::map<std::string, mission::EventKind>& handled_events() {
  static const std::map<std::string, mission::EventKind> m{
      {"position_reached", mission::EVENT_POSITION_REACHED}, {"depth_reached", mission::EVENT_DEPTH_REACHED},
      {"timeout", mission::EVENT_TIMEOUT},                   {"obstacle", mission::EVENT_OBSTACLE},
      {"sensor_stale", mission::EVENT_SENSOR_STALE},         {"bottle_low", mission::EVENT_BOTTLE_LOW}};
  return m;
}
constexpr const char* kRoles[4] = {"forward", "port", "starboard", "down"};

}  // namespace

void ReactiveComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "rules_dir", "behaviors", "on", "sonar", "teleop_timeout_s", "monitors"});
  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  const std::filesystem::path base = config.scenario != nullptr ? config.scenario->file().parent_path() : ".";
  const std::filesystem::path rules_dir = (base / s.string_or("rules_dir", "rules")).lexically_normal();
  configs_.clear();
  behaviors_.clear();
  for (const auto& [name, section] : s.child("behaviors").entries()) {
    configs_.push_back(reactive_core::read_behavior(name, section, rules_dir));
    behaviors_.emplace_back(configs_.back());  // loads and checks the rule file
  }
  if (behaviors_.empty()) s.fail("behaviors", "needs at least one behaviour");
  if (auto sonar = s.find("sonar")) {
    sonar->allow_keys({"forward", "port", "starboard", "down", "stale_s", "echo_gate"});
    for (int i = 0; i < 4; ++i) {
      const double index = sonar->number_or(kRoles[i], i, Range::between(0, 65535));
      if (index != std::floor(index)) sonar->fail(kRoles[i], "must be a whole transducer index");
      sonar_index_[i] = static_cast<int>(index);
    }
    sonar_stale_ns_ = s_to_ns(sonar->number_or("stale_s", 1.0, Range::positive()));
    if (auto gate = sonar->find("echo_gate")) echo_gate_ = sensors::EchoGateParams::from_config(*gate);
  }
  teleop_timeout_ns_ = s_to_ns(s.number_or("teleop_timeout_s", 0.3, Range::positive()));
  reactive_core::MonitorConfig monitors;
  if (auto m = s.find("monitors")) {
    m->allow_keys({"obstacle_m", "nav_stale_s", "bottle_low_bar"});
    if (m->has("obstacle_m")) monitors.obstacle_m = m->number("obstacle_m", Range::positive());
    if (m->has("bottle_low_bar")) monitors.bottle_low_bar = m->number("bottle_low_bar", Range::positive());
    monitors.nav_stale_s = m->number_or("nav_stale_s", 1.0, Range::positive());
  }
  monitors_ = reactive_core::Monitors(monitors);
  on_.clear();
  if (auto on = s.find("on")) {
    std::vector<std::string> events;
    for (const auto& [name, kind] : handled_events()) events.push_back(name);
    on->allow_keys(events);
    for (const auto& [event, node] : on->entries()) {
      node.allow_keys({"enable", "disable"});
      Reaction r;
      for (const char* key : {"enable", "disable"}) {
        if (!node.has(key)) continue;
        for (const auto& item : node.child(key).items()) {
          const std::string name = item.as_string();
          const bool known = std::any_of(configs_.begin(), configs_.end(), [&](const auto& c) { return c.name == name; });
          if (!known) item.fail("", "no behaviour '" + name + "' in behaviors");
          (std::string(key) == "enable" ? r.enable : r.disable).push_back(name);
        }
      }
      on_[handled_events().at(event)] = r;
    }
  }
}

void ReactiveComponent::activate(Context& ctx) {
  nav_in_ = ctx.bus().reader(topics::kNavState, 32);
  commands_in_ = ctx.bus().reader(topics::kBehaviors, 16);
  sonar_in_ = ctx.bus().reader(topics::kSonar, 64);
  for (auto& g : gates_) g = sensors::EchoGate(echo_gate_);
  teleop_in_ = ctx.bus().reader(topics::kTeleop, 16);
  bottle_in_ = ctx.bus().reader(topics::kBottlePressure, 8);
  setpoint_out_ = ctx.bus().writer(topics::kSetpoint, ctx.identity());
  status_out_ = ctx.bus().writer(topics::kBehaviorStatus, ctx.identity());
  events_out_ = ctx.bus().writer(topics::kMissionEvents, ctx.identity());
}

void ReactiveComponent::apply(Context& ctx, const control::BehaviorCommand& command) {
  const std::string topic(topics::kBehaviors.info.name);
  struct Listed {
    bool enabled;
    double priority;
    std::map<std::string, double> params;
  };
  std::map<std::string, Listed> listed;  // all checked before any is applied
  for (std::size_t i = 0; i < command.behaviors().size(); ++i) {
    const auto& a = command.behaviors()[i];
    const std::string at = "behaviors[" + std::to_string(i) + "]";
    auto it = std::find_if(behaviors_.begin(), behaviors_.end(), [&](const auto& b) { return b.config().name == a.name(); });
    if (it == behaviors_.end()) return ctx.reject(topic, at + ".name", "unknown behaviour '" + a.name() + "'");
    std::map<std::string, double> params;
    for (const auto& p : a.parameters()) params[p.key()] = p.value();
    if (const auto why = it->check_update(params); !why.empty()) return ctx.reject(topic, at + ".parameters", why);
    listed[a.name()] = {a.enabled(), a.priority(), std::move(params)};
  }
  task_id_ = command.task_id();
  std::string on;
  for (std::size_t i = 0; i < behaviors_.size(); ++i) {
    auto& b = behaviors_[i];
    const auto it = listed.find(b.config().name);
    if (it == listed.end()) {
      b.update(false, 0.0, {});
      continue;
    }
    // The parameters a command leaves out take the behaviour's values from the scenario, not
    // those of an earlier command: each command says the whole goal.
    std::map<std::string, double> params = configs_[i].params;
    for (const auto& [k, v] : it->second.params) params[k] = v;
    b.update(it->second.enabled, it->second.priority, params);
    if (b.enabled()) on += (on.empty() ? "" : ", ") + b.config().name;
  }
  spdlog::info("{}: behaviours on: {}{}", ctx.name(), on.empty() ? "none" : on,
               command.task_id().empty() ? "" : " (task " + command.task_id() + ")");
}

void ReactiveComponent::raise(Context& ctx, mission::EventKind kind, const std::string& detail) {
  mission::MissionEvent ev;
  ev.kind(kind);
  ev.detail(detail);
  ev.task_id(task_id_);
  if (nav_) events_out_.set_source(derived_source({nav_->header().source()}));
  events_out_.write(ev);
  spdlog::info("{}: event: {}", ctx.name(), detail);
  pending_.push_back(kind);
}

void ReactiveComponent::react(mission::EventKind kind) {
  const auto it = on_.find(kind);
  if (it == on_.end()) return;
  const auto listed = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  for (auto& b : behaviors_) {  // one already in the state asked for is left as it is (its goal too)
    const auto& n = b.config().name;
    if (listed(it->second.disable, n) && b.enabled()) b.update(false, 0.0, {});
    if (listed(it->second.enable, n) && !b.enabled()) b.update(true, 0.0, {});
  }
}

void ReactiveComponent::read_sonar(Context& ctx) {
  for (auto& e : echoes_) e.fresh_reading = false;
  for (const auto& r : sonar_in_.take()) {
    for (int i = 0; i < 4; ++i) {
      if (r.transducer() != sonar_index_[i]) continue;
      // A multipath glitch (an echo far beyond the transducer's recent ones) is held back and
      // counted: the behaviours keep the previous reading.
      if (r.status() == sensors::RANGE_ECHO &&
          !gates_[i].accept(static_cast<double>(r.header().stamp_ns()) * 1e-9, r.range_m())) {
        ctx.reject(std::string(topics::kSonar.info.name), "range_m", "suspected multipath glitch (echo_gate)");
        continue;
      }
      reactive_core::Echo& e = echoes_[i];
      e.fresh_reading = true;
      e.status = r.status() == sensors::RANGE_ECHO     ? reactive_core::Echo::kEcho
                 : r.status() == sensors::RANGE_BLANKED ? reactive_core::Echo::kBlanked
                                                        : reactive_core::Echo::kNoEcho;
      e.range_m = r.range_m();
      e.min_range_m = r.min_range_m();
      e.max_range_m = r.max_range_m();
      e.mount_x_m = r.mount_G_m().x();
      e.mount_y_m = r.mount_G_m().y();
      e.axis_x = r.axis_G().x();
      e.axis_y = r.axis_G().y();
      e.t_s = static_cast<double>(r.header().stamp_ns()) * 1e-9;
      echo_seen_ns_[i] = ctx.now_ns();
    }
  }
  for (int i = 0; i < 4; ++i) echoes_[i].fresh = echo_seen_ns_[i] > 0 && ctx.now_ns() - echo_seen_ns_[i] <= sonar_stale_ns_;
}

void ReactiveComponent::run_monitors(Context& ctx) {
  for (const auto& b : bottle_in_.take()) bottle_bar_ = b.pressure_bar();
  reactive_core::MonitorInputs in;
  if (nav_) in.nav_age_s = static_cast<double>(ctx.now_ns() - nav_seen_ns_) * 1e-9;
  in.forward = &echoes_[0];
  in.port = &echoes_[1];
  in.starboard = &echoes_[2];
  for (int i = 0; i < 3; ++i) in.heard[i] = echo_seen_ns_[i] > 0;
  in.bottle_bar = bottle_bar_;
  for (const auto& r : monitors_.update(in)) {
    using S = reactive_core::Situation;
    const auto kind = r.situation == S::kObstacle    ? mission::EVENT_OBSTACLE
                      : r.situation == S::kBottleLow ? mission::EVENT_BOTTLE_LOW
                                                     : mission::EVENT_SENSOR_STALE;
    raise(ctx, kind, r.detail);
  }
}

void ReactiveComponent::step(Context& ctx) {
  for (const auto& c : commands_in_.take()) apply(ctx, c);
  for (auto& n : nav_in_.take()) {
    nav_ = std::move(n);
    nav_seen_ns_ = ctx.now_ns();
  }
  read_sonar(ctx);
  for (auto& t : teleop_in_.take()) {
    teleop_ = std::move(t);
    teleop_seen_ns_ = ctx.now_ns();
  }
  const double now_s = static_cast<double>(ctx.now_ns()) * 1e-9;
  pending_.clear();
  run_monitors(ctx);
  const bool nav_fresh = nav_ && ctx.now_ns() - nav_seen_ns_ <= s_to_ns(monitors_.config().nav_stale_s);
  if (nav_fresh) {
    reactive_core::Perception in;
    in.t_s = now_s;
    in.nav = {nav_->x_m(), nav_->y_m(), nav_->depth_m(), nav_->heading_deg(), nav_->speed_mps()};
    in.forward = echoes_[0];
    in.port = echoes_[1];
    in.starboard = echoes_[2];
    in.down = echoes_[3];
    if (teleop_ && ctx.now_ns() - teleop_seen_ns_ <= teleop_timeout_ns_) {
      in.joystick = {teleop_->deadman(), teleop_->surge(), teleop_->sway(), teleop_->heave(), teleop_->yaw()};
    }
    std::vector<reactive_core::Proposal> proposals;
    for (auto& b : behaviors_) {
      try {
        proposals.push_back(b.propose(in));
      } catch (const std::exception& e) {  // an input the rules cannot take: that behaviour sits out
        ctx.error(b.config().name + ": " + e.what());
      }
    }
    // Monitors of the goals and timers: each once per goal.
    for (const auto& b : behaviors_) {
      const auto& prm = b.config().params;
      if (b.just_reached()) {
        if (b.config().kind == "surface") {
          raise(ctx, mission::EVENT_DEPTH_REACHED,
                fmt::format("{}: at the surface (within {:.2f} m of floating)", b.config().name, prm.at("tolerance_m")));
        } else if (b.config().kind == "go_to_point") {
          raise(ctx, mission::EVENT_POSITION_REACHED,
                fmt::format("{}: within {:.2f} m of ({:.2f}, {:.2f})", b.config().name, prm.at("radius_m"), prm.at("x_m"),
                            prm.at("y_m")));
        } else {
          raise(ctx, mission::EVENT_DEPTH_REACHED,
                fmt::format("{}: within {:.2f} m of {:.2f} m", b.config().name, prm.at("tolerance_m"), prm.at("depth_m")));
        }
      }
      if (b.just_timed_out()) {
        raise(ctx, mission::EVENT_TIMEOUT, fmt::format("{}: goal not reached within {:.1f} s", b.config().name, prm.at("timeout_s")));
      }
    }
    const reactive_core::NavSample& nav = in.nav;
    const auto decisions = reactive_core::coordinate(proposals);
    control::Setpoint sp = to_idl(reactive_core::make_setpoint(decisions, nav));
    setpoint_out_.set_source(derived_source({nav_->header().source()}));
    setpoint_out_.write(sp);

    control::BehaviorStatus status;
    for (const auto& b : behaviors_) {
      control::BehaviorState st;
      st.name(b.config().name);
      st.enabled(b.enabled());
      st.activation(b.last().activation);
      st.contribution(to_idl(reactive_core::make_setpoint(reactive_core::coordinate({b.last()}), nav)));
      status.behaviors().push_back(st);
    }
    status_out_.set_source(derived_source({nav_->header().source()}));
    status_out_.write(status);
  }
  // Event handlers: their reactions take effect from the next cycle.
  for (const auto kind : pending_) react(kind);
}

void ReactiveComponent::shutdown() {
  sensors::GateTally tally;
  for (const auto& gate : gates_) tally.add(gate);
  if (tally.held_back > 0) {
    spdlog::info("reactive: held back {} sonar echoes as multipath glitches, {} passed", tally.held_back, tally.passed);
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::reactive() { return std::make_unique<ReactiveComponent>(); }

}  // namespace devre
