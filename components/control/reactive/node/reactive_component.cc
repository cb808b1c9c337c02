#include "reactive_component.h"

#include <spdlog/spdlog.h>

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

void ReactiveComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "rules_dir", "behaviors", "on"});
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
  on_.clear();
  if (auto on = s.find("on")) {
    on->allow_keys({"position_reached", "depth_reached"});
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
      on_[event == "position_reached" ? mission::EVENT_POSITION_REACHED : mission::EVENT_DEPTH_REACHED] = r;
    }
  }
}

void ReactiveComponent::activate(Context& ctx) {
  nav_in_ = ctx.bus().reader(topics::kNavState, 32);
  commands_in_ = ctx.bus().reader(topics::kBehaviors, 16);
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
  for (auto& b : behaviors_) {
    const auto it = listed.find(b.config().name);
    if (it == listed.end()) {
      b.update(false, 0.0, {});
      continue;
    }
    b.update(it->second.enabled, it->second.priority, it->second.params);
    if (b.enabled()) on += (on.empty() ? "" : ", ") + b.config().name;
  }
  spdlog::info("{}: behaviours on: {}{}", ctx.name(), on.empty() ? "none" : on,
               command.task_id().empty() ? "" : " (task " + command.task_id() + ")");
}

void ReactiveComponent::step(Context& ctx) {
  for (const auto& c : commands_in_.take()) apply(ctx, c);
  for (auto& n : nav_in_.take()) nav_ = std::move(n);
  if (!nav_) return;  // nothing to react to yet
  const reactive_core::NavSample nav{nav_->x_m(), nav_->y_m(), nav_->depth_m(), nav_->heading_deg(), nav_->speed_mps()};
  std::vector<reactive_core::Proposal> proposals;
  for (auto& b : behaviors_) {
    try {
      proposals.push_back(b.propose(nav));
    } catch (const std::exception& e) {  // an input the rules cannot take: that behaviour sits out
      ctx.error(b.config().name + ": " + e.what());
    }
  }
  // Monitors: a goal reached raises its event, once.
  std::vector<mission::EventKind> pending;
  for (const auto& b : behaviors_) {
    if (!b.just_reached()) continue;
    mission::MissionEvent ev;
    const auto& prm = b.config().params;
    if (b.config().kind == "surface") {
      ev.kind(mission::EVENT_DEPTH_REACHED);
      ev.detail(fmt::format("{}: at the surface (within {:.2f} m)", b.config().name, prm.at("tolerance_m")));
    } else if (b.config().kind == "go_to_point") {
      ev.kind(mission::EVENT_POSITION_REACHED);
      ev.detail(fmt::format("{}: within {:.2f} m of ({:.2f}, {:.2f})", b.config().name, prm.at("radius_m"), prm.at("x_m"),
                            prm.at("y_m")));
    } else {
      ev.kind(mission::EVENT_DEPTH_REACHED);
      ev.detail(fmt::format("{}: within {:.2f} m of {:.2f} m", b.config().name, prm.at("tolerance_m"), prm.at("depth_m")));
    }
    ev.task_id(task_id_);
    events_out_.set_source(derived_source({nav_->header().source()}));
    events_out_.write(ev);
    spdlog::info("{}: event: {}", ctx.name(), ev.detail());
    pending.push_back(ev.kind());
  }
  // Event handlers: their reactions take effect from the next cycle.
  for (const auto kind : pending) {
    const auto it = on_.find(kind);
    if (it == on_.end()) continue;
    for (auto& b : behaviors_) {
      const auto& n = b.config().name;
      if (std::find(it->second.disable.begin(), it->second.disable.end(), n) != it->second.disable.end()) {
        b.update(false, 0.0, {});
      }
      if (std::find(it->second.enable.begin(), it->second.enable.end(), n) != it->second.enable.end()) {
        b.update(true, 0.0, {});
      }
    }
  }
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

void ReactiveComponent::shutdown() {
  nav_in_.reset();
  commands_in_.reset();
  setpoint_out_.reset();
  status_out_.reset();
  events_out_.reset();
}

}  // namespace devre
