#pragma once
// The vehicle emulator: a stand-in for GARBI's electronics in the lake, so that real mode runs end
// to end on a desk. It runs the dynamic model (the dynamics core) behind the drivers' own
// protocols, one pseudo-terminal (or UDP port) per device: NMEA sentences from each sensor at its
// rate with its own noise (Table 1 by default), thruster command frames in and status frames out
// (one per good command, and ten a second without commands, saying whether the watchdog holds),
// and the thrusters' own watchdog (no good frame within watchdog_s: propellers to zero). No DDS:
// `devre emulate` hosts it and may publish its truth.
//
//   device     speaks                          noise (unit)
//   compass    $HEHDT or $HCHDG                heading error (deg)
//   speed      $VWVHW (knots and km/h)         speed error (m/s), dead zone
//   depth      $YXXDR,P,<bar>,B,<transducer>   depth error before conversion (m)
//   bottle     $YXXDR,P,<bar>,B,<transducer>   pressure error (bar)
//   thrusters  $PDVRTC in, $PDVRTS out         -
//
// A pseudo-terminal's slave end is reached through a symlink at the driver's `port` path; a
// `udp://0.0.0.0:P` sensor port gets datagrams sent to 127.0.0.1:P; a `udp://HOST:P` thruster
// port is a socket bound to P that answers whoever sent the last command.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dynamics/vehicle_model.h"
#include "hardware/driver.h"
#include "hardware/link.h"
#include "sensors/sensor_models.h"

namespace devre::hardware {

struct EmulatedSensor {
  std::string name;
  DeviceKind kind = DeviceKind::kCompass;
  DriverConfig driver;
  double rate_hz = 10.0;
  double error_mean = 0.0, error_sigma = 0.0;  // in the device's error unit (table above)
  double dead_zone_mps = 0.05;                 // speed
};

struct EmulatorOptions {
  dynamics::VehicleParams vehicle;
  sensors_core::Hydrostatics water;
  double hull_volume_m3 = 0.0, bottle_volume_m3 = 1.0, initial_bottle_bar = 200.0;
  std::vector<EmulatedSensor> sensors;
  std::optional<DriverConfig> thrusters;  // the thruster board, if the scenario has one
  std::uint64_t seed = 1;
  dynamics::Vector6d initial_eta = dynamics::Vector6d::Zero();
};

class Emulator {
 public:
  // Opens every device's pseudo-terminal or socket. Throws std::system_error.
  explicit Emulator(EmulatorOptions options);
  ~Emulator();

  // Advances the emulated world by dt_s [s] (in steps of the vehicle file's dt_s): reads the
  // thruster frames, answers them, runs the watchdog, integrates, writes the sentences due.
  void advance(double dt_s);

  double time_s() const { return time_s_; }
  const dynamics::DynamicsState& truth() const { return state_; }
  // The propeller speeds of the last step [rad/s], in the vehicle file's order.
  std::vector<double> applied_radps() const;

  // The cable of `device` pulled (its pseudo-terminal closed, the symlink gone) and put back (a
  // new pseudo-terminal at the same path). Throws std::invalid_argument for an unknown device.
  void unplug(const std::string& device);
  void replug(const std::string& device);
  std::vector<std::string> devices() const;
  // Where `device` is: "PATH -> /dev/pts/N", "udp://..." or "unplugged".
  std::string endpoint(const std::string& device);

  struct Stats {
    std::uint64_t sentences_out = 0;      // written whole
    std::uint64_t sentences_dropped = 0;  // nobody reading (the port's buffer full) or unplugged
    std::uint64_t frames_good = 0, frames_bad = 0;
    std::uint64_t watchdog_trips = 0;
    bool watchdog_stopped = true;  // propellers held at zero (no command yet, or silence)
  };
  const Stats& stats() const { return stats_; }

 private:
  struct Port;
  struct Sensor;
  void sample(Sensor& s);
  void serve_thrusters();
  void send_board_status();
  Port* port_of(const std::string& device);

  EmulatorOptions options_;
  dynamics::VehicleModel model_;
  dynamics::DynamicsState state_;
  std::vector<double> target_radps_;  // the last good command, zero while the watchdog holds
  sensors_core::BottleModel bottle_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
  std::unique_ptr<Port> thruster_port_;
  LineFramer thruster_framer_;
  double time_s_ = 0.0;
  double last_frame_s_ = -1e9;
  double last_status_s_ = -1e9;
  double pending_s_ = 0.0;
  Stats stats_;
};

}  // namespace devre::hardware
