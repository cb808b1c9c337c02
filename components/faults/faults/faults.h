#pragma once
// Faults injected on a device's output, without DDS: what a scenario's `faults:` section says
// (read_faults, checked whole when the scenario loads, so `devre check` catches a bad one), and
// the one fault layer each device puts between its readings or commands and its topic, whatever
// their source (virtual, real, replay). Deterministic: a fault starts and ends at scenario times
// (a reading's measurement stamp decides), and the random ones (noise, intermittent) draw from
// the device's own stream, seeded from the scenario seed.
//
//   faults:
//     - {device: compass1, kind: stuck, at_s: 60, for_s: 30}
//     - {device: depth, kind: bias, at_s: 10, until_s: 20, offset: 0.05}
//     - {device: thrusters, kind: failed, thruster: 1, at_s: 100}     # to the end of the run
//
// Kinds on a sensor's readings (compass, speed, depth, bottle), each value in the reading's unit:
//   off            no reading goes out
//   stuck          the last reading before the fault, repeated
//   bias           reading + offset
//   drift          reading + rate_per_s x (t - at_s)
//   noise          reading + N(0, sigma^2)
//   garbage        NaN and +infinity in turn (readers reject and count them)
//   delayed        each reading held delay_s, then sent with its own stamp
//   intermittent   each reading dropped with probability
//   wrong          value instead of the reading
// Kinds on the thrusters' commands (all thrusters, or the one at index `thruster`):
//   failed         zero speed
//   degraded       speed x gain (gain in [0, 1])
//   stuck          the last commanded speed before the fault
// Kinds on a lab site's link (the device is the site's name, of a scenario with two sites or
// more; every sample between that site and another, both ways, decided by the sample's stamp):
//   lost           the sample is never delivered
//   delayed        the sample is delivered delay_s after its stamp
// A fault on a device this layer does not sit on (the sonar, the navigation) is refused with the
// reason, never accepted and ignored.

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "devre/runtime/config.h"

namespace devre::faults {

enum class Kind { kOff, kStuck, kBias, kDrift, kNoise, kGarbage, kDelayed, kIntermittent, kWrong, kFailed, kDegraded, kLost };
const char* to_string(Kind kind);

// What a device's outputs are, for the kinds it takes: readings (numbers), a switch's readings
// (0 or 1: the leak detector; off, stuck, wrong, delayed, intermittent), the thrusters' commands,
// a lab site's link (lost, delayed).
enum class Device { kReadings, kSwitch, kThrusters, kLink, kNone };
// The component kind a scenario's sites stand for among its devices (scenario_devices).
inline constexpr const char* kSiteKind = "site";
// The device class of a component kind ("compass" -> kReadings, "leak" -> kSwitch, "thrusters"
// -> kThrusters, kSiteKind -> kLink).
Device device_of_kind(const std::string& component_kind);
// The kind named `name` ("stuck"), nullopt if none is.
std::optional<Kind> parse_kind(const std::string& name);
// The kinds a device class takes, by name, for messages.
std::vector<std::string> kinds_of(Device device);
// The key of the kind's parameter on `device` ("offset"), "" if it has none.
std::string param_of(Kind kind, Device device);

inline constexpr std::int64_t kForever = std::numeric_limits<std::int64_t>::max();

struct Fault {
  std::string device;
  Kind kind = Kind::kOff;
  std::int64_t start_ns = 0;
  std::int64_t end_ns = kForever;  // exclusive
  double value = 0.0;              // offset, rate_per_s, sigma, delay_s, probability, value or gain
  int thruster = -1;               // thrusters: the index, or -1 for all
  bool active_at(std::int64_t t_ns) const { return t_ns >= start_ns && t_ns < end_ns; }
  bool operator==(const Fault& o) const {
    return device == o.device && kind == o.kind && start_ns == o.start_ns && end_ns == o.end_ns && value == o.value &&
           thruster == o.thruster;
  }
};

// Why `device` (of class `cls`, `thrusters` propellers if thrusters) cannot take `f`, "" if it
// can: the kind is not one of the class's, its parameter is out of range, the thruster index is
// not the vehicle's, the interval is empty. The same checks as read_faults, for a fault that
// arrives at run time.
std::string refusal(const Fault& f, Device cls, int thrusters = 0);
// One line: "compass1 stuck from 60 s for 30 s", "thrusters failed (thruster 1) from 100 s".
std::string describe(const Fault& f);

// The scenario's faults section, checked: a known device of a class that takes the kind, the
// kind's parameter, at_s >= 0, a positive for_s or an until_s after at_s, and no two faults of
// one device (and thruster) at once. `devices`: instance name -> component kind.
std::vector<Fault> read_faults(const ConfigNode& list, const std::map<std::string, std::string>& devices);

// A sensor's fault layer: each reading goes in, what goes to the topic comes out.
class ReadingFaults {
 public:
  struct Out {
    double value;
    std::int64_t stamp_ns;
  };
  ReadingFaults() = default;
  ReadingFaults(std::vector<Fault> faults, std::uint64_t seed);
  bool empty() const { return faults_.empty(); }
  // A new list of this device's faults (system/faults, at run time), keeping the clean history
  // (what a stuck fault holds), the random stream and what a delay still holds.
  void replace(std::vector<Fault> faults);
  const std::vector<Fault>& faults() const { return faults_; }
  // The reading `value` measured at `stamp_ns`, at scenario time now_ns: appends to `out` what
  // goes to the topic now (nothing, it, an altered value, or readings a delay held until now).
  void apply(double value, std::int64_t stamp_ns, std::int64_t now_ns, std::vector<Out>& out);
  // The fault in force at t (nullptr: none).
  const Fault* active(std::int64_t t_ns) const;
  std::uint64_t altered() const { return altered_; }  // readings changed, dropped or held

