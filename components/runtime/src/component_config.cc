#include "devre/runtime/component_config.h"

#include <stdexcept>

namespace devre {

const char* to_string(SourceMode mode) {
  switch (mode) {
    case SourceMode::kOff: return "off";
    case SourceMode::kReal: return "real";
    case SourceMode::kVirtual: return "virtual";
    case SourceMode::kReplay: return "replay";
  }
  return "?";
}

const char* to_string(Role role) {
  switch (role) {
    case Role::kControl: return "control";
    case Role::kModel: return "model";
    case Role::kSensor: return "sensor";
    case Role::kActuator: return "actuator";
  }
  return "?";
}

Network parse_network(const std::string& name) {
  if (name == "local") return Network::kLocal;
  if (name == "lab") return Network::kLab;
  throw std::invalid_argument("unknown network '" + name + "' (allowed: local, lab)");
}

}  // namespace devre
