#include <atomic>
#include "devre/runtime/log.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/host.h"
#include "devre/runtime/install.h"
#include "devre/runtime/security.h"
#include "registry.h"

namespace devre::cli {

void BusOptions::add_to(CLI::App& sub) {
  sub.add_option("--domain", domain_id, "DDS domain id [0, 232] (default: $DEVRE_DOMAIN_ID, the scenario's, 0)")
      ->check(CLI::Range(0, 232));
  sub.add_option("--network", network, "participant profile: local (this machine) or lab (default: $DEVRE_NETWORK, the scenario's, local)")
      ->check(CLI::IsMember({"local", "lab"}));
  sub.add_option("--security", security,
                 "DDS-Security: enforce or off (default: enforce when a keystore is named, docs/SECURITY.md)")
      ->check(CLI::IsMember({"enforce", "off"}));
  sub.add_option("--keystore", keystore,
                 "the keystore (devre security init) (default: $DEVRE_SECURITY_KEYSTORE, the site's or the scenario's "
                 "security.keystore)");
  sub.add_option("--identity", identity, "the keystore identity to authenticate as (default: the command's own)");
}

std::string BusOptions::resolve_keystore(const Scenario* scenario, const std::string& site) const {
  if (security == "off") return "";
  if (!keystore.empty()) return keystore;
  if (const char* env = std::getenv("DEVRE_SECURITY_KEYSTORE"); env != nullptr && *env != '\0') return env;
  if (scenario == nullptr) return "";
  const Site* s = site.empty() ? nullptr : scenario->site(site);
  return s != nullptr && !s->keystore.empty() ? s->keystore.string() : scenario->keystore().string();
}

bool BusOptions::apply_security(const Scenario* scenario, const std::string& site, const std::string& tool_identity) const {
  security::Settings settings;
  if (security != "off") {
    settings.keystore = resolve_keystore(scenario, site);
    if (security == "enforce" && settings.keystore.empty()) {
      std::cerr << "devre: --security enforce: no keystore (give --keystore DIR, DEVRE_SECURITY_KEYSTORE or the "
                   "scenario's security: {keystore: DIR})\n";
      return false;
    }
    settings.identity = identity.empty() ? tool_identity : identity;
  }
  if (!settings.on() && !identity.empty()) {
    std::cerr << "devre: --identity " << identity << ": security is off (no keystore named)\n";
    return false;
  }
  try {
    security::configure(settings);
  } catch (const std::invalid_argument& e) {
    std::cerr << "devre: " << e.what() << '\n';
    return false;
  }
  if (settings.on()) {
    spdlog::info("security: enforced with keystore {}{}", settings.keystore,
                 settings.identity.empty() ? "" : " as " + settings.identity);
  }
  return true;
}

std::unique_ptr<ToolSession> BusOptions::tool_session(const std::string& name, const std::string& tool_identity,
                                                      eprosima::fastdds::dds::DomainParticipantListener* listener) const {
  if (!apply_security(nullptr, "", tool_identity)) return nullptr;
  return std::make_unique<ToolSession>(
      std::make_unique<Participant>(resolve_domain(nullptr), name, resolve_network(nullptr), nullptr, listener), name);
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

void ClockFlags::add_to(CLI::App& sub) {
  sub.add_option("--clock", clock, "realtime or lockstep (default: the scenario's clock.mode, realtime)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  sub.add_option("--speed", speed,
                 "lockstep pace: max (as fast as possible) or times real time, e.g. 10 (default: the scenario's "
                 "clock.speed, max)")
      ->check([](const std::string& v) -> std::string {
        if (v == "max") return "";
        try {
          std::size_t used = 0;
          const double x = std::stod(v, &used);
          if (used == v.size() && x > 0 && x <= 1e6) return "";
        } catch (const std::exception&) {
        }
        return "--speed '" + v + "' is not max or a number in (0, 1e6]";
      });
}

CLI::Validator scenario_file() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (install::find_scenario(v)) return "";
        return "no scenario file '" + v + "' here, nor a shipped one in " + (install::data_dir() / "scenarios").string();
      },
      "SCENARIO", "scenario file");
}

std::shared_ptr<Scenario> load_scenario(const std::string& path, const std::string& overrides_file) {
  try {
    const Overrides overrides = overrides_file.empty() ? Overrides{} : Overrides::load_file(overrides_file);
    // A bare name ("virtual_depth") that is no file here is a shipped scenario (share/devre).
    const auto found = install::find_scenario(path);
    return Scenario::load(found ? found->string() : path, builtin_registry(), overrides);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return nullptr;
  }
}

const TopicInfo* find_topic(const std::string& command, const std::string& name) {
  const TopicInfo* info = topics::find_named(name);
  if (info == nullptr) {
    std::vector<std::string> names;
    for (const auto& t : topics::all()) names.emplace_back(t.name);
    std::cerr << "devre " << command << ": unknown topic '" << name << "' (allowed: " << join(names)
              << "; in a fleet, a vehicle's own as VEHICLE/TOPIC but for the shared system/* and sim/clock)\n";
  }
  return info;
}

namespace {
std::atomic<bool> signalled{false};
}  // namespace

bool stop_signalled() { return signalled.load(); }