 private:
  std::vector<Fault> faults_;
  std::mt19937_64 rng_;
  std::optional<double> last_clean_;
  std::optional<double> stuck_;  // the value held by the stuck fault in force
  const Fault* stuck_of_ = nullptr;
  std::vector<Out> held_;  // a delay's readings, in stamp order
  double active_delay_s_ = 0.0;  // the delay of the delayed fault last in force
  std::uint64_t garbage_k_ = 0;
  std::uint64_t altered_ = 0;
};

// The thrusters' fault layer: each command (one speed per thruster) goes in, what the propellers
// are told comes out.
class ThrusterFaults {
 public:
  ThrusterFaults() = default;
  explicit ThrusterFaults(std::vector<Fault> faults) : faults_(std::move(faults)) {}
  bool empty() const { return faults_.empty(); }
  // A new list (system/faults, at run time), keeping the last clean command.
  void replace(std::vector<Fault> faults);
  std::vector<double> apply(const std::vector<double>& omega_radps, std::int64_t now_ns);
  bool active(std::int64_t t_ns) const {
    for (const auto& f : faults_) {
      if (f.active_at(t_ns)) return true;
    }
    return false;
  }
  const std::vector<Fault>& faults() const { return faults_; }
  std::uint64_t altered() const { return altered_; }

 private:
  std::vector<Fault> faults_;
  std::vector<double> last_clean_;
  std::map<std::size_t, std::vector<double>> stuck_;  // what each stuck fault (by index) holds
  std::uint64_t altered_ = 0;
};

// A lab's links: the faults of its sites' links, each acting on every sample between its site and
// another one (both ways). Sites are names; "" is outside the lab (a tool such as `devre fault`),
// whose samples no link fault touches.
class LinkFaults {
 public:
  struct Verdict {
    bool drop = false;                 // lost
    std::int64_t due_ns = 0;           // delayed: not delivered before this stamp (0: at once)
    const Fault* fault = nullptr;      // the fault that decided, nullptr: none
  };
  LinkFaults() = default;
  explicit LinkFaults(std::vector<Fault> faults) : faults_(std::move(faults)) {}
  bool empty() const { return faults_.empty(); }
  const std::vector<Fault>& faults() const { return faults_; }
  // A sample stamped `stamp_ns` (on the faults' clock), written on site `from`, read on site `to`.
  Verdict judge(std::string_view from, std::string_view to, std::int64_t stamp_ns) const;

 private:
  std::vector<Fault> faults_;
};

}  // namespace devre::faults
