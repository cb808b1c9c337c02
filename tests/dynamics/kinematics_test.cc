// Kinematics of eq. 4: R orthonormal, T^-1 against numerical differentiation of R, the pitch guard,
// the pose normalisation.

#include "dynamics/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "devre/units.h"

namespace devre::dynamics {
namespace {


Eigen::Vector3d vee(const Eigen::Matrix3d& s) {
  return {s(2, 1), s(0, 2), s(1, 0)};
}

TEST(Kinematics, SkewIsTheCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Kinematics, RotationIsOrthonormalWithUnitDeterminant) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d theta(angle(rng), 0.5 * angle(rng), angle(rng));
    const Eigen::Matrix3d r = rotation_E_from_G(theta);
    // Each entry is a short product of sines and cosines: rounding is a few ulp.
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
}

TEST(Kinematics, RotationIsZyx) {
  // Yaw alone turns body x (forward) towards east for psi = +90 deg.
  const Eigen::Matrix3d r = rotation_E_from_G({0.0, 0.0, 0.5 * kPi});
  EXPECT_LT((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // Pitch up (+theta) lifts the nose: body x gets a negative (upward) z component in {E}.
  EXPECT_LT((rotation_E_from_G({0.0, 0.3, 0.0}) * Eigen::Vector3d::UnitX()).z(), 0.0);
  // Roll to starboard (+phi) lowers the starboard side: body y gets a positive z in {E}.
  EXPECT_GT((rotation_E_from_G({0.3, 0.0, 0.0}) * Eigen::Vector3d::UnitY()).z(), 0.0);
}

// Along Theta(t) = Theta0 + Theta_dot t, the body angular velocity is omega = vee(R^T R_dot)
// (R_dot = R S(omega)); T^-1 must map it back to Theta_dot.
TEST(Kinematics, EulerRateTransformMatchesNumericalDifferentiationOfR) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  // Central differences: truncation h^2/6 |R'''| ~ 2e-11, rounding eps/h ~ 2e-11; T^-1 amplifies
  // by at most 1/cos(60 deg) = 2 here. 1e-8 leaves a wide margin above both.
  const double h = 1e-5;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d theta0(angle(rng), angle(rng) / 3.0, angle(rng));  // |theta| < 60 deg
    const Eigen::Vector3d theta_dot(rate(rng), rate(rng), rate(rng));
    const Eigen::Matrix3d r = rotation_E_from_G(theta0);
    const Eigen::Matrix3d r_dot =
        (rotation_E_from_G(theta0 + h * theta_dot) - rotation_E_from_G(theta0 - h * theta_dot)) / (2.0 * h);
    const Eigen::Matrix3d s = r.transpose() * r_dot;
    EXPECT_LT((s + s.transpose()).cwiseAbs().maxCoeff(), 1e-8) << "R^T R_dot must be skew";
    const Eigen::Vector3d omega_G = vee(s);
    bool guarded = true;
    EXPECT_LT((euler_rate_transform(theta0, &guarded) * omega_G - theta_dot).norm(), 1e-8);
    EXPECT_FALSE(guarded);
  }
}

TEST(Kinematics, PoseRateIsEquation4) {
  Vector6d eta, nu;
  eta << 1.0, 2.0, 3.0, 0.2, -0.3, 1.0;
  nu << 0.5, -0.2, 0.1, 0.05, 0.02, -0.1;
  const Vector6d d = pose_rate(eta, nu);
  EXPECT_LT((d.head<3>() - rotation_E_from_G(eta.tail<3>()) * nu.head<3>()).norm(), 1e-15);
  EXPECT_LT((d.tail<3>() - euler_rate_transform(eta.tail<3>()) * nu.tail<3>()).norm(), 1e-15);
}

TEST(Kinematics, PitchGuardBoundsTheEulerRatesNear90Degrees) {
  bool guarded = false;
  // 1e-4 rad from the pole: cos = 1e-4 < kMinCosPitch, the guard replaces it.
  const Eigen::Matrix3d t = euler_rate_transform({0.3, 0.5 * kPi - 1e-4, 0.0}, &guarded);
  EXPECT_TRUE(guarded);
  EXPECT_TRUE(t.allFinite());
  EXPECT_LE(t.cwiseAbs().maxCoeff(), 1.0 / kMinCosPitch);
  // Exactly at the pole, too (cos(pi/2) = 6e-17 in floating point).
  EXPECT_TRUE(euler_rate_transform({0.3, 0.5 * kPi, 0.0}, &guarded).allFinite());
  EXPECT_TRUE(guarded);
  // 0.01 rad from the pole: cos = 0.01, untouched.
  euler_rate_transform({0.3, 0.5 * kPi - 0.01, 0.0}, &guarded);
  EXPECT_FALSE(guarded);
}

TEST(Kinematics, NormalizePoseKeepsTheAttitude) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  for (int i = 0; i < 1000; ++i) {
    Vector6d eta;
    eta << 1.0, -2.0, 3.0, angle(rng), angle(rng), angle(rng);
    const Vector6d n = normalize_pose(eta);
    EXPECT_EQ(n.head<3>(), eta.head<3>());
    EXPECT_GE(n(3), -kPi);
    EXPECT_LT(n(3), kPi);
    EXPECT_GE(n(4), -0.5 * kPi);
    EXPECT_LE(n(4), 0.5 * kPi);
    EXPECT_GE(n(5), -kPi);
    EXPECT_LT(n(5), kPi);
    // Angles up to 10 rad: the wrap subtracts multiples of 2 pi, rounding ~1e-15 per entry.
    EXPECT_LT((rotation_E_from_G(n.tail<3>()) - rotation_E_from_G(eta.tail<3>())).cwiseAbs().maxCoeff(),
              1e-13);
  }
  // An attitude already in range is returned bit for bit.
  Vector6d eta;
  eta << 0.0, 0.0, 0.0, 0.1, -0.2, 3.0;
  EXPECT_EQ(normalize_pose(eta), eta);
}

TEST(Kinematics, LinearAccelerationIncludesTheCentripetalTerm) {
  // Steady turn to starboard at u = 1 m/s, r = 0.2 rad/s: the body accelerates towards starboard
  // at u r = 0.2 m/s^2 although nu_dot = 0.
  Vector6d nu = Vector6d::Zero();
  nu(0) = 1.0;
  nu(5) = 0.2;
  const Eigen::Vector3d a = linear_acceleration_G(nu, Vector6d::Zero());
  EXPECT_LT((a - Eigen::Vector3d(0.0, 0.2, 0.0)).norm(), 1e-15);
}

}  // namespace
}  // namespace devre::dynamics
