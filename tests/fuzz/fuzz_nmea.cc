// libFuzzer target: the NMEA 0183 side of the hardware bridge (framer, sentence parser and every
// sensor decoder) on arbitrary bytes. Nothing may crash, hang, read out of bounds or hand over a
// value that is not finite or out of its unit's range. Build and run: docs/HARDWARE.md.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hardware/nmea.h"

using namespace devre::hardware;

namespace {

void check(const Reading& r, double lo, double hi) {
  if (r.status != LineStatus::kGood) return;
  if (!std::isfinite(r.value) || r.value < lo || r.value > hi) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  LineFramer framer;
  // Split the input where its first byte says, so that framing across reads is exercised too.
  const std::size_t cut = size > 0 ? data[0] % (size + 1) : 0;
  auto lines = framer.feed(bytes.substr(0, cut));
  for (auto& l : framer.feed(bytes.substr(cut))) lines.push_back(l);
  lines.push_back({std::string(bytes), false});  // the whole input as one line as well
  for (const auto& line : lines) {
    if (line.text.size() > kMaxSentenceChars && !line.overlong && &line != &lines.back()) std::abort();
    const Parsed p = parse_sentence(line.text);
    if (p.status != LineStatus::kGood) continue;
    check(decode_heading_deg(p.sentence, "HDT"), 0.0, 360.0);
    check(decode_heading_deg(p.sentence, "HDG"), 0.0, 360.0);
    check(decode_water_speed_mps(p.sentence), -50.0, 50.0);
    check(decode_pressure_bar(p.sentence, "DEPTH"), 0.0, 1000.0);
    // A valid sentence survives its own re-encoding.
    std::string body = p.sentence.talker + p.sentence.type;
    for (const auto& f : p.sentence.fields) body += "," + f;
    if (parse_sentence(make_sentence(body)).status != LineStatus::kGood) std::abort();
  }
  return 0;
}
