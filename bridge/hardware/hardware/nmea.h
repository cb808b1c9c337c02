#pragma once
// NMEA 0183 sentences, the wire format of GARBI's sensors, and the thruster frames (a
// proprietary sentence of DEVRE's own, docs/HARDWARE.md). No DDS, no I/O: bytes in, values out.
//
//   $TTSSS,f1,f2,...,fn*HH<CR><LF>      TT talker, SSS sentence type, HH = XOR of every character
//                                       between '$' and '*' as two hex digits
//   $PMMMSS,...*HH<CR><LF>              proprietary: 'P', manufacturer MMM, DEVRE's is "DVR"
//
// A sentence is at most 82 characters including '$' and CR LF (NMEA 0183 v4.11, 5.3). The
// checksum is required: a sentence without one is rejected (it cannot be told from a cut one).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace devre::hardware {

inline constexpr std::size_t kMaxSentenceChars = 82;  // '$' ... "*HH" CR LF

// Why a line was or was not a sentence. Every line a link receives is exactly one of these.
enum class LineStatus {
  kGood,         // a sentence the device's decoder used
  kBadChecksum,  // well formed, checksum does not match
  kNoChecksum,   // no "*HH" at the end
  kMalformed,    // not '$', bad address, non-printable bytes, cut short, bad or missing field
  kOverlong,     // longer than kMaxSentenceChars
  kDropped,      // a valid sentence the device does not use (other type or transducer)
};
const char* to_string(LineStatus status);

struct Sentence {
  std::string talker;  // "HE"; "P" for a proprietary sentence
  std::string type;    // "HDT"; proprietary: manufacturer and type, "DVRTC"
  std::vector<std::string> fields;
};

struct Parsed {
  LineStatus status = LineStatus::kMalformed;
  Sentence sentence;  // valid when status == kGood
  std::string why;    // empty when kGood
};

// Parses one line (a trailing CR and LF, if there, are part of it).
Parsed parse_sentence(std::string_view line);

// XOR of the characters of `body` (the text between '$' and '*').
std::uint8_t checksum(std::string_view body);
// "$" body "*HH\r\n".
std::string make_sentence(std::string_view body);

// Strict decimal number of a field: the whole field, finite. nullopt for an empty or bad field.
std::optional<double> parse_number(std::string_view field);

// A value decoded from a sentence, or why not. `status` is kGood, kDropped (a sentence of another
// kind, not an error) or kMalformed (the right kind with a bad field).
struct Reading {
  LineStatus status = LineStatus::kMalformed;
  double value = 0.0;
  std::string why;
};

// Compass. HDT: true heading [deg]. HDG: magnetic sensor heading plus deviation plus variation
// (each E positive, W negative; empty = 0), that is the true heading. `want` is "HDT" or "HDG":
// the other one is dropped.
Reading decode_heading_deg(const Sentence& s, std::string_view want);
// Water speed, VHW: speed through water [m/s] from knots (field 5), else km/h (field 7).
Reading decode_water_speed_mps(const Sentence& s);
// Transducer measurement, XDR: the pressure of the transducer named `name` [bar], from the
// quadruplets (type 'P', value, unit 'B' bar or 'P' pascal, name). Another name is dropped.
Reading decode_pressure_bar(const Sentence& s, std::string_view name);
// Transducer measurement, XDR: the switch named `name` (type 'S', value 0 or 1, no unit): 1 wet,
// 0 dry for a leak detector. Another name is dropped; another value is malformed.
Reading decode_switch(const Sentence& s, std::string_view name);

// Thruster frames (proprietary, manufacturer "DVR"):
//   command  $PDVRTC,<seq>,<n>,<w_1>,...,<w_n>*HH   propeller set points [rad/s], 0.1 rad/s
//   status   $PDVRTS,<seq>,<n>,<a_1>,...,<a_n>,<S>*HH  applied speeds [rad/s] after the
//            command `seq`; S = A (running) or W (the watchdog stopped the propellers)
// seq counts 0..65535 and wraps. At most kMaxThrusters thrusters (the line limit).
inline constexpr std::size_t kMaxThrusters = 6;
struct ThrusterFrame {
  std::uint32_t seq = 0;
  std::vector<double> omega_radps;
  bool watchdog_stopped = false;  // status frames only
};
// Builds a frame; omega is clamped to +/-9999.9 and rounded to 0.1 rad/s. Throws
// std::invalid_argument for more than kMaxThrusters or a non-finite value.
std::string make_thruster_command(const ThrusterFrame& frame);
std::string make_thruster_status(const ThrusterFrame& frame);
// Decodes a sentence of the given kind ("DVRTC" or "DVRTS"); other sentences are dropped.
struct ThrusterReading {
  LineStatus status = LineStatus::kMalformed;
  ThrusterFrame frame;
  std::string why;
};
ThrusterReading decode_thruster_command(const Sentence& s);
ThrusterReading decode_thruster_status(const Sentence& s);

// Cuts a byte stream into lines. A line ends at LF; a '$' inside a line starts a new one (the
// part before it was cut: handed over as it is, to be counted malformed); a line growing past
// kMaxSentenceChars is discarded to its end and reported once as overlong.
class LineFramer {
 public:
  struct Line {
    std::string text;  // without the LF
    bool overlong = false;
  };
  // Appends `bytes`; returns the lines they complete.
  std::vector<Line> feed(std::string_view bytes);
  // Forgets a partial line (the port was closed).
  void reset();

 private:
  std::string buffer_;
  bool overlong_ = false;
};

}  // namespace devre::hardware
