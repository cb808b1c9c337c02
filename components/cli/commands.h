#pragma once
// Subcommands of the devre executable. Each add_* function declares its options on `app` and
// returns the action to run when that subcommand is chosen. Actions return the exit code:
// 0 success, 1 runtime failure, 2 bad input (configuration or usage).

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "devre/runtime/bus.h"
#include "devre/runtime/scenario.h"

namespace devre::cli {

using Action = std::function<int()>;

Action add_check(CLI::App& app);
Action add_behaviors(CLI::App& app);
Action add_run(CLI::App& app);
Action add_node(CLI::App& app);
Action add_topics(CLI::App& app);
Action add_echo(CLI::App& app);
Action add_source(CLI::App& app);
Action add_fault(CLI::App& app);
Action add_safety(CLI::App& app);
Action add_pub(CLI::App& app);
Action add_world(CLI::App& app);
Action add_record(CLI::App& app);
Action add_replay(CLI::App& app);
Action add_info(CLI::App& app);
Action add_recover(CLI::App& app);
Action add_export(CLI::App& app);
Action add_plot(CLI::App& app);
Action add_diff(CLI::App& app);
Action add_emulate(CLI::App& app);
Action add_console(CLI::App& app);
Action add_batch(CLI::App& app);
Action add_doctor(CLI::App& app);
Action add_latency(CLI::App& app);
Action add_security(CLI::App& app);

// After a writer has matched a reader, how long the reader's side of the same match may take
// [ms]: a volatile reader drops samples from a writer it has not matched yet (pub, replay).
inline constexpr int kReaderSideMatch = 200;

// Options every bus-facing subcommand shares.
struct BusOptions {
  int domain_id = -1;           // -1: from DEVRE_DOMAIN_ID, else the scenario, else 0
  std::string network;          // "": from DEVRE_NETWORK, else the scenario, else local
  std::string security;         // "enforce", "off", "": enforce when a keystore is named
  std::string keystore;         // "": from DEVRE_SECURITY_KEYSTORE, else the site's, else the scenario's
  std::string identity;         // "": the command's own (a tool's observer or operator; a host's per component)
  void add_to(CLI::App& sub);
  int resolve_domain(const Scenario* scenario) const;
  Network resolve_network(const Scenario* scenario) const;
  // The keystore named for this process ("" when none or --security off): --keystore, else
  // DEVRE_SECURITY_KEYSTORE, else the site's security.keystore, else the scenario's.
  std::string resolve_keystore(const Scenario* scenario, const std::string& site) const;
  // Sets this process's DDS-Security (devre/runtime/security.h) before any participant exists:
  // `tool_identity` is what a tool authenticates as without --identity ("" for a host of
  // components, whose participants are each their component). False after saying why on stderr.
  bool apply_security(const Scenario* scenario, const std::string& site, const std::string& tool_identity) const;
  // A tool's session named `name` on the bus of these options, outside a scenario; where the run
  // is secured it authenticates as `tool_identity` (security::kOperator, kObserver or kPlayer).
  // `listener` as Participant's. nullptr after saying why on stderr.
  std::unique_ptr<class ToolSession> tool_session(const std::string& name, const std::string& tool_identity,
                                                  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr) const;
};

// A command's participant on a running scenario's bus: its readers wake one waiter, its writers
// are a real source named after the command.
class ToolSession {
 public:
  ToolSession(std::unique_ptr<Participant> participant, std::string name)
      : participant_(std::move(participant)), name_(std::move(name)) {}
  Participant& participant() { return *participant_; }
  Wakeup& wakeup() { return wakeup_; }
  int domain_id() const { return participant_->domain_id(); }
  template <typename T>
  Reader<T> reader(const Topic<T>& topic, std::size_t capacity) {
    return participant_->reader(topic, capacity, &wakeup_);
  }
  template <typename T>
  Writer<T> writer(const Topic<T>& topic) {
    return participant_->writer(topic, {common::SOURCE_REAL, name_});
  }
  // Calls `done` at each wake-up (and at least every 100 ms) until it is true or `wait_s` has
  // passed; its last answer.
  template <typename Done>
  bool wait_for(double wait_s, Done&& done) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long>(wait_s * 1000));
    while (Clock::now() < deadline) {
      if (done()) return true;
      wakeup_.wait_until(std::min(deadline, Clock::now() + std::chrono::milliseconds(100)));
    }
    return done();
  }

 private:
  Wakeup wakeup_;  // first: it outlives the participant whose readers notify it
  std::unique_ptr<Participant> participant_;
  std::string name_;
};

// Publishes one sample (stamped `stamp_ns`, else now) once the writer has matched a reader within
// 3 s and that reader's side has had time to match it too, then waits for the readers'
// acknowledgement. False when no reader matched.
template <typename T>
bool publish_matched(Writer<T>& writer, T& sample, std::optional<std::int64_t> stamp_ns = std::nullopt) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (writer.matched() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (writer.matched() == 0) return false;
  std::this_thread::sleep_for(std::chrono::milliseconds(kReaderSideMatch));
  if (stamp_ns) {
    writer.write_stamped(sample, *stamp_ns);
  } else {
    writer.write(sample);
  }
  writer.wait_acknowledged(std::chrono::seconds(3));
  return true;
}

// Options of the commands that host components (run, node).
struct ClockFlags {
  std::string clock;  // "": the scenario's clock.mode
  std::string speed;  // "": the scenario's clock.speed; "max" or a number
  void add_to(CLI::App& sub);
};

// A scenario argument: an existing file, or the name of a scenario devre ships
// (share/devre/scenarios: `devre run virtual_depth`).
CLI::Validator scenario_file();

// Loads a scenario, printing a configuration error as one line on stderr. nullptr on error.
// With `overrides_file` (a campaign's run, devre/runtime/overrides.h) applied first.
std::shared_ptr<Scenario> load_scenario(const std::string& path, const std::string& overrides_file = "");
// The contract's topic of that name, or nullptr after saying on stderr, as `command`, that there
// is none and which there are.
const TopicInfo* find_topic(const std::string& command, const std::string& name);

// Runs the named instances of `scenario` (all if empty) until SIGINT/SIGTERM or `duration_s`
// (0 = forever; wall time in real time, scenario time in lockstep). `site` names this process on
// system/lockstep. Returns the exit code.
int run_instances(Scenario& scenario, const std::vector<std::string>& names, double duration_s,
                  const BusOptions& bus, const ClockFlags& clock, const std::string& site);
// True once a SIGINT or SIGTERM stopped a run_instances of this process.
bool stop_signalled();

}  // namespace devre::cli
