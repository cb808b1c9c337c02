// devre emulate: the vehicle emulator (bridge/hardware) as a command, a stand-in for GARBI's
// electronics so that a scenario's real mode runs on a desk.
#include "devre/runtime/log.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/runtime/host.h"
#include "hardware/emulator.h"
#include "emulator_setup.h"

namespace devre::cli {
namespace {

struct Unplug {
  std::string device;
  double at_s = 0.0, for_s = 0.0;
};

// "compass1@10:3" -> compass1 unplugged at 10 s for 3 s.
std::optional<Unplug> parse_unplug(const std::string& text) {
  const auto at = text.find('@');
  const auto colon = text.find(':', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || colon == std::string::npos || at == 0) return std::nullopt;
  try {
    Unplug u{text.substr(0, at), std::stod(text.substr(at + 1, colon - at - 1)), std::stod(text.substr(colon + 1))};
    if (!(u.at_s >= 0) || !(u.for_s > 0)) return std::nullopt;
    return u;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

Action add_emulate(CLI::App& app) {
  struct Options {
    std::string scenario;
    double duration_s = 0.0;
    bool truth = true;
    std::vector<std::string> unplug;
    std::vector<double> initial_position;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("scenario", o->scenario, "scenario whose devices with a driver: section are emulated")
      ->required()
      ->check(scenario_file());
  app.add_option("--duration", o->duration_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->capture_default_str();
  app.add_flag("!--no-truth", o->truth,
               "do not publish the emulated vehicle's truth on sim/state (it feeds a sensor swapped to virtual)");
  app.add_option("--unplug", o->unplug, "pull DEVICE's cable at T s for D s (DEVICE@T:D, repeatable)");
  app.add_option("--initial-position", o->initial_position,
                 "where the vehicle is put in the water, x y z in {E} [m] (default: the dynamics section's, or the "
                 "origin); navigation does not know it")
      ->expected(3)
      ->delimiter(',');
  o->bus.add_to(app);
  app.footer(
      "Runs the vehicle file's dynamic model in real time behind the drivers' protocols: each sensor\n"
      "with a driver: section gets a pseudo-terminal at its port path (or datagrams on its udp://\n"
      "port) carrying NMEA sentences with the Table 1 noise, the thrusters' board reads command\n"
      "frames and stops the propellers when they stop (watchdog_s). Start it before `devre run`\n"
      "of the same scenario; docs/HARDWARE.md has the protocols.");
  return [o]() -> int {
    auto scenario = load_scenario(o->scenario);
    if (!scenario) return 2;
    std::vector<Unplug> unplugs;
    for (const auto& u : o->unplug) {
      const auto p = parse_unplug(u);
      if (!p) {
        std::cerr << "devre emulate: --unplug " << u << ": expected DEVICE@T:D (seconds, D > 0)\n";
        return 2;
      }
      unplugs.push_back(*p);
    }
    const bool any = std::any_of(scenario->instances().begin(), scenario->instances().end(),
                                 [](const ComponentConfig& i) { return i.section.has("driver"); });
    if (!any) {
      std::cerr << "devre emulate: " << o->scenario << ": no sensor or actuator has a driver: section\n";
      return 2;
    }
    std::unique_ptr<hardware::Emulator> emulator;
    try {
      auto options = emulator_options(*scenario);
      if (o->initial_position.size() == 3) {
        options.initial_eta.head<3>() << o->initial_position[0], o->initial_position[1], o->initial_position[2];
      }
      emulator = std::make_unique<hardware::Emulator>(std::move(options));
    } catch (const ConfigError& e) {
      std::cerr << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "devre emulate: " << e.what() << '\n';
      return 1;
    }
    const auto names = emulator->devices();
    for (const auto& u : unplugs) {
      try {
        (void)emulator->endpoint(u.device);
      } catch (const std::invalid_argument& e) {
        std::cerr << "devre emulate: --unplug: " << e.what() << '\n';
        return 2;
      }
    }
    for (const auto& n : names) std::cerr << "emulator: " << n << " on " << emulator->endpoint(n) << '\n';

    std::unique_ptr<Participant> bus;
    Writer<sim::State> truth;
    if (o->truth) {
      if (!o->bus.apply_security(scenario.get(), "", security::kPlayer)) return 2;
      bus = std::make_unique<Participant>(o->bus.resolve_domain(scenario.get()), "devre-emulate",
                                          o->bus.resolve_network(scenario.get()));
      truth = bus->writer(topics::kSimState, {common::SOURCE_REAL, "emulator"});
    }
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto last = start;
    const auto period = std::chrono::duration<double>(0.01);  // 100 Hz: sentences leave within 10 ms
    auto next = start;
    double next_truth_s = 0.0, next_status_s = 5.0;
    std::vector<bool> unplugged(unplugs.size(), false), replugged(unplugs.size(), false);
    while (true) {
      if (StopSignal::wait_for(std::chrono::milliseconds(0)) != 0) break;
      next += std::chrono::duration_cast<clock::duration>(period);
      std::this_thread::sleep_until(next);
      const auto now = clock::now();
      emulator->advance(std::min(0.25, std::chrono::duration<double>(now - last).count()));
      last = now;
      const double t = emulator->time_s();
      for (std::size_t k = 0; k < unplugs.size(); ++k) {
        if (!unplugged[k] && t >= unplugs[k].at_s) {
          emulator->unplug(unplugs[k].device);
          unplugged[k] = true;
          std::cerr << "emulator: " << unplugs[k].device << " unplugged at " << t << " s\n";
        }
        if (unplugged[k] && !replugged[k] && t >= unplugs[k].at_s + unplugs[k].for_s) {
          emulator->replug(unplugs[k].device);
          replugged[k] = true;
          std::cerr << "emulator: " << unplugs[k].device << " plugged in again at " << t << " s on "
                    << emulator->endpoint(unplugs[k].device) << '\n';
        }
      }
      if (truth && t >= next_truth_s) {
        const auto& st = emulator->truth();
        sim::State s;
        s.position_E_m().x(st.eta(0));
        s.position_E_m().y(st.eta(1));
        s.position_E_m().z(st.eta(2));
        s.orientation().roll_rad(st.eta(3));
        s.orientation().pitch_rad(st.eta(4));
        s.orientation().yaw_rad(st.eta(5));
        s.linear_velocity_G_mps().x(st.nu(0));
        s.linear_velocity_G_mps().y(st.nu(1));
        s.linear_velocity_G_mps().z(st.nu(2));
        s.angular_velocity_G_radps().x(st.nu(3));
        s.angular_velocity_G_radps().y(st.nu(4));
        s.angular_velocity_G_radps().z(st.nu(5));
        s.linear_accel_G_mps2().x(st.nu_dot(0));
        s.linear_accel_G_mps2().y(st.nu_dot(1));
        s.linear_accel_G_mps2().z(st.nu_dot(2));
        s.step(st.step);
        truth.write(s);
        next_truth_s += 0.02;  // 50 Hz, as the dynamics engine
      }
      if (t >= next_status_s) {
        const auto& st = emulator->stats();
        std::cerr << "emulator: t " << static_cast<int>(t) << " s, depth " << std::round(emulator->truth().eta(2) * 100) / 100
                  << " m, frames " << st.frames_good << " good " << st.frames_bad << " bad, sentences " << st.sentences_out
                  << " out " << st.sentences_dropped << " dropped" << (st.watchdog_stopped ? ", watchdog holds the propellers" : "")
                  << '\n';
        next_status_s += 5.0;
      }
      if (o->duration_s > 0 && t >= o->duration_s) break;
      if (now - next > std::chrono::seconds(1)) next = now;  // a stall: do not race to catch up
    }
    const auto& st = emulator->stats();
    std::cerr << "emulator: stopped after " << emulator->time_s() << " s; watchdog stopped the propellers "
              << st.watchdog_trips << " times\n";
    return 0;
  };
}

}  // namespace devre::cli
