#include "execution/executor.h"

#include "devre/behaviors.h"
#include "devre/names.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace devre::execution_core {

namespace {

constexpr EnumName<MissionState> kMissionStateNames[] = {
    {MissionState::kIdle, "idle"}, {MissionState::kRunning, "running"}, {MissionState::kPaused, "paused"},
    {MissionState::kDone, "done"}, {MissionState::kFailed, "failed"},   {MissionState::kAborted, "aborted"}};
constexpr EnumName<Outcome> kOutcomeNames[] = {
    {Outcome::kDone, "done"}, {Outcome::kFailed, "failed"}, {Outcome::kTimeout, "timeout"}};

}  // namespace

const char* to_string(MissionState state) { return name_of(kMissionStateNames, state); }

const char* to_string(Outcome outcome) { return name_of(kOutcomeNames, outcome); }

Executor::Executor(Mission mission) : mission_(std::move(mission)) {}

double Executor::task_elapsed_s(double t_s) const {
  if (state_ != MissionState::kRunning && state_ != MissionState::kPaused) return 0.0;
  const double until = state_ == MissionState::kPaused ? paused_at_s_ : t_s;
  return until - entered_s_ - paused_total_s_;
}

Step Executor::enter(double t_s, const std::string& id) {
  Step s;
  const std::string next = mission_.find(id) ? id : mission_.start;
  current_ = next;
  entered_s_ = t_s;
  paused_total_s_ = 0.0;
  start_distance_m_.reset();
  state_ = MissionState::kRunning;
  s.command = Command{current_, current()->behaviors};
  if (current()->kind == TaskKind::kSend) s.sends.push_back({current()->peer, current()->text});
  return s;
}

Step Executor::start(double t_s) {
  if (state_ != MissionState::kIdle) return {};
  next_report_s_.reset();
  started_s_ = t_s;
  received_.clear();
  return enter(t_s, mission_.start);
}

Command Executor::hold_command() const {
  Command c{current_, {}};
  const Task* t = current();
  if (t == nullptr) return c;
  for (const auto& a : t->behaviors) {
    if (a.name == mission_.depth_behavior) c.behaviors.push_back(a);
  }
  if (c.behaviors.empty() && std::isfinite(t->depth_m)) c.behaviors.push_back({mission_.depth_behavior, 1.0, {{behaviors::key::kDepth, t->depth_m}}});
  return c;
}

Step Executor::pause(double t_s) {
  if (state_ != MissionState::kRunning) return {};
  state_ = MissionState::kPaused;
  paused_at_s_ = t_s;
  Step s;
  s.command = hold_command();
  return s;
}

Step Executor::resume(double t_s) {
  if (state_ != MissionState::kPaused) return {};
  paused_total_s_ += t_s - paused_at_s_;
  state_ = MissionState::kRunning;
  Step s;
  s.command = Command{current_, current()->behaviors};
  return s;
}

Step Executor::abort(double t_s, const std::string& why) {
  if (state_ != MissionState::kRunning && state_ != MissionState::kPaused) return {};
  char line[256];
  std::snprintf(line, sizeof line, "%s: aborted at %.1f s (%s)", current_.c_str(), t_s, why.c_str());
  history_.push_back(line);
  state_ = MissionState::kAborted;
  Step s;
  s.command = Command{current_, {{mission_.surface_behavior, 1.0, {}}}};
  return s;
}

Step Executor::finish(double t_s, Outcome outcome, const std::string& why) {
  // A task boundary: a plan offered meanwhile is taken here, and the task's transition is the new
  // plan's (if the new plan still has the task; else the old one's).
  Task ended = *current();
  if (offered_) {
    mission_ = std::move(*offered_);
    offered_.reset();
    if (const Task* in_new = mission_.find(ended.id)) ended = *in_new;
  }
  const Task* t = &ended;
  const std::string to = outcome == Outcome::kDone ? t->on_done : outcome == Outcome::kFailed ? t->on_failed : t->on_timeout;
  char line[256];
  std::snprintf(line, sizeof line, "%s: %s at %.1f s (%s)", current_.c_str(), to_string(outcome), t_s, why.c_str());
  history_.push_back(line);
  Step s;
  s.ended.push_back({current_, outcome, why});
  if (to == kEnd) {
    state_ = MissionState::kDone;
    s.command = Command{current_, {}};  // every behaviour off
    return s;
  }
  if (to == kAbort) {
    state_ = MissionState::kFailed;
    s.command = Command{current_, {{mission_.surface_behavior, 1.0, {}}}};
    return s;
  }
  Step next = enter(t_s, to);
  next.ended = std::move(s.ended);
  return next;
}

