#include "device_driver.h"

#include "devre/runtime/log.h"

#include <stdexcept>

namespace devre {

std::optional<hardware::DriverConfig> driver_section(const ComponentConfig& config, hardware::DeviceKind kind) {
  const ConfigNode& s = config.section;
  if (config.source == SourceMode::kReal && !s.has("driver")) {
    s.fail("source", "source real needs a driver for the physical " + config.kind +
                         " (add driver: {port: /dev/ttyUSB0}, docs/HARDWARE.md)");
  }
  if (!s.has("driver")) return std::nullopt;
  return hardware::parse_driver(s.child("driver"), kind);
}

void require_real_time(Context& ctx, const std::string& what) {
  if (ctx.lockstep()) {
    throw std::runtime_error(what + " drives real hardware, which runs on the wall clock: run with --clock realtime");
  }
}

void LinkReporter::report(Context& ctx, const hardware::LinkCounts& c, bool in_use) {
  system::DeviceLink l;
  l.port(c.port);
  l.connected(c.connected);
  l.good(c.good);
  l.bad_checksum(c.bad_checksum);
  l.malformed(c.malformed);
  l.dropped(c.dropped);
  l.disconnects(c.disconnects);
  l.silent_s(c.silent_s);
  l.last_error(c.last_error);
  ctx.health().set_link(l);
  std::string why;
  // Not open is a fault once an attempt has failed (the first one is under way at start).
  if (in_use && !c.connected && !c.last_error.empty()) why = device_ + ": port not open (" + c.last_error + ")";
  else if (in_use && c.silent_s > timeout_s_) {
    why = device_ + ": no data from " + c.port + " for " + std::to_string(static_cast<int>(c.silent_s * 1000)) + " ms";
  }
  const bool fault = !why.empty();
  if (fault != faulted_) {
    if (fault) spdlog::warn("{}", why);
    else spdlog::info("{}: data from {} again", device_, c.port);
    ctx.health().set_fault(fault, why);
    faulted_ = fault;
  } else if (fault) {
    ctx.health().set_fault(true, why);  // the reason's figures move on
  }
}

SensorDriver::SensorDriver(std::string device, hardware::DeviceKind kind, const hardware::DriverConfig& config,
                           double rate_hz, const Clock& clock, Wakeup& wakeup)
    : clock_(clock),
      wakeup_(wakeup),
      link_(config.link,
            hardware::sensor_decoder(kind, config,
                                     [this](double v) {
                                       {
                                         std::lock_guard<std::mutex> lock(mutex_);
                                         if (queue_.size() >= kMaxQueued) queue_.erase(queue_.begin());
                                         queue_.push_back({clock_.now_ns(), v});
                                       }
                                       wakeup_.notify();
                                     })),
      reporter_(std::move(device), hardware::timeout_for(config, rate_hz)) {}

std::vector<SensorDriver::Sample> SensorDriver::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Sample> out;
  out.swap(queue_);
  return out;
}

ThrusterDriver::ThrusterDriver(std::string device, const hardware::DriverConfig& config)
    : link_(config.link,
            [this](const hardware::Sentence& s) {
              auto r = hardware::decode_thruster_status(s);
              if (r.status == hardware::LineStatus::kGood) {
                std::lock_guard<std::mutex> lock(mutex_);
                status_ = std::move(r.frame);
              }
              return r.status;
            }),
      reporter_(std::move(device), hardware::timeout_for(config, 0.0)) {}

bool ThrusterDriver::send(const std::vector<double>& omega_radps) {
  hardware::ThrusterFrame f;
  f.seq = seq_++ % 65536;
  f.omega_radps = omega_radps;
  return link_.send(hardware::make_thruster_command(f));
}

std::optional<hardware::ThrusterFrame> ThrusterDriver::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

}  // namespace devre
