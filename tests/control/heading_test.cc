// The heading loop end to end, in lockstep (tests/data/scenarios/heading_leg.yaml, the
// virtual_dock course without the world): the devre executable runs the scenario with track_log,
// and the test reads track.csv (navigation, truth from sim/state, set point, at 20 Hz).
//
// - The estimate does not lag: where the heading moves (the 90 deg step, the first turn) the lag
//   that best aligns the navigation heading with the truth is within 0.1 s.
// - The straight leg at 1.2 m/s and 3 m, 20 to 60 s (the turn from north to 45 deg is over by
//   then): the navigation heading's error against the truth at the same stamp has sd <= 1.5 deg; the true
//   heading's sd about its set point is <= 1.0 deg, and no oscillation stands out: no Fourier
//   component of the true heading's error above 0.1 Hz exceeds 0.5 deg of amplitude (the wag of
//   0.43 Hz the constant-rate filter caused had about 3.8 deg).
// - A 90 deg step at 60 s (45 -> 135 deg, at speed): overshoot and settling within the bounds of
//   docs/CONTROL.md (derived from the loop's design), no limit cycle after it (from 80 s to the
//   end the same sd and spectrum bounds as the straight leg).
//
// The thresholds are far from what the run gives (printed), because sensor noise is seeded but
// a change of the controller or the filter moves them; the figures are in docs/CONTROL.md.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "devre/units.h"
#include "process.h"
#include "stats.h"

namespace devre {
namespace {

struct Sample {
  double t, nav, truth, setpoint, nav_rate, true_rate;  // deg, deg/s
};


std::vector<Sample> read_track(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) names.push_back(f);
  }
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t t = col("t_s"), nav = col("nav_heading_deg"), truth = col("true_heading_deg"),
                    sp = col("setpoint_heading_deg"), nav_rate = col("nav_yaw_rate_degps"),
                    true_rate = col("true_yaw_rate_degps");
  std::vector<Sample> out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    f.resize(names.size());
    if (f[truth].empty() || f[sp].empty() || f[true_rate].empty()) continue;
    out.push_back({std::stod(f[t]), std::stod(f[nav]), std::stod(f[truth]), std::stod(f[sp]), std::stod(f[nav_rate]),
                   std::stod(f[true_rate])});
  }
  // Unwrap the truth so that it can be interpolated across 0/360.
  for (std::size_t i = 1; i < out.size(); ++i) out[i].truth = out[i - 1].truth + wrap_180_deg(out[i].truth - out[i - 1].truth);
  return out;
}

double truth_at(const std::vector<Sample>& s, double t) {
  if (t <= s.front().t) return s.front().truth;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i].t >= t) {
      const double f = (t - s[i - 1].t) / (s[i].t - s[i - 1].t);
      return s[i - 1].truth + f * (s[i].truth - s[i - 1].truth);
    }
  }
  return s.back().truth;
}

double sd(const std::vector<double>& e) { return test::stats(e).sigma; }

// The largest amplitude of a Fourier component above f_min of a series sampled every dt.
double peak_amplitude(const std::vector<double>& e, double dt, double f_min, double* f_peak) {
  const std::size_t n = e.size();
  double mean = 0;
  for (double x : e) mean += x;
  mean /= static_cast<double>(n);
  double best = 0;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    const double f = static_cast<double>(k) / (static_cast<double>(n) * dt);
    if (f < f_min) continue;
    std::complex<double> c = 0;
    for (std::size_t i = 0; i < n; ++i) c += (e[i] - mean) * std::polar(1.0, -2 * M_PI * k * i / static_cast<double>(n));
    const double a = 2.0 * std::abs(c) / static_cast<double>(n);
    if (a > best) {
      best = a;
      *f_peak = f;
    }
  }
  return best;
}

std::vector<Sample> between(const std::vector<Sample>& all, double from, double to) {
  std::vector<Sample> w;
  for (const auto& x : all) {
    if (x.t >= from && x.t < to) w.push_back(x);
  }
  return w;
}

class HeadingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::filesystem::path(std::filesystem::current_path() / "out/heading_leg");
    std::filesystem::remove_all(*out_);
    const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/heading_leg.yaml",
                              "--domain", test::domain(), "--clock", "lockstep"},
                             std::chrono::seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    track_ = new std::vector<Sample>(read_track(*out_ / "track.csv"));
  }
  static void TearDownTestSuite() {
    delete track_;
    delete out_;
  }
  static std::filesystem::path* out_;
  static std::vector<Sample>* track_;
};
std::filesystem::path* HeadingTest::out_ = nullptr;
std::vector<Sample>* HeadingTest::track_ = nullptr;

void expect_steady(const std::vector<Sample>& w, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_GT(w.size(), 300u);
  std::vector<double> err;
  for (const auto& x : w) err.push_back(wrap_180_deg(x.truth - x.setpoint));
  double f_peak = 0;
  const double amp = peak_amplitude(err, 0.05, 0.1, &f_peak);
  const double s = sd(err);
  std::printf("%s: true heading sd about the set point %.2f deg, largest component %.2f deg at %.2f Hz\n", what, s, amp, f_peak);
  EXPECT_LE(s, 1.0);
  EXPECT_LE(amp, 0.5) << "at " << f_peak << " Hz";
}

