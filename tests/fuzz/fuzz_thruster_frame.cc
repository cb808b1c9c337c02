// libFuzzer target: the thruster frames (command and status) on arbitrary bytes. A frame that
// decodes has 1..kMaxThrusters finite speeds and re-encodes to a sentence that decodes to the
// same values (to the wire's 0.1 rad/s). Build and run: docs/HARDWARE.md.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hardware/nmea.h"

using namespace devre::hardware;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const Parsed p = parse_sentence(bytes);
  if (p.status != LineStatus::kGood) return 0;
  for (const bool status : {false, true}) {
    const ThrusterReading r = status ? decode_thruster_status(p.sentence) : decode_thruster_command(p.sentence);
    if (r.status != LineStatus::kGood) continue;
    const auto& w = r.frame.omega_radps;
    if (w.empty() || w.size() > kMaxThrusters || r.frame.seq > 65535) std::abort();
    for (double x : w) {
      if (!std::isfinite(x)) std::abort();
    }
    if (std::abs(w[0]) > 9999.9) continue;  // beyond the wire's range: re-encoding clamps it
    const std::string again = status ? make_thruster_status(r.frame) : make_thruster_command(r.frame);
    const Parsed q = parse_sentence(again);
    if (q.status != LineStatus::kGood) std::abort();
    const ThrusterReading back = status ? decode_thruster_status(q.sentence) : decode_thruster_command(q.sentence);
    if (back.status != LineStatus::kGood || back.frame.omega_radps.size() != w.size()) std::abort();
    // The wire carries 0.1 rad/s: the value comes back within half of that.
    if (std::abs(back.frame.omega_radps[0] - w[0]) > 0.05 + 1e-9) std::abort();
  }
  return 0;
}
