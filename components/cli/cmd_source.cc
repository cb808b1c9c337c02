#include <iostream>
#include <thread>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/runtime/sources.h"

namespace devre::cli {

Action add_source(CLI::App& app) {
  struct Options {
    std::string device;
    std::string mode;
    double wait_s = 3.0;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("device", o->device, "sensor or actuator instance, e.g. compass1")->required();
  app.add_option("mode", o->mode, "real, virtual or off")->required()->check(CLI::IsMember({"real", "virtual", "off"}));
  app.add_option("--wait", o->wait_s, "how long to wait for the selection in force [s]")->capture_default_str();
  o->bus.add_to(app);
  app.footer("Reads the selection in force on system/sources, changes one device, and publishes the new\n"
             "selection; every publisher of that device obeys it within one sample period.");
  return [o] {
    const auto tool = o->bus.tool_session("devre-source", security::kOperator);
    if (!tool) return 2;
    auto reader = tool->reader(topics::kSources, 16);
    std::optional<system::SourceSelection> current;
    const auto drain = [&] {
      for (auto& s : reader.take()) {
        if (!current || s.header().stamp_ns() > current->header().stamp_ns()) current = std::move(s);
      }
    };
    if (tool->wait_for(o->wait_s, [&] {
          drain();
          return current.has_value();
        })) {
      // Latched samples of every writer arrive together; give the others a moment after the first.
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      drain();
    }
    if (!current) {
      std::cerr << "devre source: no selection on " << topics::kSources.info.name << " within " << o->wait_s
                << " s (is a scenario with sensors running on domain " << tool->domain_id() << "?)\n";
      return 1;
    }
    bool found = false;
    std::vector<std::string> names;
    for (auto& e : current->entries()) {
      names.push_back(e.device_id());
      if (e.device_id() == o->device) {
        e.mode(to_idl(*parse_source_mode(o->mode)));
        found = true;
      }
    }
    if (!found) {
      std::cerr << "devre source: unknown device '" << o->device << "' (allowed: " << join(names) << ")\n";
      return 2;
    }
    current->mode("custom");
    auto writer = tool->writer(topics::kSources);
    // The readers the selection must reach (the keeper at least) before writing.
    if (!publish_matched(writer, *current)) {
      std::cerr << "devre source: nothing reads " << topics::kSources.info.name << " on domain " << tool->domain_id() << '\n';
      return 1;
    }
    std::cout << o->device << " -> " << o->mode << '\n';
    return 0;
  };
}

}  // namespace devre::cli
