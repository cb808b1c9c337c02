#pragma once
// Hosts components in one process: each gets its own DDS participant and its own thread, runs
// configure -> activate -> step -> deactivate -> shutdown, and sends a heartbeat on
// system/health once a second and at every state change. An exception from any hook puts that
// component in FAULT with the message; it never takes the process down.
//
// Two clocks (ClockOptions):
//   real time  each component steps at its own rate on the wall clock (monotonic), or sooner when
//              a reader wakes it; the scenario clock is the process's RealTimeClock. A data-
//              triggered component (`step: data`) steps on each driving sample, in the thread that
//              delivered it unless it is stepping already (then its own thread steps it once more),
//              and on its own thread when its watchdog finds no step for watchdog_s.
//   lockstep   the scenario clock moves in ticks: at each tick every component that is due
//              (period k / rate_hz from scenario time 0) steps, seeing exactly the samples written
//              before the tick, and the next tick starts when all have finished, in this process
//              and in every other site of the run. One host is the master (it publishes the ticks
//              on sim/clock); the others follow and answer on system/lockstep. The protocol and
//              its guarantees are in docs/ARCHITECTURE.md ("The scenario clock"). Data-triggered
//              components step in rounds within a tick, each round on the marks of what the rounds
//              before wrote, at most once per tick each.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <memory>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "devre/runtime/component.h"
#include "devre/runtime/links.h"
#include "devre/runtime/scenario.h"

namespace devre {

// What the host itself does on the bus, beside its components (for their ports and the keystore's
// permissions): every component's participant writes its heartbeat; the participant a host
// keeps for the lockstep protocol (named "lockstep@SITE") and the one following link faults
// ("links@SITE").
Ports heartbeat_ports();
Ports lockstep_ports();
Ports links_ports();
// The participant names the host gives its own participants, without "@SITE".
inline constexpr const char* kLockstepParticipant = "lockstep";
inline constexpr const char* kLinksParticipant = "links";

struct ClockOptions {
  enum class Mode { kRealtime, kLockstep };
  Mode mode = Mode::kRealtime;
  double speed = 0.0;              // lockstep: times real time; 0 = as fast as possible
  double timeout_s = 10.0;         // lockstep: a site or component silent this long is a fault [wall s]
  double startup_timeout_s = 30.0; // lockstep: for every site to come up and match [wall s]
  double duration_s = 0.0;         // lockstep master: scenario time to run; 0 = until stopped
  bool master = true;              // lockstep: this host publishes the ticks
  std::vector<std::string> expected;  // lockstep master: every instance of the run, on any site
  std::string site = "local";      // this host's name on system/lockstep
};

struct HostOptions {
  int domain_id = 0;
  Network network = Network::kLocal;
  double heartbeat_period_s = 1.0;
  ClockOptions clock{};
  // A lab scenario's sites and their link faults (LinkFilter::of); nullptr: no links.
  std::shared_ptr<LinkFilter> links{};
};

class ComponentHost {
 public:
  using Instances = std::vector<std::pair<const ComponentConfig*, std::unique_ptr<Component>>>;

  ComponentHost(Instances instances, HostOptions options);
  ~ComponentHost();

  // Starts every component's thread and returns once each has activated (or failed to). In
  // lockstep it then starts the clock (master) or follows it.
  void start();
  // Asks every component to stop; returns at once. In lockstep the master tells the other sites.
  void request_stop();
  // Waits for every component to finish shutting down.
  void join();
  // True if a component failed to activate, or the lockstep run hit a fault.
  bool failed() const { return failed_.load(); }
  // Lockstep: the run is over (duration reached, the master stopped it, or a fault).
  bool finished() const { return finished_.load(); }
  // Lockstep: a component never returned from step(); its thread cannot be joined.
  bool hung() const { return hung_.load(); }
  // Why the run failed or finished ("" while running).
  std::string reason() const;
  std::size_t size() const { return slots_.size(); }
  // Lockstep: the scenario time reached [ns] and the ticks stepped.
  std::int64_t scenario_ns() const;
  std::uint64_t ticks() const { return ticks_.load(); }
  // Lockstep master: rounds of data-triggered steps after the ticks' periodic ones.
  std::uint64_t rounds() const { return rounds_.load(); }
  // Lockstep master: wall time from the first tick to the stop [s] (start-up and shutdown excluded).
  double tick_wall_s() const { return tick_wall_s_.load(); }
  const Clock& clock() const { return *clock_; }
  // Lockstep: per component, the steps taken and the wall time they took (inputs awaited and
  // step), for `devre run --profile`. Read after join().
  struct StepProfile {
    std::string name;
    std::uint64_t steps;
    double wall_s;
  };
  std::vector<StepProfile> profile() const;
  // A hosted component's counters and latest error (its heartbeat's content), by instance name;
  // throws std::out_of_range for a name this host does not run. Final once join() returned.
  const HealthBook& health(const std::string& name) const;

