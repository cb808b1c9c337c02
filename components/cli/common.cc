#include <spdlog/spdlog.h>

#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "devre/runtime/host.h"
#include "registry.h"

namespace devre::cli {

void BusOptions::add_to(CLI::App& sub) {
  sub.add_option("--domain", domain_id, "DDS domain id [0, 232] (default: $DEVRE_DOMAIN_ID, the scenario's, 0)")
      ->check(CLI::Range(0, 232));
  sub.add_option("--network", network, "participant profile: local (this machine) or lab (default: $DEVRE_NETWORK, the scenario's, local)")
      ->check(CLI::IsMember({"local", "lab"}));
}

int BusOptions::resolve_domain(const Scenario* scenario) const {
  if (domain_id >= 0) return domain_id;
  if (const char* env = std::getenv("DEVRE_DOMAIN_ID"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) {
      throw std::invalid_argument("DEVRE_DOMAIN_ID='" + std::string(env) + "' is not a domain id (allowed: 0-232)");
    }
    return static_cast<int>(v);
  }
  return scenario != nullptr ? scenario->domain_id() : 0;
}

Network BusOptions::resolve_network(const Scenario* scenario) const {
  if (!network.empty()) return parse_network(network);
  if (const char* env = std::getenv("DEVRE_NETWORK"); env != nullptr && *env != '\0') return parse_network(env);
  return scenario != nullptr ? scenario->network() : Network::kLocal;
}

std::shared_ptr<Scenario> load_scenario(const std::string& path) {
  try {
    return Scenario::load(path, builtin_registry());
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return nullptr;
  }
}

int run_instances(Scenario& scenario, const std::vector<std::string>& names, double duration_s,
                  const BusOptions& bus) {
  ComponentHost::Instances instances;
  try {
    instances = instantiate(scenario, builtin_registry(), names);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
  HostOptions options;
  try {
    options.domain_id = bus.resolve_domain(&scenario);
    options.network = bus.resolve_network(&scenario);
  } catch (const std::invalid_argument& e) {
    std::cerr << "devre: " << e.what() << '\n';
    return 2;
  }
  ComponentHost host(std::move(instances), options);
  spdlog::info("scenario {}: starting {} components on domain {}", scenario.name(), host.size(), options.domain_id);
  host.start();
  if (host.failed()) spdlog::error("a component failed to start; stopping");
  using clock = std::chrono::steady_clock;
  const auto deadline = duration_s > 0 ? clock::now() + std::chrono::duration_cast<clock::duration>(
                                                            std::chrono::duration<double>(duration_s))
                                       : clock::time_point::max();
  if (duration_s > 0) spdlog::info("running for {} s (Ctrl-C stops earlier)", duration_s);
  else spdlog::info("running until Ctrl-C");
  while (!host.failed()) {
    if (const int sig = StopSignal::wait_for(std::chrono::milliseconds(100)); sig != 0) {
      spdlog::info("signal {}: stopping", sig);
      break;
    }
    if (clock::now() >= deadline) {
      spdlog::info("duration reached: stopping");
      break;
    }
  }
  host.request_stop();
  host.join();
  return host.failed() ? 1 : 0;
}

}  // namespace devre::cli
