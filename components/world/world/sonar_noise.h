#pragma once
// Sonar measurement error (paper section 3.2.2 and Table 1), kept apart from the ideal cone model:
//
//   reading = ideal axial range + e,   e ~ N(mean_m, sigma_m^2)            (Table 1: 0, 0.057 m)
//   plus, for the multipath problem, "a second error source added periodically" with a high
//   variance and a positive mean: g ~ N(glitch_mean_m, glitch_sigma_m^2), added
//     - every glitch_period-th reading (glitch_period > 0), or
//     - to each reading with probability glitch_probability (glitch_period == 0).
// The paper gives no figures for the glitches; by default they are off. The figures DEVRE's
// scenarios use when they turn them on (experiment 2, scenarios/virtual_dock.yaml): one reading in
// 20 (glitch_probability 0.05, the order of the stray echoes a narrow-beam sounder gets along a
// harbour wall) lengthened by N(1, 1) m (the defaults below). Readers hold them back with
// sensors/echo_gate.h.
//
// Deterministic: std::mt19937_64 seeded with the given 64-bit seed, one stream per SonarNoise, and
// the same number of draws for every reading, so a run replays exactly. The result is clamped at
// 0 m (a range cannot be negative); the clamp is counted in clamped_count().

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "devre/runtime/config.h"
#include "sensors/table1.h"

namespace devre::world {

struct SonarNoiseParams {
  double mean_m = 0.0;              // Gaussian error mean [m]
  double sigma_m = table1::kSonar.sigma;  // Gaussian error standard deviation, >= 0 [m]
  double glitch_probability = 0.0;  // per reading, [0, 1]; used when glitch_period == 0
  long long glitch_period = 0;      // every N-th reading glitches, >= 0 (0 = use the probability)
  double glitch_mean_m = 1.0;       // glitch error mean, > 0 [m]
  double glitch_sigma_m = 1.0;      // glitch error standard deviation, >= 0 [m]

  void validate() const;  // throws std::invalid_argument naming the field
  // Reads config_keys() (all optional, the defaults above); ConfigErrors at the key. Does not
  // reject unknown keys (the caller's section). Giving both glitch_period and glitch_probability
  // is an error.
  static SonarNoiseParams from_config(const ConfigNode& node);
  static std::vector<std::string> config_keys();
};

struct NoisyRange {
  double range_m = 0.0;
  bool glitch = false;  // the multipath error was added to this reading
};

class SonarNoise {
 public:
  SonarNoise(const SonarNoiseParams& params, std::uint64_t seed);  // validates params

  // Adds the error to one ideal range. Call it for echo readings only.
  NoisyRange apply(double ideal_range_m);

  const SonarNoiseParams& params() const { return params_; }
  std::uint64_t readings() const { return readings_; }
  std::uint64_t glitches() const { return glitches_; }
  std::uint64_t clamped_count() const { return clamped_; }

 private:
  SonarNoiseParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_uniform_{0.0, 1.0};
  std::uint64_t readings_ = 0;
  std::uint64_t glitches_ = 0;
  std::uint64_t clamped_ = 0;
};

}  // namespace devre::world
