// devre console: the operator console (the web bridge) on its own, outside a scenario's
// processes: the surface computer of a lab, or a second window on a desk.

#include "devre/runtime/log.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.h"
#include "registry.h"
#include "console_component.h"
#include "devre/runtime/host.h"

namespace devre::cli {

Action add_console(CLI::App& app) {
  struct Options {
    BusOptions bus;
    int port = 8765;
    std::string listen = "127.0.0.1";
    std::string token;
    std::string www;
    std::string scenario;
    std::string tls_cert, tls_key;
    double duration_s = 0;
  };
  auto o = std::make_shared<Options>();
  o->bus.add_to(app);
  app.add_option("--port", o->port, "TCP port of the page and the WebSocket (0: any free one, logged)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--listen", o->listen, "address to listen on; other than loopback, publishing needs a token")
      ->capture_default_str();
  app.add_option("--token", o->token, "the token clients need to publish (default $DEVRE_CONSOLE_TOKEN; made up and "
                                      "logged when listening beyond this machine without one)");
  app.add_option("--www", o->www, "serve the page from this directory (default: share/devre/console beside bin/devre)");
  app.add_option("--scenario", o->scenario,
                 "the scenario being run elsewhere: the page then draws its world and lists its instances");
  app.add_option("--tls-cert", o->tls_cert, "serve https and wss with this certificate chain (PEM); needs --tls-key")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", o->tls_key, "the certificate's private key (PEM)")->check(CLI::ExistingFile);
  app.add_option("--duration", o->duration_s, "stop after this many seconds (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  app.footer(
      "Open http://127.0.0.1:8765/ in a browser while a scenario runs (same domain). Foxglove Studio and Lichtblick\n"
      "connect to ws://127.0.0.1:8765 (Foxglove WebSocket).");
  return [o]() -> int {
    std::shared_ptr<Scenario> scenario;
    if (!o->scenario.empty()) {
      scenario = load_scenario(o->scenario);
      if (!scenario) return 2;
    }
    if (!o->bus.apply_security(scenario.get(), "", "")) return 2;
    nlohmann::json section = {{"port", o->port}, {"listen", o->listen}};
    if (!o->token.empty()) section["token"] = o->token;
    if (!o->www.empty()) section["www"] = o->www;
    if (o->tls_cert.empty() != o->tls_key.empty()) {
      std::cerr << "devre console: --tls-cert and --tls-key go together\n";
      return 2;
    }
    if (!o->tls_cert.empty()) {
      section["tls_cert"] = std::filesystem::absolute(o->tls_cert).string();
      section["tls_key"] = std::filesystem::absolute(o->tls_key).string();
    }
    ComponentConfig config;
    config.name = "console";
    config.kind = "console";
    config.role = Role::kControl;
    config.scenario = scenario.get();
    ComponentHost::Instances instances;
    try {
      config.section = ConfigNode::load_string(section.dump(), "(devre console options)");
      auto component = std::make_unique<ConsoleComponent>();
      component->declare_ports(builtin_registry().find("console")->ports);
      component->configure(config);
      instances.emplace_back(&config, std::move(component));
    } catch (const ConfigError& e) {
      std::cerr << "devre console: " << e.what() << '\n';
      return 2;
    }
    HostOptions options;
    try {
      options.domain_id = o->bus.resolve_domain(scenario.get());
      options.network = o->bus.resolve_network(scenario.get());
    } catch (const std::invalid_argument& e) {
      std::cerr << "devre console: " << e.what() << '\n';
      return 2;
    }
    ComponentHost host(std::move(instances), options);
    host.start();
    if (host.failed()) {
      const std::string why = host.reason();
      std::cerr << "devre console: " << (why.empty() ? "the bridge did not start (the error above says why)" : why) << '\n';
      host.request_stop();
      host.join();
      return 1;
    }
    const auto end = o->duration_s > 0 ? std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                               std::chrono::duration<double>(o->duration_s))
                                       : std::chrono::steady_clock::time_point::max();
    while (std::chrono::steady_clock::now() < end) {
      if (StopSignal::wait_for(std::chrono::milliseconds(100)) != 0) break;
    }
    host.request_stop();
    host.join();
    return 0;
  };
}

}  // namespace devre::cli
