#pragma once
// A test campaign (scenarios/campaigns/*.yaml): one scenario run many times in lockstep, each run
// with values drawn from distributions and faults drawn from a list, judged by criteria over its
// topics (criteria.h). Every draw comes from the campaign's seed and the run's index only, so a
// run is the same inside its campaign, alone (`devre batch FILE --only K`), with any --jobs, on
// any machine. No DDS. docs/CAMPAIGNS.md.
//
//   scenario: ../virtual_depth.yaml        # relative to this file
//   runs: 100
//   seed: 7
//   duration_s: 160                        # optional: the scenario's by default
//   vary:                                  # a scenario key path each (a list's item by index)
//     components.dynamics.disturbance.sigma_N: {uniform: [0, 20]}
//     sensors.compass1.bias_deg: {normal: [0, 2]}          # mean, standard deviation
//     components.lowlevel.depth.kp: {choice: [150, 200, 250]}
//     components.setpoints.steps.0.depth_m: [1, 1.5, 2]    # a list: run K takes item K mod 3
//   faults:                                # added to the scenario's own; any value may be drawn
//     - {device: compass1, kind: stuck, at_s: 60, for_s: 30}                      # every run
//     - {device: {choice: [compass1, depth]}, kind: "off", at_s: {uniform: [20, 120]}, for_s: 10,
//        probability: 0.5}                                                        # half of them
//   criteria: {...}                        # criteria.h

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "campaign/criteria.h"
#include "devre/runtime/config.h"
#include "devre/runtime/overrides.h"

namespace devre::campaign {

// A drawn value: a number or a string (a choice of names).
using Value = std::variant<double, std::string>;
std::string to_string(const Value& v);

// The campaign's random stream: splitmix64, the same numbers on every machine.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1)
  double normal();   // N(0, 1), Box-Muller

 private:
  std::uint64_t state_;
};

// Where a value comes from.
class Distribution {
 public:
  // A fixed value, {uniform: [lo, hi]}, {normal: [mean, sd]}, {choice: [...]} or a list [...]
  // (cycled by the run's index). Throws ConfigError at `node`.
  static Distribution read(const ConfigNode& node);
  // The value of run `k`, drawing from `rng` when random (a fixed value or a list draws nothing).
  Value draw(std::uint64_t k, Rng& rng) const;
  bool fixed() const { return kind_ == Kind::kFixed; }
  const std::string& describe() const { return describe_; }

 private:
  enum class Kind { kFixed, kUniform, kNormal, kChoice, kCycle };
  Kind kind_ = Kind::kFixed;
  double a_ = 0, b_ = 0;
  std::vector<Value> items_;
  std::string describe_;
};

struct Varied {
  std::string key;  // the scenario's key path
  Distribution from;
  ConfigNode at;    // the campaign's entry, for errors
};

// A fault of the campaign: each key's value (fixed or drawn), and how likely the run has it.
struct FaultDraw {
  std::vector<std::pair<std::string, Distribution>> keys;
  double probability = 1.0;
  ConfigNode at;
};

// One run, drawn.
struct Run {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;                                   // the scenario's seed in this run
  std::vector<std::pair<std::string, Value>> values;        // each varied key, in the file's order
  Overrides overrides;                                      // what the run changes in the scenario
  std::vector<std::size_t> faults;                          // which of the campaign's faults it has
};

class Campaign {
 public:
  // Reads a campaign file and checks it whole: its keys, the distributions' bounds, that the
  // scenario has every varied key, the criteria's topics and fields. Throws ConfigError
  // (FILE:LINE:COL: KEY: problem).
  static Campaign load(const std::filesystem::path& file, const Contract& contract);

  const std::filesystem::path& file() const { return file_; }
  const std::string& name() const { return name_; }
  const std::filesystem::path& scenario() const { return scenario_; }
  std::uint64_t runs() const { return runs_; }
  std::uint64_t seed() const { return seed_; }
  std::optional<double> duration_s() const { return duration_s_; }
  const std::vector<Varied>& varied() const { return varied_; }
  const std::vector<FaultDraw>& faults() const { return faults_; }
  const std::vector<Criterion>& criteria() const { return criteria_; }
  // The topics the criteria read.
  std::vector<std::string> topics() const;

  // Run `k` of the campaign (0-based): its seed, its values, its overrides.
  Run draw(std::uint64_t k) const;

 private:
  std::filesystem::path file_, scenario_;
  std::string name_;
  std::uint64_t runs_ = 1, seed_ = 1;
  std::optional<double> duration_s_;
  std::vector<Varied> varied_;
  std::vector<FaultDraw> faults_;
  std::vector<Criterion> criteria_;
};

// splitmix64, the mixer every seed of a campaign is derived with.
std::uint64_t mix64(std::uint64_t x);

}  // namespace devre::campaign
