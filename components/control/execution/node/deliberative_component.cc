#include "deliberative_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <cmath>

#include "devre/runtime/scenario.h"
#include "plan_idl.h"
#include "scenario_mission.h"

namespace devre {

void DeliberativeComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "penalty_m", "clearance_m", "plan_at_start", "goto_behavior"});
  rate_hz_ = s.number_or("rate_hz", 2.0, {0.0, 1000.0, true});
  cost_ = execution_core::CostModel{};
  cost_.penalty_m = s.number_or("penalty_m", 1000.0, Range::positive());
  cost_.clearance_m = s.number_or("clearance_m", 1.0, Range::between(0.0, 100.0));
  plan_at_start_ = s.boolean_or("plan_at_start", true);
  goto_behavior_ = s.string_or("goto_behavior", "goto");
  if (config.scenario == nullptr) s.fail("", "the deliberative layer needs a scenario with a mission");
  // The mission's checks (the world read once) also judge the waypoints an operator adds.
  checks_ = mission_checks(config);
  cost_.bottom_m = checks_.bottom_m;
  plan_ = load_scenario_mission(config, checks_);
}

void DeliberativeComponent::activate(Context& ctx) {
  requests_in_ = ctx.bus().reader(topics::kMissionRequest, 16);
  status_in_ = ctx.bus().reader(topics::kMissionStatus, 16);
  events_in_ = ctx.bus().reader(topics::kMissionEvents, 64);
  nav_in_ = ctx.bus().reader(topics::kNavState, 32);
  plan_out_ = ctx.bus().writer(topics::kMissionPlan, ctx.identity());
  events_out_ = ctx.bus().writer(topics::kMissionEvents, ctx.identity());
  current_ = plan_->start;
  planned_at_start_ = !plan_at_start_;
}

execution_core::Point3 DeliberativeComponent::where() const {
  if (!nav_) return {0.0, 0.0, 0.0};
  return {nav_->x_m(), nav_->y_m(), nav_->depth_m()};
}

void DeliberativeComponent::publish(Context& ctx, const execution_core::Replan& r) {
  plan_ = r.mission;
  mission::MissionPlan plan = to_idl(*plan_, r.cost_m, r.reason);
  plan_out_.write(plan);
  mission::MissionEvent ev;
  ev.kind(mission::EVENT_REPLANNED);
  ev.task_id(current_);
  ev.detail("revision " + std::to_string(plan_->revision) + ": " + r.reason);
  events_out_.write(ev);
  spdlog::info("{}: plan {}", ctx.name(), ev.detail());
}

void DeliberativeComponent::step(Context& ctx) {
  for (auto& n : nav_in_.take()) nav_ = std::move(n);
  if (!planned_at_start_) {  // in the first step, not at activation: every reader is there by then
    planned_at_start_ = true;
    publish(ctx, execution_core::replan(*plan_, current_, where(), cost_));
  }
  for (const auto& st : status_in_.take()) {
    if (!st.current_task().empty()) current_ = st.current_task();
  }
  const std::string topic(topics::kMissionRequest.info.name);
  for (const auto& r : requests_in_.take()) {
    if (r.kind() == mission::REQUEST_REPLAN) {
      publish(ctx, execution_core::replan(*plan_, current_, where(), cost_));
    } else if (r.kind() == mission::REQUEST_ADD_TASK) {
      const auto& t = r.new_task();
      if (t.id().empty() || t.id() == execution_core::kEnd || t.id() == execution_core::kAbort) {
        ctx.reject(topic, "new_task.id", "empty or reserved ('" + t.id() + "')");
        continue;
      }
      if (plan_->find(t.id())) {
        ctx.reject(topic, "new_task.id", "task '" + t.id() + "' is already in the plan");
        continue;
      }
      if (t.kind() != mission::TASK_GOTO || !t.has_target() || !t.has_depth()) {
        ctx.reject(topic, "new_task.kind", "the planner places waypoints: a TASK_GOTO with its target and depth");
        continue;
      }
      execution_core::Task task = task_from_idl(t);
      if (const std::string why = execution_core::unreachable(task, checks_); !why.empty()) {
        ctx.reject(topic, "new_task.target_E_m", why);
        continue;
      }
      if (task.tolerance_m <= 0) task.tolerance_m = 1.5;
      if (task.speed_mps <= 0) task.speed_mps = 1.0;
      task.done_on = execution_core::Event::kPositionReached;
      if (task.behaviors.empty()) task.behaviors.push_back(execution_core::goto_activation(goto_behavior_, task));
      publish(ctx, execution_core::replan(*plan_, current_, where(), cost_, task));
    }
  }
  for (const auto& e : events_in_.take()) {
    if (e.kind() != mission::EVENT_TASK_FAILED) continue;
    const execution_core::Task* t = plan_->find(e.task_id());
    if (t == nullptr || !t->free) continue;  // a fixed task's failure is its own transition's
    publish(ctx, execution_core::replan(*plan_, t->on_done, where(), cost_, std::nullopt, e.task_id()));
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::deliberative() { return std::make_unique<DeliberativeComponent>(); }

}  // namespace devre
