// Sonar noise: the Gaussian error's mean and sigma, the glitch rate and the glitch error, with
// tolerances that follow from the sample size (5 standard errors); determinism per seed.

#include "world/sonar_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace devre::world {
namespace {

struct Moments {
  double mean = 0.0;
  double sigma = 0.0;
  std::size_t n = 0;
};

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.n = v.size();
  for (const double x : v) m.mean += x;
  m.mean /= static_cast<double>(m.n);
  double ss = 0.0;
  for (const double x : v) ss += (x - m.mean) * (x - m.mean);
  m.sigma = std::sqrt(ss / static_cast<double>(m.n - 1));
  return m;
}

// 5 standard errors of the mean and of the sample standard deviation (normal data).
void expect_moments(const Moments& m, double mean, double sigma) {
  const double n = static_cast<double>(m.n);
  EXPECT_NEAR(m.mean, mean, 5.0 * sigma / std::sqrt(n)) << "n = " << m.n;
  EXPECT_NEAR(m.sigma, sigma, 5.0 * sigma / std::sqrt(2.0 * (n - 1.0))) << "n = " << m.n;
}

constexpr double kIdeal_m = 50.0;  // far from 0, so that the clamp never acts

TEST(SonarNoise, DefaultsAreTable1) {
  const SonarNoiseParams p;
  EXPECT_EQ(p.mean_m, 0.0);
  EXPECT_EQ(p.sigma_m, 0.057);
  EXPECT_EQ(p.glitch_probability, 0.0);
  EXPECT_EQ(p.glitch_period, 0);
}

TEST(SonarNoise, GaussianErrorHasTheConfiguredMeanAndSigma) {
  for (const auto& [mean, sigma] : {std::pair{0.0, 0.057}, std::pair{0.1, 0.25}}) {
    SonarNoiseParams p;
    p.mean_m = mean;
    p.sigma_m = sigma;
    SonarNoise noise(p, 42);
    std::vector<double> errors;
    for (int i = 0; i < 200000; ++i) {
      const NoisyRange r = noise.apply(kIdeal_m);
      ASSERT_FALSE(r.glitch);
      errors.push_back(r.range_m - kIdeal_m);
    }
    expect_moments(moments(errors), mean, sigma);
    EXPECT_EQ(noise.glitches(), 0u);
    EXPECT_EQ(noise.clamped_count(), 0u);
  }
}

TEST(SonarNoise, GlitchesOccurAtTheConfiguredProbability) {
  SonarNoiseParams p;
  p.glitch_probability = 0.03;
  p.glitch_mean_m = 2.0;
  p.glitch_sigma_m = 1.5;
  SonarNoise noise(p, 7);
  constexpr int kN = 200000;
  std::vector<double> glitch_errors;
  std::vector<double> plain_errors;
  for (int i = 0; i < kN; ++i) {
    const NoisyRange r = noise.apply(kIdeal_m);
    (r.glitch ? glitch_errors : plain_errors).push_back(r.range_m - kIdeal_m);
  }
  const double expected = kN * p.glitch_probability;
  const double binomial_sd = std::sqrt(kN * p.glitch_probability * (1.0 - p.glitch_probability));
  EXPECT_NEAR(static_cast<double>(glitch_errors.size()), expected, 5.0 * binomial_sd);
  EXPECT_EQ(noise.glitches(), glitch_errors.size());
  // A glitched reading carries both errors: mean 0 + 2, variance 0.057^2 + 1.5^2.
  expect_moments(moments(glitch_errors), 2.0, std::hypot(0.057, 1.5));
  expect_moments(moments(plain_errors), 0.0, 0.057);
}

TEST(SonarNoise, PeriodicGlitchesComeEveryNthReading) {
  SonarNoiseParams p;
  p.glitch_period = 25;
  SonarNoise noise(p, 1);
  for (int i = 1; i <= 1000; ++i) EXPECT_EQ(noise.apply(kIdeal_m).glitch, i % 25 == 0) << "reading " << i;
  EXPECT_EQ(noise.glitches(), 40u);
}

TEST(SonarNoise, SameSeedSameReadingsOtherSeedOtherReadings) {
  SonarNoiseParams p;
  p.glitch_probability = 0.1;
  SonarNoise a(p, 123), b(p, 123), c(p, 124);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const NoisyRange ra = a.apply(10.0);
    const NoisyRange rb = b.apply(10.0);
    const NoisyRange rc = c.apply(10.0);
    EXPECT_EQ(ra.range_m, rb.range_m);
    EXPECT_EQ(ra.glitch, rb.glitch);
    differ += ra.range_m != rc.range_m;
  }
  EXPECT_GT(differ, 90);
}

TEST(SonarNoise, RangesNeverGoNegative) {
  SonarNoiseParams p;
  p.sigma_m = 1.0;
  SonarNoise noise(p, 5);
  for (int i = 0; i < 1000; ++i) EXPECT_GE(noise.apply(0.1).range_m, 0.0);
  EXPECT_GT(noise.clamped_count(), 0u);
}

TEST(SonarNoise, RejectsBadParameters) {
  SonarNoiseParams p;
  p.sigma_m = -1.0;
  EXPECT_THROW(SonarNoise(p, 0), std::invalid_argument);
  p = SonarNoiseParams{};
  p.glitch_period = 10;
  p.glitch_probability = 0.1;
  EXPECT_THROW(SonarNoise(p, 0), std::invalid_argument);
  p = SonarNoiseParams{};
  p.glitch_mean_m = -1.0;
  EXPECT_THROW(SonarNoise(p, 0), std::invalid_argument);
}

TEST(SonarNoise, ReadsItsParametersFromConfig) {
  const ConfigNode node = ConfigNode::load_string(
      "sigma_m: 0.1\nglitch_period: 50\nglitch_mean_m: 3\nglitch_sigma_m: 2\n", "noise.yaml");
  const SonarNoiseParams p = SonarNoiseParams::from_config(node);
  EXPECT_EQ(p.mean_m, 0.0);
  EXPECT_EQ(p.sigma_m, 0.1);
  EXPECT_EQ(p.glitch_period, 50);
  EXPECT_EQ(p.glitch_mean_m, 3.0);
  const ConfigNode both =
      ConfigNode::load_string("glitch_probability: 0.1\nglitch_period: 5\n", "noise.yaml");
  try {
    SonarNoiseParams::from_config(both);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "glitch_period");
    EXPECT_EQ(e.line(), 2);
  }
  const ConfigNode negative = ConfigNode::load_string("sigma_m: -0.1\n", "noise.yaml");
  EXPECT_THROW(SonarNoiseParams::from_config(negative), ConfigError);
}

}  // namespace
}  // namespace devre::world
