#include "world/sonar_noise.h"

#include <cmath>
#include <stdexcept>

#include "core/figure.h"

namespace devre::world {
namespace {

void require_noise(bool ok, const std::string& field, const std::string& problem) {
  figure::require(ok, "SonarNoiseParams." + field, problem);
}

}  // namespace

void SonarNoiseParams::validate() const {
  require_noise(std::isfinite(mean_m), "mean_m", "not finite");
  require_noise(std::isfinite(sigma_m) && sigma_m >= 0.0, "sigma_m", "must be >= 0");
  require_noise(glitch_probability >= 0.0 && glitch_probability <= 1.0, "glitch_probability", "must be in [0, 1]");
  require_noise(glitch_period >= 0, "glitch_period", "must be >= 0");
  require_noise(glitch_period == 0 || glitch_probability == 0.0, "glitch_period",
                "give either glitch_period or glitch_probability, not both");
  require_noise(std::isfinite(glitch_mean_m) && glitch_mean_m > 0.0, "glitch_mean_m",
                "must be > 0 (multipath makes readings longer)");
  require_noise(std::isfinite(glitch_sigma_m) && glitch_sigma_m >= 0.0, "glitch_sigma_m", "must be >= 0");
}

SonarNoiseParams SonarNoiseParams::from_config(const ConfigNode& node) {
  SonarNoiseParams p;
  p.mean_m = node.number_or("mean_m", p.mean_m);
  p.sigma_m = node.number_or("sigma_m", p.sigma_m, Range::at_least(0.0));
  p.glitch_probability = node.number_or("glitch_probability", p.glitch_probability, Range::between(0.0, 1.0));
  p.glitch_period = node.integer_or("glitch_period", p.glitch_period, Range::at_least(0.0));
  if (node.has("glitch_period") && node.has("glitch_probability")) {
    node.fail("glitch_period", "give either glitch_period or glitch_probability, not both");
  }
  p.glitch_mean_m = node.number_or("glitch_mean_m", p.glitch_mean_m, Range::positive());
  p.glitch_sigma_m = node.number_or("glitch_sigma_m", p.glitch_sigma_m, Range::at_least(0.0));
  return p;
}

std::vector<std::string> SonarNoiseParams::config_keys() {
  return {"mean_m", "sigma_m", "glitch_probability", "glitch_period", "glitch_mean_m", "glitch_sigma_m"};
}

SonarNoise::SonarNoise(const SonarNoiseParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  params_.validate();
}

NoisyRange SonarNoise::apply(double ideal_range_m) {
  ++readings_;
  // Every reading takes the same draws, whether it glitches or not, so that changing the glitch
  // settings does not shift the Gaussian error of later readings.
  const double gauss = unit_normal_(rng_);
  const double uniform = unit_uniform_(rng_);
  const double glitch_gauss = unit_normal_(rng_);
  const bool glitch = params_.glitch_period > 0
                          ? readings_ % static_cast<std::uint64_t>(params_.glitch_period) == 0
                          : uniform < params_.glitch_probability;
  double range_m = ideal_range_m + params_.mean_m + params_.sigma_m * gauss;
  if (glitch) {
    ++glitches_;
    range_m += params_.glitch_mean_m + params_.glitch_sigma_m * glitch_gauss;
  }
  if (range_m < 0.0) {
    ++clamped_;
    range_m = 0.0;
  }
  return {range_m, glitch};
}

}  // namespace devre::world