int run_instances(Scenario& scenario, const std::vector<std::string>& names, double duration_s,
                  const BusOptions& bus, const ClockFlags& clock_flags, const std::string& site) {
  ComponentHost::Instances instances;
  try {
    instances = instantiate(scenario, builtin_registry(), names);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
  if (!bus.apply_security(&scenario, site, "")) return 2;
  HostOptions options;
  try {
    options.domain_id = bus.resolve_domain(&scenario);
    options.network = bus.resolve_network(&scenario);
    options.links = LinkFilter::of(scenario);
  } catch (const std::invalid_argument& e) {
    std::cerr << "devre: " << e.what() << '\n';
    return 2;
  }
  const std::string mode = clock_flags.clock.empty() ? scenario.clock_mode() : clock_flags.clock;
  const bool lockstep = mode == "lockstep";
  // Hardware runs on the wall clock: a real device cannot wait for ticks.
  for (const auto& [config, component] : instances) {
    if (!lockstep || config->source != SourceMode::kReal) continue;
    const std::string why = "source real (a hardware driver) runs on the wall clock, not in lockstep: run with --clock realtime";
    try {
      if (config->section.has("source")) config->section.fail("source", why);
      scenario.root().fail("mode", why + " (or give " + config->name + " another source)");
    } catch (const ConfigError& e) {
      std::cerr << e.what() << '\n';
      return 2;
    }
  }
  if (lockstep) {
    ClockOptions& c = options.clock;
    c.mode = ClockOptions::Mode::kLockstep;
    c.speed = clock_flags.speed.empty() ? scenario.clock_speed() : clock_flags.speed == "max" ? 0.0 : std::stod(clock_flags.speed);
    c.timeout_s = scenario.clock_timeout_s();
    c.site = site;
    // A site started by `devre node` runs until the master stops it; the master stops after the
    // scenario's duration_s unless told otherwise.
    c.duration_s = duration_s > 0 ? duration_s : (names.empty() ? 0.0 : scenario.duration_s());
    for (const auto& i : scenario.instances()) c.expected.push_back(i.name);
    // The master is the site that hosts the time source: the dynamics engine, else a clock
    // component; a process that hosts every instance is its own master.
    std::string source;
    for (const char* kind : {"dynamics", "clock"}) {
      for (const auto& i : scenario.instances()) {
        if (source.empty() && i.kind == kind) source = i.name;
      }
    }
    c.master = names.empty() || (!source.empty() && std::find(names.begin(), names.end(), source) != names.end());
  }
  ComponentHost host(std::move(instances), options);
  spdlog::info("scenario {}: starting {} components on domain {}{}", scenario.name(), host.size(), options.domain_id,
               lockstep ? (options.clock.master ? " (lockstep master)" : " (lockstep, following the master)") : "");
  host.start();
  if (host.failed()) spdlog::error("a component failed to start; stopping");
  using clock = std::chrono::steady_clock;
  const auto wall_start = clock::now();
  const auto deadline = !lockstep && duration_s > 0 ? wall_start + std::chrono::duration_cast<clock::duration>(
                                                                       std::chrono::duration<double>(duration_s))
                                                    : clock::time_point::max();
  if (duration_s > 0) spdlog::info("running for {} s of scenario time (Ctrl-C stops earlier)", duration_s);
  else spdlog::info("running until Ctrl-C");
  auto next_progress = wall_start + std::chrono::seconds(5);
  while (!host.failed() && !host.finished()) {
    if (const int sig = StopSignal::wait_for(std::chrono::milliseconds(lockstep ? 20 : 100)); sig != 0) {
      spdlog::info("signal {}: stopping", sig);
      signalled.store(true);
      break;
    }
    const auto now = clock::now();
    if (now >= deadline) {
      spdlog::info("duration reached: stopping");
      break;
    }
    if (lockstep && now >= next_progress) {
      const double t = ns_to_s(host.scenario_ns());
      const double w = std::chrono::duration<double>(now - wall_start).count();
      spdlog::info("lockstep: t = {:.1f} s{} ({:.0f}x real time)", t,
                   duration_s > 0 ? fmt::format(" of {:.0f} s", duration_s) : std::string(), t / w);
      next_progress = now + std::chrono::seconds(5);
    }
  }
  host.request_stop();
  if (host.hung()) {
    // A step that never returns cannot be joined: say why and leave.
    std::cerr << "devre: " << host.reason() << '\n';
    std::cerr.flush();
    std::_Exit(1);
  }
  host.join();
  if (lockstep) {
    const double w = std::chrono::duration<double>(clock::now() - wall_start).count();
    const double t = ns_to_s(host.scenario_ns());
    if (host.tick_wall_s() > 0) {
      spdlog::info("lockstep: {:.2f} s of scenario time in {} ticks: {:.3f} s of wall time for the ticks ({:.0f}x real "
                   "time), {:.2f} s with start-up and shutdown",
                   t, host.ticks(), host.tick_wall_s(), t / host.tick_wall_s(), w);
    } else {
      spdlog::info("lockstep: {:.2f} s of scenario time in {} ticks, {:.2f} s of wall time", t, host.ticks(), w);
    }
    if (host.rounds() > 0) {
      spdlog::info("lockstep: {} rounds of data-triggered steps within the ticks (step: data)", host.rounds());
    }
    if (host.failed() && !host.reason().empty()) std::cerr << "devre: " << host.reason() << '\n';
    auto prof = host.profile();
    std::sort(prof.begin(), prof.end(), [](const auto& a, const auto& b) { return a.wall_s > b.wall_s; });
    double total = 0;
    for (const auto& p : prof) total += p.wall_s;
    spdlog::info("lockstep: steps took {:.3f} s of the {:.2f} s; the rest is the clock, the ticks and start-up", total, w);
    for (const auto& p : prof) {
      if (p.steps == 0) continue;
      spdlog::info("  {:<12} {:>7} steps {:>8.3f} s {:>7.1f} us/step", p.name, p.steps, p.wall_s, 1e6 * p.wall_s / p.steps);
    }
  }
  return host.failed() ? 1 : 0;
}

}  // namespace devre::cli
