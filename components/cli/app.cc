// The devre command line (app.h), which main.cc calls. See `devre --help` and README.md.

#include <spdlog/sinks/stdout_color_sinks.h>
#include "devre/runtime/log.h"

#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/log/Log.hpp>
#include <iostream>
#include <map>

#include "app.h"
#include "commands.h"
#include "devre/runtime/host.h"
#include "devre/runtime/version.h"

namespace {

// Every command has deleted its participants when it returns. What is left to run at exit is
// the DDS factory's static destructor, which sleeps 100 ms (RTPSDomain::stopAll) for threads
// that no longer exist: a tenth of a lockstep run's wall time. So flush every log and exit.
[[noreturn]] void finish(int rc) {
  eprosima::fastdds::dds::Log::Flush();
  spdlog::shutdown();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(rc);
}

namespace cli = devre::cli;

// Every command: its name, what `devre --help` says of it, and what adds its options.
struct Command {
  const char* name;
  const char* help;
  cli::Action (*add)(CLI::App&);
};

const Command kCommands[] = {
    {"check", "validate scenarios and every file they include", cli::add_check},
    {"behaviors", "the behaviour kinds and their parameters: units, ranges, defaults (the mission contract)", cli::add_behaviors},
    {"run", "run every component of a scenario on this machine", cli::add_run},
    {"node", "host some components of a scenario (the daemon deployment scripts start)", cli::add_node},
    {"topics", "list the topics seen on the bus with their types, writers and readers", cli::add_topics},
    {"echo", "print the samples of a topic", cli::add_echo},
    {"pub", "publish a sample given as JSON, once or at a rate", cli::add_pub},
    {"emulate", "emulate the vehicle's sensors and thrusters behind their serial protocols (real mode on a desk)", cli::add_emulate},
    {"source", "switch one sensor or actuator to real, virtual or off while running", cli::add_source},
    {"fault", "inject a fault on a device, or clear it, while running (system/faults)", cli::add_fault},
    {"safety", "the safety supervisor's level and rules tripped; reset it (safety/status, safety/request)", cli::add_safety},
    {"console", "the operator console in a browser (and Foxglove Studio) over WebSocket, outside a scenario", cli::add_console},
    {"record", "record topics into an MCAP file (opens in Foxglove Studio and Lichtblick)", cli::add_record},
    {"replay", "publish a recording again, marked replay, in real time or in lockstep", cli::add_replay},
    {"info", "what a recording holds: topics, types, counts, rates, time span, and whether it is complete", cli::add_info},
    {"recover", "rewrite a recording left incomplete (a killed recorder) with its summary and index", cli::add_recover},
    {"export", "a topic of a recording as CSV or JSON lines, decoded with the file's own schema", cli::add_export},
    {"plot", "fields of a topic of a recording against time, as a PNG", cli::add_plot},
    {"diff", "compare two recordings topic by topic; exit 1 when they differ beyond tolerance", cli::add_diff},
    {"batch", "a test campaign: many lockstep runs with drawn values and faults, judged, with a report", cli::add_batch},
    {"latency", "the reaction time of a running system: sensor sample to propellers, p50/p99/max live", cli::add_latency},
    {"security", "the lab's keystore for DDS-Security: init, add (permissions from the ports), revoke, check", cli::add_security},
    {"doctor", "check this machine for a run or a lab: network, multicast, domain, shared memory, clock, serial ports", cli::add_doctor},
    {"world", "world files: `devre world render WORLD -o map.png` draws the map view", cli::add_world},
};

}  // namespace

int devre::cli::run(int argc, char** argv) {
  // Before any thread exists: SIGINT/SIGTERM become a stop request received by the main loop.
  devre::StopSignal::install();
  auto logger = spdlog::stderr_color_mt("devre");
  logger->set_pattern("%H:%M:%S.%e %^%l%$ %v");
  spdlog::set_default_logger(logger);

  CLI::App app{
      "DEVRE: Distributed Environment for Virtual and/or Real Experiments for underwater robots.\n"
      "Every sensor, actuator, the dynamics engine, the world service and each control layer is\n"
      "its own DDS participant; a scenario file says which run, where, and from which source."};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "log debug messages");
  app.set_version_flag("--version", devre::version::describe(), "the version and the git commit devre was built from");
  std::map<CLI::App*, devre::cli::Action> actions;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    actions[sub] = c.add(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);
  for (auto& [sub, action] : actions) {
    if (sub->parsed()) {
      int rc = 1;
      try {
        rc = action();
      } catch (const std::exception& e) {
        std::cerr << "devre " << sub->get_name() << ": " << e.what() << '\n';
      }
      finish(rc);
    }
  }
  return 2;
}
