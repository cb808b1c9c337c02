#pragma once
// EchoGate: one sonar transducer's echoes with the multipath glitches held back. No DDS.
//
// A glitch (world/sonar_noise.h, the paper's "second error source added periodically") adds a
// positive error of about a metre (N(1, 1) m by default) to one reading; the surface in front of a
// transducer does not jump away by that much and come back within a tenth of a second. So an echo
// more than jump_m beyond the median of the transducer's last `window` accepted echoes is held back
// as a suspected glitch. `confirm` suspects in a row that agree with each other (within jump_m of
// the first) are a real change (the beam moved on to a farther surface): that echo is let
// through and the window restarts from them; glitches are independent draws and seldom agree.
// A transducer is never silenced for long: the max_held-th echo held back in a row passes (a
// surface too scattered for its echoes to agree, the bottom at a grazing angle, is still there). Echoes closer than
// the median always pass (a glitch only lengthens a range; an obstacle coming closer must never be
// held back), and so does an echo after a silence of more than max_gap_s (a new surface).
//
// The default jump_m, 0.5 m, is 8.8 sigma of Table 1's sonar error (0.057 m): a Table 1 reading
// is held back with a probability below 1e-17; a glitch of the default N(1, 1) m with 0.69. The
// mapper and the reactive layer (follow wall, avoid obstacle) read the sonar through one gate per
// transducer each.

#include <cstdint>
#include <deque>
#include <vector>

#include "devre/runtime/config.h"

namespace devre::sensors {

struct EchoGateParams {
  double jump_m = 0.5;     // an echo this far beyond the recent median is suspect, > 0 [m]
  int window = 5;          // accepted echoes the median is taken over, >= 1
  int confirm = 3;         // agreeing suspects in a row that are taken as a real change, >= 1
  int max_held = 5;        // at most this many echoes in a row are held back, >= 1
  double max_gap_s = 1.0;  // after this long without an echo the window restarts, > 0 [s]

  void validate() const;  // throws std::invalid_argument naming the field
  // A component's `echo_gate:` section (every key optional, the defaults above; ConfigErrors at
  // the key, unknown keys refused).
  static EchoGateParams from_config(const ConfigNode& node);
};

class EchoGate {
 public:
  explicit EchoGate(const EchoGateParams& params = {});  // validates params

  // One echo at t_s with range range_m: true if it passes, false if it is held back as a glitch.
  bool accept(double t_s, double range_m);
  void reset();

  std::uint64_t held_back() const { return held_back_; }
  std::uint64_t passed() const { return passed_; }

 private:
  double median() const;

  EchoGateParams params_;
  std::deque<double> recent_;
  std::vector<double> suspects_;  // the suspects in a row that agree with the first of them
  int held_in_a_row_ = 0;
  double last_t_s_ = 0.0;
  std::uint64_t held_back_ = 0;
  std::uint64_t passed_ = 0;
};

// What several gates (one per transducer) did over a run, for the log line at the end.
struct GateTally {
  std::uint64_t held_back = 0, passed = 0;
  void add(const EchoGate& gate) {
    held_back += gate.held_back();
    passed += gate.passed();
  }
};

}  // namespace devre::sensors
