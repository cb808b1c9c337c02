#pragma once
// A vehicle's position as one acoustic packet: what a mission's report task sends to the surface
// and what the console and the fleet's figure draw as the vehicle's acoustic fix. Text, so that
// `devre echo` shows it as it is: "POS <x_m> <y_m> <depth_m>" in {E}, centimetres, at most 40
// bytes (one packet of the default modem, 64 bytes). No DDS.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace devre::comms_core {

struct PositionReport {
  double x_m = 0.0, y_m = 0.0, depth_m = 0.0;
};

std::vector<std::uint8_t> encode(const PositionReport& r);
// nullopt when the payload is not a position report (another message, a malformed one).
std::optional<PositionReport> decode_position(const std::vector<std::uint8_t>& payload);
// A payload as text (a send task's message), bytes outside printable ASCII as '?'.
std::string payload_text(const std::vector<std::uint8_t>& payload);

}  // namespace devre::comms_core
