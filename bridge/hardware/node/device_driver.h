#pragma once
// A hardware driver inside a device's component (the paper's physical sensor and actuator
// objects): the DeviceLink to the device, what it decodes handed to the component's own thread,
// and the link's counts in the component's heartbeat (system/health `links`). The component
// publishes on exactly the topic and type of its virtual twin, marked SOURCE_REAL, while its
// source in force is `real`.
//
// Silence is a fault: while the driver is in use, a port that is not open, or no good sentence
// for the driver's timeout_s, puts the component in FAULT with the reason (logged once per
// change); data coming back clears it.

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/component.h"
#include "hardware/driver.h"
#include "hardware/link.h"

namespace devre {

// Reads `driver:` of a device section if there is one; `source: real` needs it. Throws
// ConfigError naming the key.
std::optional<hardware::DriverConfig> driver_section(const ComponentConfig& config, hardware::DeviceKind kind);

// Refuses real mode where it cannot work: in lockstep (hardware runs on the wall clock).
void require_real_time(Context& ctx, const std::string& what);

class LinkReporter {
 public:
  LinkReporter(std::string device, double timeout_s) : device_(std::move(device)), timeout_s_(timeout_s) {}
  // Puts the link's counts in the heartbeat; while `in_use`, faults on silence.
  void report(Context& ctx, const hardware::LinkCounts& counts, bool in_use);
  bool faulted() const { return faulted_; }

 private:
  std::string device_;
  double timeout_s_;
  bool faulted_ = false;
};

// A sensor's driver: each value decoded from the device (deg, m/s or bar), stamped with the
// scenario clock when its sentence arrived.
class SensorDriver {
 public:
  struct Sample {
    std::int64_t stamp_ns;
    double value;
  };
  // `rate_hz`: the device's sample rate (its silence timeout follows from it unless given).
  SensorDriver(std::string device, hardware::DeviceKind kind, const hardware::DriverConfig& config, double rate_hz,
               const Clock& clock, Wakeup& wakeup);
  void stop() { link_.stop(); }
  bool started() const { return started_; }
  void ensure_started() {
    if (!started_) link_.start();
    started_ = true;
  }
  // Every sample since the last call, oldest first.
  std::vector<Sample> take();
  void report(Context& ctx, bool in_use) { reporter_.report(ctx, link_.counts(), in_use); }
  hardware::LinkCounts counts() const { return link_.counts(); }

 private:
  static constexpr std::size_t kMaxQueued = 256;
  const Clock& clock_;
  Wakeup& wakeup_;
  std::mutex mutex_;
  std::vector<Sample> queue_;
  hardware::DeviceLink link_;
  LinkReporter reporter_;
  bool started_ = false;
};

// The thruster board's driver: command frames out, status frames (applied speeds, watchdog)
// back.
class ThrusterDriver {
 public:
  ThrusterDriver(std::string device, const hardware::DriverConfig& config);
  void ensure_started() {
    if (!started_) link_.start();
    started_ = true;
  }
  void stop() { link_.stop(); }
  bool started() const { return started_; }
  // Sends the set points [rad/s]; false if the port is not open.
  bool send(const std::vector<double>& omega_radps);
  void report(Context& ctx, bool in_use) { reporter_.report(ctx, link_.counts(), in_use); }
  // The board's last status: applied speeds and whether its watchdog holds the propellers.
  std::optional<hardware::ThrusterFrame> status() const;
  hardware::LinkCounts counts() const { return link_.counts(); }

 private:
  mutable std::mutex mutex_;
  std::optional<hardware::ThrusterFrame> status_;
  std::uint32_t seq_ = 0;
  hardware::DeviceLink link_;
  LinkReporter reporter_;
  bool started_ = false;
};

}  // namespace devre
