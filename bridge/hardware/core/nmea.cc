#include "hardware/nmea.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace devre::hardware {
namespace {

constexpr double kKnotToMps = 1852.0 / 3600.0;
constexpr double kKmhToMps = 1000.0 / 3600.0;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

Parsed fail(LineStatus status, std::string why) {
  Parsed p;
  p.status = status;
  p.why = std::move(why);
  return p;
}

bool is_upper_alnum(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

Reading reading_fail(LineStatus status, std::string why) { return {status, 0.0, std::move(why)}; }

// A direction-signed field pair (value, E|W); empty value = 0.
std::optional<double> signed_east(const std::string& value, const std::string& dir) {
  if (value.empty()) return 0.0;
  const auto v = parse_number(value);
  if (!v) return std::nullopt;
  if (dir == "E") return *v;
  if (dir == "W") return -*v;
  return std::nullopt;
}

std::string format_frame(const char* type, const ThrusterFrame& f, const char* tail) {
  if (f.omega_radps.size() > kMaxThrusters || f.omega_radps.empty()) {
    throw std::invalid_argument("a thruster frame carries 1 to " + std::to_string(kMaxThrusters) + " thrusters, not " +
                                std::to_string(f.omega_radps.size()));
  }
  std::string body = std::string(type) + "," + std::to_string(f.seq % 65536) + "," + std::to_string(f.omega_radps.size());
  char buf[32];
  for (double w : f.omega_radps) {
    if (!std::isfinite(w)) throw std::invalid_argument("a thruster frame's speed is not finite");
    w = std::clamp(w, -9999.9, 9999.9);
    std::snprintf(buf, sizeof buf, ",%.1f", w);
    body += buf;
  }
  body += tail;
  return make_sentence(body);
}

ThrusterReading decode_frame(const Sentence& s, const char* type, bool status) {
  ThrusterReading r;
  if (s.talker != "P" || s.type != type) {
    r.status = LineStatus::kDropped;
    r.why = "not a " + std::string(type) + " frame";
    return r;
  }
  const auto& f = s.fields;
  if (f.size() < 3) {
    r.why = "too few fields";
    return r;
  }
  const auto seq = parse_number(f[0]);
  const auto n = parse_number(f[1]);
  if (!seq || *seq < 0 || *seq > 65535 || std::floor(*seq) != *seq) {
    r.why = "seq: not an integer 0..65535";
    return r;
  }
  if (!n || *n < 1 || *n > static_cast<double>(kMaxThrusters) || std::floor(*n) != *n) {
    r.why = "n: not a thruster count 1.." + std::to_string(kMaxThrusters);
    return r;
  }
  const std::size_t count = static_cast<std::size_t>(*n);
  if (f.size() != 2 + count + (status ? 1 : 0)) {
    r.why = "has " + std::to_string(f.size()) + " fields for " + std::to_string(count) + " thrusters";
    return r;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const auto w = parse_number(f[2 + i]);
    if (!w) {
      r.why = "omega " + std::to_string(i + 1) + ": not a number";
      return r;
    }
    r.frame.omega_radps.push_back(*w);
  }
  if (status) {
    const std::string& flag = f.back();
    if (flag != "A" && flag != "W") {
      r.why = "state: not A or W";
      r.frame.omega_radps.clear();
      return r;
    }
    r.frame.watchdog_stopped = flag == "W";
  }
  r.frame.seq = static_cast<std::uint32_t>(*seq);
  r.status = LineStatus::kGood;
  return r;
}

}  // namespace

const char* to_string(LineStatus status) {
  switch (status) {
    case LineStatus::kGood: return "good";
    case LineStatus::kBadChecksum: return "bad checksum";
    case LineStatus::kNoChecksum: return "no checksum";
    case LineStatus::kMalformed: return "malformed";
    case LineStatus::kOverlong: return "overlong";
    case LineStatus::kDropped: return "dropped";
  }
  return "?";
}

std::uint8_t checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (const char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}

std::string make_sentence(std::string_view body) {
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", checksum(body));
  return "$" + std::string(body) + tail;
}

std::optional<double> parse_number(std::string_view field) {
  if (field.empty()) return std::nullopt;
  // from_chars takes no leading '+'; NMEA numbers have none either.
  double v = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

Parsed parse_sentence(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.size() + 2 > kMaxSentenceChars) return fail(LineStatus::kOverlong, "longer than 82 characters");
  if (line.empty()) return fail(LineStatus::kMalformed, "empty line");
  if (line.front() != '$') return fail(LineStatus::kMalformed, "does not start with '$'");
  for (const char c : line) {
    if (c < 0x20 || c > 0x7e) return fail(LineStatus::kMalformed, "non-printable byte");
  }
  const auto star = line.rfind('*');
  if (star == std::string_view::npos) return fail(LineStatus::kNoChecksum, "no checksum");
  const std::string_view body = line.substr(1, star - 1);
  const std::string_view sum = line.substr(star + 1);
  if (sum.size() != 2 || hex_value(sum[0]) < 0 || hex_value(sum[1]) < 0) {
    return fail(LineStatus::kMalformed, "checksum is not two hex digits");
  }
  if (body.find('*') != std::string_view::npos || body.find('$') != std::string_view::npos) {
    return fail(LineStatus::kMalformed, "'*' or '$' inside the sentence");
  }
  const int expected = hex_value(sum[0]) * 16 + hex_value(sum[1]);
  if (checksum(body) != expected) return fail(LineStatus::kBadChecksum, "checksum mismatch");
  const auto comma = body.find(',');
  const std::string_view address = body.substr(0, comma);
  Parsed p;
  if (!address.empty() && address.front() == 'P') {
    if (address.size() < 2 || address.size() > 9) return fail(LineStatus::kMalformed, "bad proprietary address");
    p.sentence.talker = "P";
    p.sentence.type = std::string(address.substr(1));
  } else {
    if (address.size() != 5) return fail(LineStatus::kMalformed, "address is not 5 characters");
    p.sentence.talker = std::string(address.substr(0, 2));
    p.sentence.type = std::string(address.substr(2));
  }
  for (const char c : address) {
    if (!is_upper_alnum(c)) return fail(LineStatus::kMalformed, "bad character in the address");
  }
  if (comma != std::string_view::npos) {
    std::string_view rest = body.substr(comma + 1);
    while (true) {
      const auto next = rest.find(',');
      p.sentence.fields.emplace_back(rest.substr(0, next));
      if (next == std::string_view::npos) break;
      rest.remove_prefix(next + 1);
    }
  }
  p.status = LineStatus::kGood;
  return p;
}

Reading decode_heading_deg(const Sentence& s, std::string_view want) {
  if (s.type != want || (s.type != "HDT" && s.type != "HDG")) {
    return reading_fail(LineStatus::kDropped, "not " + std::string(want));
  }
  const auto& f = s.fields;
  double heading = 0.0;
  if (s.type == "HDT") {
    if (f.size() != 2 || f[1] != "T") return reading_fail(LineStatus::kMalformed, "HDT: expected heading,T");
    const auto h = parse_number(f[0]);
    if (!h) return reading_fail(LineStatus::kMalformed, "HDT heading: not a number");
    heading = *h;
  } else {
    if (f.size() != 5) return reading_fail(LineStatus::kMalformed, "HDG: expected 5 fields");
    const auto h = parse_number(f[0]);
    const auto dev = signed_east(f[1], f[2]);
    const auto var = signed_east(f[3], f[4]);
    if (!h) return reading_fail(LineStatus::kMalformed, "HDG heading: not a number");
    if (!dev) return reading_fail(LineStatus::kMalformed, "HDG deviation: not a number with E or W");
    if (!var) return reading_fail(LineStatus::kMalformed, "HDG variation: not a number with E or W");
    heading = *h + *dev + *var;
  }
  if (heading < -360.0 || heading > 720.0) return reading_fail(LineStatus::kMalformed, "heading out of range");
  heading = std::fmod(heading, 360.0);
  if (heading < 0) heading += 360.0;
  return {LineStatus::kGood, heading, ""};
}

Reading decode_water_speed_mps(const Sentence& s) {
  if (s.type != "VHW") return reading_fail(LineStatus::kDropped, "not VHW");
  const auto& f = s.fields;
  if (f.size() != 8) return reading_fail(LineStatus::kMalformed, "VHW: expected 8 fields");
  double mps = 0.0;
  if (!f[4].empty()) {
    const auto kn = parse_number(f[4]);
    if (!kn || f[5] != "N") return reading_fail(LineStatus::kMalformed, "VHW speed: not a number of knots (N)");
    mps = *kn * kKnotToMps;
  } else {
    const auto kmh = parse_number(f[6]);
    if (!kmh || f[7] != "K") return reading_fail(LineStatus::kMalformed, "VHW speed: neither knots nor km/h");
    mps = *kmh * kKmhToMps;
  }
  if (std::abs(mps) > 50.0) return reading_fail(LineStatus::kMalformed, "VHW speed out of range");
  return {LineStatus::kGood, mps, ""};
}

namespace {

// An XDR sentence's measurement of the transducer named `name` (its type, value, unit), decoded by
// `decode`; dropped for another sentence or no such transducer, malformed if not in fours.
template <typename Decode>
Reading decode_xdr(const Sentence& s, std::string_view name, Decode&& decode) {
  if (s.type != "XDR") return reading_fail(LineStatus::kDropped, "not XDR");
  const auto& f = s.fields;
  if (f.empty() || f.size() % 4 != 0) return reading_fail(LineStatus::kMalformed, "XDR: fields not in fours");
  for (std::size_t i = 0; i < f.size(); i += 4) {
    if (f[i + 3] == name) return decode(f[i], f[i + 1], f[i + 2], "XDR " + std::string(name) + ": ");
  }
  return reading_fail(LineStatus::kDropped, "no transducer " + std::string(name));
}

}  // namespace

Reading decode_pressure_bar(const Sentence& s, std::string_view name) {
  return decode_xdr(s, name, [](const std::string& type, const std::string& value, const std::string& unit, const std::string& at) {
    if (type != "P") return reading_fail(LineStatus::kMalformed, at + "not a pressure (P)");
    const auto v = parse_number(value);
    if (!v) return reading_fail(LineStatus::kMalformed, at + "value not a number");
    double bar = 0.0;
    if (unit == "B") bar = *v;
    else if (unit == "P") bar = *v / 1e5;
    else return reading_fail(LineStatus::kMalformed, at + "unit not B or P");
    if (bar < 0.0 || bar > 1000.0) return reading_fail(LineStatus::kMalformed, "XDR pressure out of range");
    return Reading{LineStatus::kGood, bar, ""};
  });
}

Reading decode_switch(const Sentence& s, std::string_view name) {
  return decode_xdr(s, name, [](const std::string& type, const std::string& value, const std::string&, const std::string& at) {
    if (type != "S") return reading_fail(LineStatus::kMalformed, at + "not a switch (S)");
    if (value == "0") return Reading{LineStatus::kGood, 0.0, ""};
    if (value == "1") return Reading{LineStatus::kGood, 1.0, ""};
    return reading_fail(LineStatus::kMalformed, at + "switch value not 0 or 1");
  });
}

std::string make_thruster_command(const ThrusterFrame& frame) { return format_frame("PDVRTC", frame, ""); }
std::string make_thruster_status(const ThrusterFrame& frame) {
  return format_frame("PDVRTS", frame, frame.watchdog_stopped ? ",W" : ",A");
}
ThrusterReading decode_thruster_command(const Sentence& s) { return decode_frame(s, "DVRTC", false); }
ThrusterReading decode_thruster_status(const Sentence& s) { return decode_frame(s, "DVRTS", true); }

std::vector<LineFramer::Line> LineFramer::feed(std::string_view bytes) {
  std::vector<Line> out;
  for (const char c : bytes) {
    if (c == '\n') {
      if (overlong_) out.push_back({std::string(), true});
      else if (!buffer_.empty()) out.push_back({buffer_, false});
      buffer_.clear();
      overlong_ = false;
      continue;
    }
    if (c == '$' && !buffer_.empty() && !overlong_) {
      out.push_back({buffer_, false});  // cut short by the next sentence
      buffer_.clear();
    }
    if (overlong_) {
      if (c == '$') {  // a new sentence ends the overlong one
        out.push_back({std::string(), true});
        overlong_ = false;
        buffer_.assign(1, c);
      }
      continue;
    }
    buffer_.push_back(c);
    if (buffer_.size() > kMaxSentenceChars) {
      overlong_ = true;
      buffer_.clear();
    }
  }
  return out;
}

void LineFramer::reset() {
  buffer_.clear();
  overlong_ = false;
}

}  // namespace devre::hardware
