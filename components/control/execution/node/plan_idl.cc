#include "plan_idl.h"

#include <cmath>

namespace devre {
namespace {

using execution_core::Event;
using execution_core::TaskKind;

const std::pair<TaskKind, mission::TaskKind> kKinds[] = {
    {TaskKind::kGoto, mission::TASK_GOTO},       {TaskKind::kDive, mission::TASK_DIVE},
    {TaskKind::kSurface, mission::TASK_SURFACE}, {TaskKind::kCircumnavigate, mission::TASK_CIRCUMNAVIGATE},
    {TaskKind::kHold, mission::TASK_HOLD},       {TaskKind::kTeleop, mission::TASK_TELEOP},
    {TaskKind::kBehaviors, mission::TASK_BEHAVIORS}, {TaskKind::kSend, mission::TASK_SEND},
    {TaskKind::kWaitMessage, mission::TASK_WAIT_MESSAGE}};

const std::pair<Event, mission::EventKind> kEvents[] = {
    {Event::kPositionReached, mission::EVENT_POSITION_REACHED}, {Event::kDepthReached, mission::EVENT_DEPTH_REACHED},
    {Event::kTimeout, mission::EVENT_TIMEOUT},                  {Event::kObstacle, mission::EVENT_OBSTACLE},
    {Event::kSensorStale, mission::EVENT_SENSOR_STALE},         {Event::kBottleLow, mission::EVENT_BOTTLE_LOW},
    {Event::kOperator, mission::EVENT_OPERATOR}};

}  // namespace

std::optional<Event> event_from_idl(mission::EventKind kind) {
  for (const auto& [e, k] : kEvents) {
    if (k == kind) return e;
  }
  return std::nullopt;
}

mission::EventKind event_to_idl(Event event) {
  for (const auto& [e, k] : kEvents) {
    if (e == event) return k;
  }
  return mission::EVENT_OPERATOR;
}

mission::Task task_to_idl(const execution_core::Task& t) {
  mission::Task o;
  o.id(t.id);
  for (const auto& [core, idl] : kKinds) {
    if (core == t.kind) o.kind(idl);
  }
  o.has_target(std::isfinite(t.x_m) && std::isfinite(t.y_m));
  o.has_depth(std::isfinite(t.depth_m));
  o.target_E_m().x(o.has_target() ? t.x_m : 0.0);
  o.target_E_m().y(o.has_target() ? t.y_m : 0.0);
  o.target_E_m().z(o.has_depth() ? t.depth_m : 0.0);
  o.speed_mps(t.speed_mps);
  o.tolerance_m(t.tolerance_m);
  o.standoff_m(t.standoff_m);
  o.side(t.side);
  o.duration_s(t.duration_s);
  o.timeout_s(t.timeout_s);
  o.free(t.free);
  o.done_on_event(t.done_on.has_value());
  o.done_on(t.done_on ? static_cast<std::int32_t>(event_to_idl(*t.done_on)) : 0);
  for (const auto& a : t.behaviors) {
    control::BehaviorActivation b;
    b.name(a.name);
    b.enabled(true);
    b.priority(a.priority);
    for (const auto& [k, v] : a.params) {
      if (!std::isfinite(v)) continue;
      common::Parameter p;
      p.key(k);
      p.value(v);
      b.parameters().push_back(p);
    }
    o.behaviors().push_back(b);
  }
  o.peer(t.peer);
  o.text(t.text);
  return o;
}

execution_core::Task task_from_idl(const mission::Task& o) {
  execution_core::Task t;
  t.id = o.id();
  for (const auto& [core, idl] : kKinds) {
    if (idl == o.kind()) t.kind = core;
  }
  if (o.has_target()) t.x_m = o.target_E_m().x(), t.y_m = o.target_E_m().y();
  if (o.has_depth()) t.depth_m = o.target_E_m().z();
  t.speed_mps = o.speed_mps();
  t.tolerance_m = o.tolerance_m();
  t.standoff_m = o.standoff_m();
  t.side = o.side();
  t.duration_s = o.duration_s();
  t.timeout_s = o.timeout_s();
  t.free = o.free();
  if (o.done_on_event()) t.done_on = event_from_idl(static_cast<mission::EventKind>(o.done_on()));
  for (const auto& b : o.behaviors()) {
    execution_core::Activation a{b.name(), b.priority(), {}};
    for (const auto& p : b.parameters()) a.params[p.key()] = p.value();
    t.behaviors.push_back(std::move(a));
  }
  t.peer = o.peer();
  t.text = o.text();
  return t;
}

mission::MissionPlan to_idl(const execution_core::Mission& m, double cost_m, const std::string& reason) {
  mission::MissionPlan p;
  p.mission_id(m.id);
  p.revision(m.revision);
  p.start_task(m.start);
  for (const auto& t : m.tasks) {
    p.tasks().push_back(task_to_idl(t));
    const std::pair<mission::EventKind, const std::string*> outs[] = {
        {mission::EVENT_TASK_DONE, &t.on_done}, {mission::EVENT_TASK_FAILED, &t.on_failed}, {mission::EVENT_TIMEOUT, &t.on_timeout}};
    for (const auto& [on, to] : outs) {
      mission::Transition tr;
      tr.from(t.id);
      tr.on(on);
      tr.to(*to);
      p.transitions().push_back(tr);
    }
  }
  p.estimated_cost(cost_m);
  p.reason(reason);
  for (const auto e : m.fail_on) p.fail_on().push_back(static_cast<std::int32_t>(event_to_idl(e)));
  p.depth_behavior(m.depth_behavior);
  p.surface_behavior(m.surface_behavior);
  p.report_to(m.report_to);
  p.report_period_s(m.report_period_s);
  p.report_offset_s(m.report_offset_s);
  return p;
}

execution_core::Mission from_idl(const mission::MissionPlan& p) {
  execution_core::Mission m;
  m.id = p.mission_id();
  m.revision = p.revision();
  m.start = p.start_task();
  for (const auto& t : p.tasks()) m.tasks.push_back(task_from_idl(t));
  for (const auto& tr : p.transitions()) {
    for (auto& t : m.tasks) {
      if (t.id != tr.from()) continue;
      if (tr.on() == mission::EVENT_TASK_DONE) t.on_done = tr.to();
      else if (tr.on() == mission::EVENT_TASK_FAILED) t.on_failed = tr.to();
      else if (tr.on() == mission::EVENT_TIMEOUT) t.on_timeout = tr.to();
    }
  }
  m.fail_on.clear();
  for (const auto e : p.fail_on()) {
    if (const auto ev = event_from_idl(static_cast<mission::EventKind>(e))) m.fail_on.insert(*ev);
  }
  m.depth_behavior = p.depth_behavior();
  m.surface_behavior = p.surface_behavior();
  m.report_to = p.report_to();
  m.report_period_s = p.report_period_s();
  m.report_offset_s = p.report_offset_s();
  return m;
}

}  // namespace devre
