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
    if (!o->bus.apply_security(nullptr, "", security::kOperator)) return 2;
    Participant p(o->bus.resolve_domain(nullptr), "devre-source", o->bus.resolve_network(nullptr));
    Wakeup wakeup;
    auto reader = p.reader(topics::kSources, 16, &wakeup);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(o->wait_s * 1000));
    std::optional<system::SourceSelection> current;
    while (std::chrono::steady_clock::now() < deadline) {
      wakeup.wait_until(std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
      for (auto& s : reader.take()) {
        if (!current || s.header().stamp_ns() > current->header().stamp_ns()) current = s;
      }
      // Latched samples of every writer arrive together; give the others a moment after the first.
      if (current) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        for (auto& s : reader.take()) {
          if (s.header().stamp_ns() > current->header().stamp_ns()) current = s;
        }
        break;
      }
    }
    if (!current) {
      std::cerr << "devre source: no selection on " << topics::kSources.info.name << " within " << o->wait_s
                << " s (is a scenario with sensors running on domain " << p.domain_id() << "?)\n";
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
    auto writer = p.writer(topics::kSources, {common::SOURCE_REAL, "devre-source"});
    // Wait for the readers the selection must reach (the keeper at least) before writing.
    const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (writer.matched() == 0 && std::chrono::steady_clock::now() < match_deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    writer.write(*current);
    writer.dds()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
    std::cout << o->device << " -> " << o->mode << '\n';
    return 0;
  };
}

}  // namespace devre::cli
