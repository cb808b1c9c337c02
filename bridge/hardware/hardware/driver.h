#pragma once
// The `driver:` section of a sensor or of the thrusters in a scenario, and the decoder of each
// device kind (no DDS). The section says where the physical device is and how it speaks:
//
//   driver:
//     port: /dev/ttyUSB0        serial port (or udp://0.0.0.0:10110, udp://HOST:PORT)
//     baud: 4800                4800 (NMEA 0183) .. 230400; thrusters default 115200
//     sentence: HDT             compass only: HDT (true heading) or HDG (magnetic + deviation +
//                               variation)
//     transducer: DEPTH         depth, bottle, leak: the XDR transducer name (default DEPTH, BOTTLE, LEAK)
//     timeout_s: 1.0            silence longer than this is a fault [s] (default: three sample
//                               periods of the device, at least 0.5 s; thrusters 0.5 s)
//     reconnect_s: 0.5          between attempts to open a port that is not there [s]
//     watchdog_s: 0.3           thrusters only: the device's own stop-on-silence deadline,
//                               written down for the emulator and the documentation [s]

#include <functional>
#include <string>

#include "devre/runtime/config.h"
#include "hardware/link.h"

namespace devre::hardware {

enum class DeviceKind { kCompass, kSpeed, kDepth, kBottle, kLeak, kThrusters };
const char* to_string(DeviceKind kind);

struct DriverConfig {
  LinkOptions link;
  std::string sentence;    // compass
  std::string transducer;  // depth, bottle
  double timeout_s = 0.0;   // 0: not given (timeout_for() decides)
  double watchdog_s = 0.3;  // thrusters
};

// The silence after which a device of `rate_hz` samples per second is at fault [s].
double timeout_for(const DriverConfig& config, double rate_hz);

// Reads and checks `driver` (the section's `driver:` node). Throws ConfigError naming the key.
DriverConfig parse_driver(const ConfigNode& driver, DeviceKind kind);

// The decoder of a sensor: turns a sentence into its value (deg, m/s or bar) and hands it to
// `sink`. Thrusters have no value decoder (their link carries status frames: decode_status).
DeviceLink::Decoder sensor_decoder(DeviceKind kind, const DriverConfig& config, std::function<void(double)> sink);

}  // namespace devre::hardware