// The lag, by 0.01 s over +/- 1 s, that best aligns navigation with the truth over [from, to).
double best_lag(const std::vector<Sample>& track, double from, double to, double* best_sd) {
  const auto w = between(track, from, to);
  double lag_best = 0;
  *best_sd = 1e9;
  for (int k = -100; k <= 100; ++k) {
    const double lag = 0.01 * k;
    std::vector<double> e;
    for (const auto& x : w) e.push_back(wrap_180_deg(x.nav - truth_at(track, x.t - lag)));
    const double s = sd(e);
    if (s < *best_sd) {
      *best_sd = s;
      lag_best = lag;
    }
  }
  return lag_best;
}

// The lag, in samples of the track (0.05 s) over +/- 1 s, at which the navigation yaw rate
// correlates best with the true yaw rate over [from, to), and that correlation.
double best_rate_lag(const std::vector<Sample>& track, double from, double to, double* best_corr) {
  const auto w = between(track, from, to);
  const std::ptrdiff_t first = std::find_if(track.begin(), track.end(), [&](const Sample& x) { return x.t >= from; }) -
                               track.begin();
  double lag_best = 0;
  *best_corr = -2;
  for (int k = -20; k <= 20; ++k) {
    std::vector<double> a, b;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::ptrdiff_t j = first + static_cast<std::ptrdiff_t>(i) - k;  // the truth k samples earlier
      if (j < 0 || j >= static_cast<std::ptrdiff_t>(track.size())) continue;
      a.push_back(w[i].nav_rate);
      b.push_back(track[static_cast<std::size_t>(j)].true_rate);
    }
    const auto sa = test::stats(a), sb = test::stats(b);
    double c = 0;
    for (std::size_t i = 0; i < a.size(); ++i) c += (a[i] - sa.mean) * (b[i] - sb.mean);
    c /= static_cast<double>(a.size() - 1) * sa.sigma * sb.sigma;
    if (c > *best_corr) {
      *best_corr = c;
      lag_best = 0.05 * k;
    }
  }
  return lag_best;
}

TEST_F(HeadingTest, TheEstimateDoesNotLagTheVehicle) {
  // Where the heading moves (the first seconds of the 90 deg step at speed, and the turn from
  // north at the start), the best-aligning lag is the estimator's.
  double s = 0;
  const double step_lag = best_lag(*track_, 60.0, 75.0, &s);
  std::printf("90 deg step: best lag %.2f s (sd %.2f deg)\n", step_lag, s);
  EXPECT_LE(std::abs(step_lag), 0.1);
  const double turn_lag = best_lag(*track_, 5.0, 15.0, &s);
  std::printf("first turn: best lag %.2f s (sd %.2f deg)\n", turn_lag, s);
  EXPECT_LE(std::abs(turn_lag), 0.1);
  // On the straight leg the true heading moves by less (0.3 deg sd) than the estimate's own
  // error, and what moves it is the loop reacting to that error about a second later; the
  // best-aligning lag there measures the loop, not the filter. What holds: no lag improves the
  // alignment by more than 0.15 deg of sd over none.
  double leg_sd = 0;
  const double leg_lag = best_lag(*track_, 20.0, 60.0, &leg_sd);
  std::vector<double> same_stamp;
  for (const auto& x : between(*track_, 20.0, 60.0)) same_stamp.push_back(wrap_180_deg(x.nav - x.truth));
  std::printf("straight leg: best lag %.2f s (sd %.2f deg); at the same stamp sd %.2f deg\n", leg_lag, leg_sd,
              sd(same_stamp));
  EXPECT_LE(sd(same_stamp) - leg_sd, 0.15);
  // What the loop does to the vehicle on the leg, the estimate has at once: the navigation yaw
  // rate follows the true one with no lag (the commanded moments through the model), though the
  // heading's slow error is what the loop answers a second later.
  double corr = 0;
  const double rate_lag = best_rate_lag(*track_, 20.0, 60.0, &corr);
  std::printf("straight leg: yaw rate best aligned at %.2f s, correlation %.3f\n", rate_lag, corr);
  EXPECT_LE(std::abs(rate_lag), 0.05);
  EXPECT_GE(corr, 0.9);
}

TEST_F(HeadingTest, OnTheStraightLegTheEstimateIsCloseAndTheVehicleHoldsItsHeading) {
  const auto leg = between(*track_, 20.0, 60.0);
  ASSERT_GT(leg.size(), 700u) << "20 Hz for 40 s";
  std::vector<double> same_stamp;
  for (const auto& x : leg) same_stamp.push_back(wrap_180_deg(x.nav - x.truth));
  EXPECT_LE(sd(same_stamp), 1.5);
  expect_steady(leg, "straight leg");
}

TEST_F(HeadingTest, ANinetyDegreeStepSettlesWithoutOvershootOrLimitCycle) {
  const auto step = between(*track_, 60.0, 100.0);
  ASSERT_GT(step.size(), 700u);
  double overshoot = 0, settle = 0;
  for (const auto& x : step) {
    const double e = wrap_180_deg(x.truth - 135.0);
    overshoot = std::max(overshoot, e);  // past 135 deg, the way it turned
    if (std::abs(e) > 2.0) settle = x.t - 60.0;
  }
  std::printf("90 deg step: overshoot %.2f deg, within 2 deg after %.2f s\n", overshoot, settle);
  EXPECT_LE(overshoot, 2.0);
  EXPECT_LE(settle, 12.0);
  expect_steady(between(*track_, 80.0, 100.0), "after the step");
}

}  // namespace
}  // namespace devre
