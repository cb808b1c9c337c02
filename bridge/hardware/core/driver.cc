#include "hardware/driver.h"

#include <algorithm>

namespace devre::hardware {

const char* to_string(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kCompass: return "compass";
    case DeviceKind::kSpeed: return "speed";
    case DeviceKind::kDepth: return "depth";
    case DeviceKind::kBottle: return "bottle";
    case DeviceKind::kLeak: return "leak";
    case DeviceKind::kThrusters: return "thrusters";
  }
  return "?";
}

double timeout_for(const DriverConfig& config, double rate_hz) {
  if (config.timeout_s > 0.0) return config.timeout_s;
  return rate_hz > 0.0 ? std::max(0.5, 3.0 / rate_hz) : 0.5;
}

DriverConfig parse_driver(const ConfigNode& driver, DeviceKind kind) {
  if (!driver.is_map()) driver.fail("", "expected a map: {port: /dev/ttyUSB0, ...}");
  std::vector<std::string> keys{"port", "baud", "timeout_s", "reconnect_s"};
  if (kind == DeviceKind::kCompass) keys.push_back("sentence");
  const bool xdr = kind == DeviceKind::kDepth || kind == DeviceKind::kBottle || kind == DeviceKind::kLeak;
  if (xdr) keys.push_back("transducer");
  if (kind == DeviceKind::kThrusters) keys.push_back("watchdog_s");
  driver.allow_keys(keys);
  DriverConfig c;
  c.link.port = driver.string("port");
  if (c.link.port.empty()) driver.fail("port", "must not be empty");
  const long long default_baud = kind == DeviceKind::kThrusters ? 115200 : 4800;
  const long long baud = driver.integer_or("baud", default_baud, Range::positive());
  if (!valid_baud(static_cast<int>(baud))) {
    driver.fail("baud", std::to_string(baud) + " is not a serial rate (allowed: 4800, 9600, 19200, 38400, 57600, 115200, 230400)");
  }
  c.link.baud = static_cast<int>(baud);
  c.link.reconnect_s = driver.number_or("reconnect_s", 0.5, {0.01, 60.0, false});
  c.timeout_s = driver.number_or("timeout_s", 0.0, {0.01, 60.0, false});
  if (kind == DeviceKind::kCompass) c.sentence = driver.choice_or("sentence", "HDT", {"HDT", "HDG"});
  if (xdr) {
    c.transducer = driver.string_or("transducer", kind == DeviceKind::kDepth    ? "DEPTH"
                                                  : kind == DeviceKind::kBottle ? "BOTTLE"
                                                                                : "LEAK");
    if (c.transducer.empty() || c.transducer.find_first_of(",*$") != std::string::npos) {
      driver.fail("transducer", "must be a name without ',', '*' or '$'");
    }
  }
  if (kind == DeviceKind::kThrusters) c.watchdog_s = driver.number_or("watchdog_s", 0.3, {0.01, 10.0, false});
  return c;
}

DeviceLink::Decoder sensor_decoder(DeviceKind kind, const DriverConfig& config, std::function<void(double)> sink) {
  return [kind, sentence = config.sentence, transducer = config.transducer, sink = std::move(sink)](const Sentence& s) {
    Reading r;
    switch (kind) {
      case DeviceKind::kCompass: r = decode_heading_deg(s, sentence); break;
      case DeviceKind::kSpeed: r = decode_water_speed_mps(s); break;
      case DeviceKind::kDepth:
      case DeviceKind::kBottle: r = decode_pressure_bar(s, transducer); break;
      case DeviceKind::kLeak: r = decode_switch(s, transducer); break;
      case DeviceKind::kThrusters: return LineStatus::kDropped;
    }
    if (r.status == LineStatus::kGood) sink(r.value);
    return r.status;
  };
}

}  // namespace devre::hardware
