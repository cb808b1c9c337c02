#pragma once
// The control execution layer's state machine (paper section 5.2), without DDS: runs a Mission,
// entering each task with its behaviour command and leaving it on the outcome the events, its
// deadline or its duration give. Time is the caller's (the scenario clock), in seconds.
//
//   start    idle -> running, enters the start task
//   pause    running -> paused: the command becomes "hold" (only the task's depth kept, if it
//            has one); the task's clock stops
//   resume   paused -> running: the task's command again, its clock goes on
//   abort    running or paused -> aborted: the command is "surface" alone
//   event    an event for the task in force (its task id) may end it: its done event -> done,
//            one of the mission's fail_on -> failed, the reactive layer's timeout -> timeout
//   tick     the task's deadline (timeout_s) and duration (duration_s) on the task's clock; a
//            send task ends done (its packet went out on entry); the report task is due every
//            report_period_s while running (first at the start)
//   message  a packet the vehicle's modem received is kept (from, text) while the mission runs; a
//            wait_message task ends done on one from its modem containing its text, received
//            while it waits or at any time since the start (at the first tick in the task)
// A task's end follows its transition: another task, end (done: the mission ends, every
// behaviour off) or abort (the mission failed: surface alone). A new plan offered while running
// is taken at the next task boundary, never mid-task: the next task is looked up in it by id
// (its start task if the id is not there).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "execution/mission.h"

namespace devre::execution_core {

enum class MissionState { kIdle, kRunning, kPaused, kDone, kFailed, kAborted };
const char* to_string(MissionState state);
enum class Outcome { kDone, kFailed, kTimeout };
const char* to_string(Outcome outcome);

// A behaviour command: the complete set of behaviours on, for a task (its id) or for none.
struct Command {
  std::string task_id;
  std::vector<Activation> behaviors;
};

// A packet for the vehicle's modem to send (a send task's text).
struct Message {
  std::string to;
  std::string text;
};

// What a call changed: the command to send (when it changed), the tasks that ended, what goes to
// the modem, and whether the report task's position is due.
struct Step {
  std::optional<Command> command;
  std::vector<Message> sends;
  bool report_due = false;
  struct Ended {
    std::string task;
    Outcome outcome;
    std::string why;
  };
  std::vector<Ended> ended;
};

class Executor {
 public:
  explicit Executor(Mission mission);

  Step start(double t_s);
  Step pause(double t_s);
  Step resume(double t_s);
  Step abort(double t_s, const std::string& why = "abort requested");
  Step event(double t_s, Event event, const std::string& task_id, const std::string& detail = "");
  // The report task's period (while running) and a send task's end (at the tick after it entered).
  Step tick(double t_s);
  // A packet the vehicle's modem received: ends a wait_message task waiting for it.
  Step message(double t_s, const std::string& from, const std::string& text);
  // Takes effect at the next task boundary (now, if the mission is not running a task).
  void offer(Mission plan);

  MissionState state() const { return state_; }
  const Mission& mission() const { return mission_; }
  const Task* current() const { return mission_.find(current_); }
  double task_elapsed_s(double t_s) const;
  // The current task's progress in [0, 1], from the navigation estimate where the task has a goal.
  double progress(double t_s, double x_m, double y_m, double depth_m);
  // One line per task ended: "ID: done at 35.2 s (why)".
  const std::vector<std::string>& history() const { return history_; }

 private:
  Step enter(double t_s, const std::string& id);
  Step finish(double t_s, Outcome outcome, const std::string& why);
  Step tick_task(double t_s);  // the task's own end on the clock
  Command hold_command() const;

  Mission mission_;
  std::optional<Mission> offered_;
  MissionState state_ = MissionState::kIdle;
  std::string current_;
  double entered_s_ = 0.0, paused_total_s_ = 0.0, paused_at_s_ = 0.0;
  std::optional<double> start_distance_m_;
  std::optional<double> next_report_s_;
  double started_s_ = 0.0;
  std::vector<std::pair<std::string, std::string>> received_;  // (from, text) since the start
  const std::pair<std::string, std::string>* received_for(const Task& t) const;
  std::vector<std::string> history_;
};

}  // namespace devre::execution_core
