// devre behaviors: the mission-to-behaviour contract (devre/behaviors.h) as a table or JSON: every
// behaviour kind, its parameters with unit, range and default, and the rule inputs it feeds.

#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "devre/behaviors.h"

namespace devre::cli {
namespace {

std::string default_text(const std::optional<double>& def) {
  if (!def) return "required";
  if (std::isnan(*def)) return "none (optional)";
  return format_number(*def);
}

}  // namespace

Action add_behaviors(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  app.add_flag("--json", *json, "one JSON object: kinds and parameters");
  app.footer("What a mission task or a control/behaviors command may set, one table for every layer:\n"
             "the mission loader, the executor, the reactive layer, the validated read and `devre check`.");
  return [json] {
    if (*json) {
      nlohmann::ordered_json out;
      for (const auto& [key, p] : behaviors::params()) {
        out["parameters"][key] = {{"unit", p.unit}, {"range", p.range.describe()}, {"meaning", p.meaning}};
      }
      for (const auto& [kind, spec] : behaviors::kinds()) {
        nlohmann::ordered_json k;
        for (const auto& [key, def] : spec.params) {
          k["parameters"][key] = def ? (std::isnan(*def) ? nlohmann::ordered_json("optional") : nlohmann::ordered_json(*def))
                                     : nlohmann::ordered_json("required");
        }
        k["feeds"] = spec.feeds;
        k["needs_sonar"] = spec.needs_sonar;
        out["kinds"][kind] = k;
      }
      std::cout << out.dump(2) << '\n';
      return 0;
    }
    std::cout << "parameters (every kind's, and a mission task's of the same name):\n";
    for (const auto& [key, p] : behaviors::params()) {
      std::cout << "  " << std::left << std::setw(18) << key << std::setw(5) << p.unit << std::setw(20)
                << p.range.describe() << p.meaning << '\n';
    }
    std::cout << "\nkinds (besides these, every kind takes timeout_s and feeds depth_m, speed_mps):\n";
    for (const auto& [kind, spec] : behaviors::kinds()) {
      std::cout << "  " << kind << (spec.needs_sonar ? " (needs the sonar)" : "") << '\n';
      for (const auto& [key, def] : spec.params) std::cout << "    " << std::left << std::setw(18) << key << default_text(def) << '\n';
      if (!spec.feeds.empty()) {
        std::cout << "    feeds " << join(std::vector<std::string>(spec.feeds.begin(), spec.feeds.end())) << '\n';
      }
    }
    return 0;
  };
}

}  // namespace devre::cli