Step Executor::event(double t_s, Event event, const std::string& task_id, const std::string& detail) {
  if (state_ != MissionState::kRunning || task_id != current_) return {};  // not for the task in force
  const Task* t = current();
  const std::string why = std::string(to_string(event)) + (detail.empty() ? "" : ": " + detail);
  if (t->done_on && event == *t->done_on) return finish(t_s, Outcome::kDone, why);
  if (event == Event::kTimeout) return finish(t_s, Outcome::kTimeout, why);
  if (mission_.fail_on.count(event)) return finish(t_s, Outcome::kFailed, why);
  return {};
}

Step Executor::tick(double t_s) {
  if (state_ != MissionState::kRunning) return {};
  bool report = false;
  if (!mission_.report_to.empty() && mission_.report_period_s > 0) {
    if (!next_report_s_) next_report_s_ = started_s_ + mission_.report_offset_s;
    if (t_s >= *next_report_s_) {
      report = true;
      next_report_s_ = *next_report_s_ + mission_.report_period_s;
    }
  }
  Step s = tick_task(t_s);
  s.report_due = report;
  return s;
}

const std::pair<std::string, std::string>* Executor::received_for(const Task& t) const {
  for (const auto& m : received_) {
    if (m.first == t.peer && m.second.find(t.text) != std::string::npos) return &m;
  }
  return nullptr;
}

Step Executor::message(double t_s, const std::string& from, const std::string& text) {
  if (state_ != MissionState::kRunning && state_ != MissionState::kPaused) return {};
  received_.emplace_back(from, text);
  const Task* t = current();
  if (state_ != MissionState::kRunning || t == nullptr || t->kind != TaskKind::kWaitMessage) return {};
  if (received_for(*t) == nullptr) return {};
  return finish(t_s, Outcome::kDone, "message from " + from + ": " + text);
}

Step Executor::tick_task(double t_s) {
  const Task* t = current();
  const double elapsed = task_elapsed_s(t_s);
  if (t->kind == TaskKind::kSend) return finish(t_s, Outcome::kDone, "sent to " + t->peer);
  if (t->kind == TaskKind::kWaitMessage) {  // said before the task began
    if (const auto* m = received_for(*t)) return finish(t_s, Outcome::kDone, "message from " + m->first + ": " + m->second);
  }
  char why[96];
  if (t->timeout_s > 0 && elapsed >= t->timeout_s) {
    std::snprintf(why, sizeof why, "deadline of %.1f s passed", t->timeout_s);
    return finish(t_s, Outcome::kTimeout, why);
  }
  if (!t->done_on && t->duration_s > 0 && elapsed >= t->duration_s) {
    std::snprintf(why, sizeof why, "%.1f s held", t->duration_s);
    return finish(t_s, Outcome::kDone, why);
  }
  return {};
}

void Executor::offer(Mission plan) {
  if (state_ == MissionState::kRunning || state_ == MissionState::kPaused) {
    offered_ = std::move(plan);
  } else {
    mission_ = std::move(plan);
  }
}

double Executor::progress(double t_s, double x_m, double y_m, double depth_m) {
  const Task* t = current();
  if (t == nullptr || (state_ != MissionState::kRunning && state_ != MissionState::kPaused)) {
    return state_ == MissionState::kDone ? 1.0 : 0.0;
  }
  double remaining = NAN;
  if (std::isfinite(t->x_m)) remaining = std::hypot(t->x_m - x_m, t->y_m - y_m);
  else if (t->kind == TaskKind::kDive && std::isfinite(t->depth_m)) remaining = std::abs(t->depth_m - depth_m);
  else if (t->kind == TaskKind::kSurface) remaining = std::max(0.0, depth_m);
  if (std::isfinite(remaining)) {
    if (!start_distance_m_) start_distance_m_ = std::max(remaining, 1e-9);
    return std::clamp(1.0 - remaining / *start_distance_m_, 0.0, 1.0);
  }
  if (t->duration_s > 0) return std::clamp(task_elapsed_s(t_s) / t->duration_s, 0.0, 1.0);
  return 0.0;
}

}  // namespace devre::execution_core
