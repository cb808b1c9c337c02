#include "execution_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>

#include "comms/position_report.h"

#include "devre/runtime/scenario.h"
#include "plan_idl.h"
#include "scenario_mission.h"

namespace devre {
namespace {

mission::MissionState to_idl(execution_core::MissionState s) {
  using S = execution_core::MissionState;
  switch (s) {
    case S::kIdle: return mission::MISSION_IDLE;
    case S::kRunning: return mission::MISSION_RUNNING;
    case S::kPaused: return mission::MISSION_PAUSED;
    case S::kDone: return mission::MISSION_DONE;
    case S::kFailed: return mission::MISSION_FAILED;
    case S::kAborted: return mission::MISSION_ABORTED;
  }
  return mission::MISSION_IDLE;
}

}  // namespace

void ExecutionComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "autostart", "modem"});
  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  autostart_ = s.boolean_or("autostart", true);
  if (config.scenario == nullptr) s.fail("", "the execution layer needs a scenario with a mission");
  mission_ = load_scenario_mission(config);
  // The vehicle's acoustic modem, for the report, send and wait_message tasks: a fleet's vehicle's
  // is its name.
  modem_ = s.string_or("modem", config.vehicle);
  const bool acoustic = !mission_->report_to.empty() ||
                        std::any_of(mission_->tasks.begin(), mission_->tasks.end(), [](const execution_core::Task& t) {
                          return t.kind == execution_core::TaskKind::kSend || t.kind == execution_core::TaskKind::kWaitMessage;
                        });
  if (acoustic && modem_.empty()) {
    s.fail("modem", "the mission speaks acoustically (report, send, wait_message): name the vehicle's modem");
  }
  acoustic_ = acoustic;
}

void ExecutionComponent::activate(Context& ctx) {
  events_in_ = ctx.bus().reader(topics::kMissionEvents, 64);
  plans_in_ = ctx.bus().reader(topics::kMissionPlan, 8);
  requests_in_ = ctx.bus().reader(topics::kMissionRequest, 16);
  nav_in_ = ctx.bus().reader(topics::kNavState, 32);
  commands_out_ = ctx.bus().writer(topics::kBehaviors, ctx.identity());
  status_out_ = ctx.bus().writer(topics::kMissionStatus, ctx.identity());
  events_out_ = ctx.bus().writer(topics::kMissionEvents, ctx.identity());
  if (acoustic_) {
    acoustic_in_ = ctx.bus().reader(topics::kAcousticRx, 64);
    acoustic_out_ = ctx.bus().writer(topics::kAcousticTx, ctx.identity());
  }
  executor_.emplace(*mission_);
  start_ns_ = ctx.now_ns();
  autostarted_ = !autostart_;
}

void ExecutionComponent::send(const std::string& to, std::vector<std::uint8_t> payload) {
  comms::AcousticPacket p;
  p.from_modem(modem_);
  p.to_modem(to);
  p.payload(std::move(payload));
  acoustic_out_.write(p);
}

void ExecutionComponent::apply(Context& ctx, const execution_core::Step& step) {
  for (const auto& m : step.sends) {
    send(m.to, {m.text.begin(), m.text.end()});
    spdlog::info("{}: sent '{}' to {}", ctx.name(), m.text, m.to);
  }
  if (step.report_due && nav_) {
    send(executor_->mission().report_to,
         comms_core::encode(comms_core::PositionReport{nav_->x_m(), nav_->y_m(), nav_->depth_m()}));
  }
  for (const auto& e : step.ended) {
    mission::MissionEvent ev;
    ev.kind(e.outcome == execution_core::Outcome::kDone ? mission::EVENT_TASK_DONE : mission::EVENT_TASK_FAILED);
    ev.task_id(e.task);
    ev.detail(e.task + ": " + execution_core::to_string(e.outcome) + " (" + e.why + ")");
    events_out_.write(ev);
    spdlog::info("{}: task {}", ctx.name(), ev.detail());
  }
  if (!step.command) return;
  control::BehaviorCommand c;
  c.task_id(step.command->task_id);
  std::string on;
  for (const auto& a : step.command->behaviors) {
    control::BehaviorActivation act;
    act.name(a.name);
    act.enabled(true);
    act.priority(a.priority);
    for (const auto& [k, v] : a.params) {
      if (!std::isfinite(v)) continue;  // an optional parameter left out
      common::Parameter p;
      p.key(k);
      p.value(v);
      act.parameters().push_back(p);
    }
    c.behaviors().push_back(act);
    on += (on.empty() ? "" : ", ") + a.name;
  }
  commands_out_.write(c);
  spdlog::info("{}: {} {}: behaviours {}", ctx.name(), execution_core::to_string(executor_->state()),
               step.command->task_id, on.empty() ? "none" : on);
}

void ExecutionComponent::step(Context& ctx) {
  const double t = static_cast<double>(ctx.now_ns() - start_ns_) * 1e-9;
  for (auto& n : nav_in_.take()) nav_ = std::move(n);
  if (!autostarted_) {  // in the first step, not at activation: every reader is there by then
    autostarted_ = true;
    apply(ctx, executor_->start(t));
  }
  for (const auto& r : requests_in_.take()) {
    switch (r.kind()) {
      case mission::REQUEST_START: apply(ctx, executor_->start(t)); break;
      case mission::REQUEST_PAUSE: apply(ctx, executor_->pause(t)); break;
      case mission::REQUEST_RESUME: apply(ctx, executor_->resume(t)); break;
      case mission::REQUEST_ABORT: {
        const auto step = executor_->abort(t, r.reason().empty() ? "abort requested by " + r.header().source_id() : r.reason());
        if (step.command) spdlog::warn("{}: {}", ctx.name(), executor_->history().back());  // the report's why
        apply(ctx, step);
        break;
      }
      default: break;  // the deliberative layer's
    }
  }
  for (const auto& p : plans_in_.take()) {  // the deliberative layer's: taken at the next boundary
    if (p.revision() <= offered_revision_) continue;
    offered_revision_ = p.revision();
    executor_->offer(from_idl(p));
    spdlog::info("{}: plan revision {} offered ({}); taken at the next task boundary", ctx.name(), p.revision(), p.reason());
  }
  for (const auto& e : events_in_.take()) {
    if (const auto ev = event_from_idl(e.kind())) apply(ctx, executor_->event(t, *ev, e.task_id(), e.detail()));
  }
  if (acoustic_) {
    for (const auto& r : acoustic_in_.take()) {
      if (r.to_modem() != modem_) continue;  // heard, for another modem
      apply(ctx, executor_->message(t, r.from_modem(), comms_core::payload_text(r.payload())));
    }
  }
  apply(ctx, executor_->tick(t));

  mission::MissionStatus st;
  st.mission_id(executor_->mission().id);
  st.revision(executor_->mission().revision);
  st.state(to_idl(executor_->state()));
  st.current_task(executor_->current() ? executor_->current()->id : "");
  st.task_elapsed_s(executor_->task_elapsed_s(t));
  st.task_progress(nav_ ? executor_->progress(t, nav_->x_m(), nav_->y_m(), nav_->depth_m()) : 0.0);
  for (const auto& h : executor_->history()) st.history().push_back(h);
  status_out_.write(st);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::execution() { return std::make_unique<ExecutionComponent>(); }

}  // namespace devre