 private:
  struct Slot;
  struct Site;
  void run(Slot& slot);
  // One step of a component (its exceptions counted as errors), under the slot's step_mutex.
  void step_slot(Slot& slot);
  // Lockstep: waits for a component's inputs up to the tick's marks, then steps it on the
  // scheduler's thread, watched by the watchdog (stepping_, progress_) and profiled; returns why it
  // could not ("" when done).
  std::string step_on_marks(Slot& slot);
  // Real time, `step: data`: a driving sample arrived (in the middleware's thread).
  void trigger(Slot& slot);
  void run_lockstep();
  void lockstep_master(Wakeup& wake, Reader<system::LockstepAck>& acks, Writer<system::Clock>& ticks_out);
  void lockstep_follower(Wakeup& wake, Reader<system::Clock>& ticks_in, Writer<system::LockstepAck>& ack_out);
  // Recreates best effort the endpoints of volatile topics that only this site uses.
  void relax_local_topics(const std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>>& totals);
  // Steps the local components due at `t`; returns why it could not ("" when done).
  std::string step_due(std::int64_t t);
  // Round > 0 of tick `tick` at `t`: steps the local data-triggered components whose driving
  // topics' marks moved since they last stepped (or, in a watchdog round, whose watchdog is due),
  // each at most once per tick; returns why it could not ("" when done).
  std::string step_triggered(std::int64_t t, std::uint64_t tick, bool watchdog);
  // Lockstep: local data-triggered components that step_triggered would step now.
  bool triggered_pending(std::uint64_t tick) const;
  bool watchdog_pending(std::int64_t t, std::uint64_t tick) const;
  // Lockstep: the earliest watchdog of the local data-triggered components.
  std::int64_t next_watchdog_ns() const;
  void finish(bool failed, const std::string& why);
  // Every component thread arrives here after deactivating (or failing); waits for the others.
  void arrive_deactivated();
  // Teardown in two phases: every endpoint of the host is deleted before any participant is
  // (host.cc, teardown()). A component thread arrives here once its endpoints are gone and waits
  // for the others'; the scheduler waits for them all (await_released) before it deletes its own.
  void arrive_released();
  void await_released();
  // The run's network, or Network::kProcess for a lockstep run on a local network whose every
  // participant is in this process (shared memory would carry nothing there, and its segments
  // cost each participant's start).
  Network participant_network() const {
    return lockstep_clock_ != nullptr && in_process_ && options_.network == Network::kLocal ? Network::kProcess
                                                                                            : options_.network;
  }

  HostOptions options_;
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<Participant> links_bus_;  // follows system/faults for options_.links
  LockstepClock* lockstep_clock_ = nullptr;
  bool in_process_ = false;  // lockstep: every participant of the run is in this process
  std::vector<std::unique_ptr<Slot>> slots_;
  std::thread scheduler_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<bool> finished_{false};
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> rounds_{0};
  std::atomic<double> tick_wall_s_{0.0};
  mutable std::mutex reason_mutex_;
  std::string reason_;
  Marks marks_;  // the marks of the tick being stepped (lockstep)
  std::atomic<Slot*> stepping_{nullptr};    // the component in step() (lockstep)
  std::atomic<std::uint64_t> progress_{0};  // steps finished (lockstep)
  std::atomic<bool> hung_{false};
  std::mutex watchdog_mutex_;
  std::condition_variable watchdog_cv_;
  bool scheduler_started_ = false;  // under watchdog_mutex_, like scheduler_done_
  bool scheduler_done_ = false;
  std::mutex barrier_mutex_;
  std::condition_variable barrier_cv_;
  std::size_t deactivated_ = 0;
  std::size_t released_ = 0;  // component threads whose endpoints are deleted (under barrier_mutex_)
  std::mutex teardown_mutex_;  // one component's entities are deleted at a time
  bool links_released_ = false;  // links_bus_'s reader deleted (under teardown_mutex_)
};

// SIGINT and SIGTERM as a stop request. install() blocks both signals in the calling thread and
// in every thread created after it, so it must run before any participant exists; wait_for()
// then receives them synchronously.
class StopSignal {
 public:
  static void install();
  // Returns the signal number if one arrived within `timeout`, else 0.
  static int wait_for(std::chrono::milliseconds timeout);
};

}  // namespace devre
