#include <fcntl.h>
#include "devre/runtime/log.h"
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <iostream>

#include "commands.h"

namespace devre::cli {
namespace {

// Successive runs of one scenario in this process (devre batch's workers): a line of standard
// input names a run's directory; the run happens there as `devre run SCENARIO --overrides
// DIR/overrides.yaml` would run it, its output in DIR/run.log, and its exit code goes out on a line
// of standard output. The participants of one run are kept for the next (participant_pool), so a
// run pays neither their creation nor their discovery. The end of standard input, or a run stopped
// by a signal, ends the worker.
int serve_runs(const std::string& scenario_path, double duration_s, const BusOptions& bus, const ClockFlags& clock) {
  participant_pool::enable();
  const int answers = ::dup(1);
  const int own_err = ::dup(2);
  if (answers < 0 || own_err < 0) {
    std::cerr << "devre run --serve: " << std::strerror(errno) << '\n';
    return 1;
  }
  ::fcntl(answers, F_SETFD, FD_CLOEXEC);
  ::fcntl(own_err, F_SETFD, FD_CLOEXEC);
  int rc = 0;
  int served = 0;
  std::string dir;
  while (std::getline(std::cin, dir)) {
    if (dir.empty()) continue;
    if (::chdir(dir.c_str()) != 0) {
      const std::string why = "devre run --serve: " + dir + ": " + std::strerror(errno) + "\n";
      (void)!::write(own_err, why.data(), why.size());
      rc = 2;
      break;
    }
    const int log = ::open("run.log", O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log >= 0) {
      std::cout.flush();
      std::cerr.flush();
      ::dup2(log, 1);
      ::dup2(log, 2);
      ::close(log);
    }
    ++served;
    spdlog::info("devre run --serve: run {} of this worker, {} participants kept from the runs before", served,
                 participant_pool::kept());
    int code = 2;
    if (auto scenario = load_scenario(scenario_path, std::filesystem::exists("overrides.yaml") ? "overrides.yaml" : "")) {
      const double duration = duration_s >= 0 ? duration_s : scenario->duration_s();
      code = run_instances(*scenario, {}, duration, bus, clock, "run");
    }
    std::cout.flush();
    std::cerr.flush();
    spdlog::default_logger()->flush();
    const std::string answer = std::to_string(code) + "\n";
    if (::write(answers, answer.data(), answer.size()) != static_cast<ssize_t>(answer.size())) break;
    if (stop_signalled()) break;
  }
  ::dup2(own_err, 2);
  participant_pool::clear();
  return rc;
}

}  // namespace

Action add_run(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::string overrides;
    double duration_s = -1.0;
    bool serve = false;
    BusOptions bus;
    ClockFlags clock;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scenario", o->scenario, "scenario file")->required()->check(scenario_file());
  app.add_option("--duration", o->duration_s,
                 "stop after this many seconds of scenario time (default: the scenario's duration_s; 0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--overrides", o->overrides,
                 "apply this file's values to the scenario's keys and add its faults first (a campaign's run: "
                 "docs/CAMPAIGNS.md)")
      ->check(CLI::ExistingFile);
  app.add_flag("--serve", o->serve,
               "run the scenario again for each directory named on a line of standard input, in that "
               "directory, with its overrides.yaml (if any) and its output in its run.log; answer each with "
               "its exit code on a line of standard output; participants are kept from run to run (devre "
               "batch's workers)");
  o->bus.add_to(app);
  o->clock.add_to(app);
  app.footer("Every component of the scenario runs in this process, each its own DDS participant\n"
             "(the embedded default: all sites on this machine). Ctrl-C or SIGTERM stops them all.\n"
             "With --clock lockstep the run is deterministic and as fast as the machine allows:\n"
             "  devre run scenarios/virtual_depth.yaml --clock lockstep --speed max");
  return [o] {
    if (o->serve) {
      if (!o->overrides.empty()) {
        std::cerr << "devre run: --serve takes each run's overrides.yaml from its directory, not --overrides\n";
        return 2;
      }
      return serve_runs(o->scenario, o->duration_s, o->bus, o->clock);
    }
    auto scenario = load_scenario(o->scenario, o->overrides);
    if (!scenario) return 2;
    const double duration = o->duration_s >= 0 ? o->duration_s : scenario->duration_s();
    return run_instances(*scenario, {}, duration, o->bus, o->clock, "run");
  };
}

Action add_node(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::vector<std::string> components;
    std::string site;
    double duration_s = 0.0;
    BusOptions bus;
    ClockFlags clock;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--scenario", o->scenario, "scenario file")->required()->check(scenario_file());
  auto* comp = app.add_option("--component", o->components, "component instance to host (repeatable)");
  auto* site = app.add_option("--site", o->site, "host every component the scenario deploys on this site");
  comp->excludes(site);
  app.add_option("--duration", o->duration_s,
                 "stop after this many seconds (0 = until SIGTERM; in lockstep the master site stops the run "
                 "after the scenario's duration_s)")
      ->check(CLI::NonNegativeNumber);
  o->bus.add_to(app);
  o->clock.add_to(app);
  app.footer("The daemon that deployment scripts (deploy/) start on each machine of a lab. Each hosted\n"
             "component is its own DDS participant. SIGTERM stops it cleanly. In lockstep every site\n"
             "takes --clock lockstep; the site hosting the dynamics engine (or a clock component) is\n"
             "the master and stops every site at the end.");
  return [o] {
    auto scenario = load_scenario(o->scenario);
    if (!scenario) return 2;
    std::vector<std::string> names = o->components;
    if (!o->site.empty()) {
      const Site* s = scenario->site(o->site);
      if (s == nullptr) {
        std::vector<std::string> all;
        for (const auto& x : scenario->sites()) all.push_back(x.name);
        std::cerr << scenario->file().string() << ":1:1: deploy.sites." << o->site
                  << ": no such site (allowed: " << join(all) << ")\n";
        return 2;
      }
      names = s->components;
    }
    if (names.empty()) {
      std::cerr << "devre node: name at least one --component or a --site\n";
      return 2;
    }
    const std::string site_name = !o->site.empty() ? o->site : "node-" + std::to_string(::getpid());
    return run_instances(*scenario, names, o->duration_s, o->bus, o->clock, site_name);
  };
}

}  // namespace devre::cli
