#include <iostream>

#include "commands.h"
#include "registry.h"

namespace devre::cli {

Action add_check(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  app.add_option("scenario", *files, "scenario files")->required()->check(scenario_file());
  app.add_flag("-q,--quiet", *quiet, "print only errors");
  app.footer("Loads each scenario and the files it includes, and has every component validate its own\n"
             "section. Errors are one line each, FILE:LINE:COL: KEY: problem. Exit code 2 if any fails.");
  return [files, quiet] {
    int failures = 0;
    for (const auto& f : *files) {
      auto scenario = load_scenario(f);
      if (!scenario) {
        ++failures;
        continue;
      }
      try {
        const auto instances = instantiate(*scenario, builtin_registry());
        if (!*quiet) std::cout << "ok " << f << " (" << scenario->name() << ", " << instances.size() << " components)\n";
      } catch (const ConfigError& e) {
        std::cerr << e.what() << '\n';
        ++failures;
      }
    }
    return failures == 0 ? 0 : 2;
  };
}

}  // namespace devre::cli
