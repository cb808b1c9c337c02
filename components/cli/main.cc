// devre: the DEVRE command line. See `devre --help` and README.md.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/log/Log.hpp>
#include <iostream>
#include <map>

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

}  // namespace

int main(int argc, char** argv) {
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
  auto add = [&](const char* name, const char* help, devre::cli::Action (*make)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, help);
    actions[sub] = make(*sub);
  };
  add("check", "validate scenarios and every file they include", devre::cli::add_check);
  add("behaviors", "the behaviour kinds and their parameters: units, ranges, defaults (the mission contract)",
      devre::cli::add_behaviors);
  add("run", "run every component of a scenario on this machine", devre::cli::add_run);
  add("node", "host some components of a scenario (the daemon deployment scripts start)", devre::cli::add_node);
  add("topics", "list the topics seen on the bus with their types, writers and readers", devre::cli::add_topics);
  add("echo", "print the samples of a topic", devre::cli::add_echo);
  add("pub", "publish a sample given as JSON, once or at a rate", devre::cli::add_pub);
  add("emulate", "emulate the vehicle's sensors and thrusters behind their serial protocols (real mode on a desk)",
      devre::cli::add_emulate);
  add("source", "switch one sensor or actuator to real, virtual or off while running", devre::cli::add_source);
  add("fault", "inject a fault on a device, or clear it, while running (system/faults)", devre::cli::add_fault);
  add("safety", "the safety supervisor's level and rules tripped; reset it (safety/status, safety/request)",
      devre::cli::add_safety);
  add("console", "the operator console in a browser (and Foxglove Studio) over WebSocket, outside a scenario",
      devre::cli::add_console);
  add("record", "record topics into an MCAP file (opens in Foxglove Studio and Lichtblick)", devre::cli::add_record);
  add("replay", "publish a recording again, marked replay, in real time or in lockstep", devre::cli::add_replay);
  add("info", "what a recording holds: topics, types, counts, rates, time span, and whether it is complete", devre::cli::add_info);
  add("recover", "rewrite a recording left incomplete (a killed recorder) with its summary and index", devre::cli::add_recover);
  add("export", "a topic of a recording as CSV or JSON lines, decoded with the file's own schema", devre::cli::add_export);
  add("plot", "fields of a topic of a recording against time, as a PNG", devre::cli::add_plot);
  add("diff", "compare two recordings topic by topic; exit 1 when they differ beyond tolerance", devre::cli::add_diff);
  add("batch", "a test campaign: many lockstep runs with drawn values and faults, judged, with a report",
      devre::cli::add_batch);
  add("latency", "the reaction time of a running system: sensor sample to propellers, p50/p99/max live",
      devre::cli::add_latency);
  add("security", "the lab's keystore for DDS-Security: init, add (permissions from the ports), revoke, check",
      devre::cli::add_security);
  add("doctor", "check this machine for a run or a lab: network, multicast, domain, shared memory, clock, serial ports",
      devre::cli::add_doctor);
  add("world", "world files: `devre world render WORLD -o map.png` draws the map view", devre::cli::add_world);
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
