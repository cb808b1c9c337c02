#include "comms/position_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace devre::comms_core {

std::vector<std::uint8_t> encode(const PositionReport& r) {
  char line[64];
  const int n = std::snprintf(line, sizeof line, "POS %.2f %.2f %.2f", r.x_m, r.y_m, r.depth_m);
  return {line, line + std::max(0, std::min(n, static_cast<int>(sizeof line) - 1))};
}

std::optional<PositionReport> decode_position(const std::vector<std::uint8_t>& payload) {
  const std::string text(payload.begin(), payload.end());
  if (text.rfind("POS ", 0) != 0) return std::nullopt;
  PositionReport r;
  double* fields[] = {&r.x_m, &r.y_m, &r.depth_m};
  const char* p = text.c_str() + 4;
  for (double* f : fields) {
    char* end = nullptr;
    *f = std::strtod(p, &end);
    if (end == p || !std::isfinite(*f)) return std::nullopt;
    p = end;
  }
  if (*p != '\0') return std::nullopt;
  return r;
}

std::string payload_text(const std::vector<std::uint8_t>& payload) {
  std::string out;
  for (const auto b : payload) out += b >= 32 && b < 127 ? static_cast<char>(b) : '?';
  return out;
}

}  // namespace devre::comms_core
