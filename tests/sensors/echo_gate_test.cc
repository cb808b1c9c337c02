// The echo gate (sensors/echo_gate.h) against the sonar's own noise model (world/sonar_noise.h):
// Table 1's error passes, multipath glitches are held back, real changes of range pass after
// `confirm` readings, closer echoes and echoes after a silence always pass, bad parameters refused.

#include "sensors/echo_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "world/sonar_noise.h"

namespace devre::sensors {
namespace {

TEST(EchoGate, TableOneNoiseAlwaysPasses) {
  world::SonarNoise noise(world::SonarNoiseParams{}, 11);  // Table 1: N(0, 0.057) m, no glitch
  EchoGate gate;
  for (int i = 0; i < 20000; ++i) {
    const double range = 4.0 + 0.5 * std::sin(0.01 * i);  // a wall at a slowly changing distance
    ASSERT_TRUE(gate.accept(0.1 * i, noise.apply(range).range_m)) << "reading " << i;
  }
  EXPECT_EQ(gate.held_back(), 0u);
  EXPECT_EQ(gate.passed(), 20000u);
}

TEST(EchoGate, MultipathGlitchesAreHeldBack) {
  world::SonarNoiseParams p;
  p.glitch_probability = 0.05;  // scenarios/virtual_dock.yaml
  world::SonarNoise noise(p, 12);
  EchoGate gate;
  int big = 0, big_passed = 0, clean = 0, clean_held = 0;
  for (int i = 0; i < 40000; ++i) {
    const double ideal = 4.0;
    const world::NoisyRange r = noise.apply(ideal);
    const bool passed = gate.accept(0.1 * i, r.range_m);
    if (!r.glitch) {
      ++clean;
      clean_held += !passed;
    } else if (r.range_m - ideal > 1.0) {
      ++big;
      big_passed += passed;
    }
  }
  std::printf("%d glitches over 1 m, %d passed; %d clean readings, %d held back\n", big, big_passed, clean,
              clean_held);
  // Expected about 40000 * 0.05 * P(N(1, 1) > 1) = 1000 glitches over 1 m.
  ASSERT_GT(big, 800);
  EXPECT_EQ(clean_held, 0);
  // A glitch passes only as the third suspect in a row, p^3 ~ 1e-4 per reading: 4 expected; 1% of
  // the big ones (10) is over twice that.
  EXPECT_LE(big_passed, big / 100);
}

TEST(EchoGate, ARealJumpPassesAtTheConfirmingReadingAndStays) {
  EchoGate gate(EchoGateParams{0.5, 5, 3, 5, 1.0});
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(gate.accept(0.1 * i, 4.0));
  EXPECT_FALSE(gate.accept(1.0, 9.0));  // the beam moves on to a farther wall
  EXPECT_FALSE(gate.accept(1.1, 9.0));
  EXPECT_TRUE(gate.accept(1.2, 9.0));  // the third in a row: a real change
  EXPECT_TRUE(gate.accept(1.3, 9.05));
  EXPECT_TRUE(gate.accept(1.4, 8.95));
  EXPECT_EQ(gate.held_back(), 2u);
  // A suspect between two good readings does not count towards the next change.
  EXPECT_FALSE(gate.accept(1.5, 11.0));
  EXPECT_TRUE(gate.accept(1.6, 9.0));
  EXPECT_FALSE(gate.accept(1.7, 11.0));
  EXPECT_FALSE(gate.accept(1.8, 11.0));
  EXPECT_TRUE(gate.accept(1.9, 11.0));
}

TEST(EchoGate, SuspectsThatDisagreeAreNoRealChange) {
  EchoGate gate(EchoGateParams{0.5, 5, 3, 5, 1.0});
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(gate.accept(0.1 * i, 4.0));
  // Three suspects in a row, but scattered as glitches are: none is taken as a new surface.
  EXPECT_FALSE(gate.accept(0.5, 5.2));
  EXPECT_FALSE(gate.accept(0.6, 6.4));
  EXPECT_FALSE(gate.accept(0.7, 5.0));
  EXPECT_FALSE(gate.accept(0.8, 7.1));
  EXPECT_TRUE(gate.accept(0.9, 4.02));  // the wall is still there
  EXPECT_EQ(gate.held_back(), 4u);
}

TEST(EchoGate, AScatteredSurfaceIsNotSilencedForLong) {
  EchoGate gate(EchoGateParams{0.5, 5, 3, 5, 1.0});
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(gate.accept(0.1 * i, 4.0));
  // The bottom at a grazing angle: far, and never twice the same.
  const double scattered[] = {9.0, 12.0, 8.0, 14.0, 10.0, 13.5};
  int held = 0;
  for (int i = 0; i < 4; ++i) held += !gate.accept(0.5 + 0.1 * i, scattered[i]);
  EXPECT_EQ(held, 4);
  EXPECT_TRUE(gate.accept(0.9, scattered[4]));  // the fifth in a row passes
  EXPECT_TRUE(gate.accept(1.0, 9.9));           // and the window is the new surface now
}

TEST(EchoGate, CloserEchoesAndEchoesAfterASilencePass) {
  EchoGate gate;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(gate.accept(0.1 * i, 8.0));
  EXPECT_TRUE(gate.accept(0.5, 2.0));  // an obstacle coming closer is never held back
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(gate.accept(0.6 + 0.1 * i, 2.0));
  EXPECT_FALSE(gate.accept(1.1, 6.0));
  EXPECT_TRUE(gate.accept(2.5, 6.0));  // 1.4 s later: a new surface, the window restarts
}

TEST(EchoGate, BadParametersAreRefused) {
  EXPECT_THROW(EchoGate(EchoGateParams{0.0, 5, 3, 5, 1.0}), std::invalid_argument);
  EXPECT_THROW(EchoGate(EchoGateParams{NAN, 5, 3, 5, 1.0}), std::invalid_argument);
  EXPECT_THROW(EchoGate(EchoGateParams{0.5, 0, 3, 5, 1.0}), std::invalid_argument);
  EXPECT_THROW(EchoGate(EchoGateParams{0.5, 5, 0, 5, 1.0}), std::invalid_argument);
  EXPECT_THROW(EchoGate(EchoGateParams{0.5, 5, 3, 5, -1.0}), std::invalid_argument);
  EXPECT_THROW(EchoGate(EchoGateParams{0.5, 5, 3, 0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace devre::sensors
