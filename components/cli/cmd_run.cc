#include <unistd.h>

#include <iostream>

#include "commands.h"

namespace devre::cli {

Action add_run(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::string overrides;
    double duration_s = -1.0;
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
  o->bus.add_to(app);
  o->clock.add_to(app);
  app.footer("Every component of the scenario runs in this process, each its own DDS participant\n"
             "(the embedded default: all sites on this machine). Ctrl-C or SIGTERM stops them all.\n"
             "With --clock lockstep the run is deterministic and as fast as the machine allows:\n"
             "  devre run scenarios/virtual_depth.yaml --clock lockstep --speed max");
  return [o] {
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
