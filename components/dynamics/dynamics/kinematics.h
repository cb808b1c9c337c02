#pragma once
// Kinematics of eq. 4: the rate of the pose eta = (x, y, z, phi, theta, psi) in {E} from the body
// velocity nu = (u, v, w, p, q, r) in {G}.
//
// Frames: {E} north-east-down (z = depth, m), {G} x forward, y starboard, z down. Attitude
// Theta = (phi, theta, psi) = roll, pitch, yaw in rad, ZYX convention: R = Rz(psi) Ry(theta) Rx(phi)
// takes {G} components to {E} components (the paper's ^E R_G).
//
// Pitch singularity: T(Theta)^-1 contains tan(theta) and 1/cos(theta), which are unbounded at
// theta = +/-90 deg (gimbal lock: roll and yaw rates are not defined there). The Euler rates are
// then computed with cos(theta) replaced by +/-kMinCosPitch (same sign), which bounds the roll and
// yaw rates to |omega| / kMinCosPitch, and the call reports that the guard was used so the model
// can count it. The translational part and nu itself never depend on T^-1, so the guard only
// affects the roll/yaw angles while |theta| is within ~0.057 deg of 90 deg.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "dynamics/vehicle_params.h"

namespace devre::dynamics {

// |cos(theta)| floor in T^-1: cos(90 deg - 0.0573 deg) = 1e-3, Euler-rate gain at most 1000.
inline constexpr double kMinCosPitch = 1e-3;

// sin and cos of the attitude angles and the entries of R, computed once and shared by R, T^-1
// and the restoring forces (the trigonometry is most of the cost of one evaluation of eq. 2 and 4).
// Written out in scalars: this is the inner loop of the model.
struct AttitudeTrig {
  explicit AttitudeTrig(const Eigen::Vector3d& theta_rad)
      : sphi(std::sin(theta_rad.x())),
        cphi(std::cos(theta_rad.x())),
        sth(std::sin(theta_rad.y())),
        cth(std::cos(theta_rad.y())),
        spsi(std::sin(theta_rad.z())),
        cpsi(std::cos(theta_rad.z())),
        r{{cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth},
          {spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi},
          {-sth, cth * sphi, cth * cphi}} {}

  // ^E R_G = Rz(psi) Ry(theta) Rx(phi).
  Eigen::Matrix3d rotation_E_from_G() const {
    Eigen::Matrix3d m;
    m << r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2];
    return m;
  }
  // 1 / cos(theta), with |cos(theta)| floored at kMinCosPitch (same sign); sets *guarded (if given)
  // when the floor was used.
  double inverse_cos_pitch(bool* guarded) const {
    const bool hit = std::abs(cth) < kMinCosPitch;
    if (guarded != nullptr) *guarded = hit;
    return 1.0 / (hit ? std::copysign(kMinCosPitch, cth) : cth);
  }
  // T(Theta)^-1 with the pitch guard.
  Eigen::Matrix3d euler_rate_transform(bool* guarded) const {
    const double inv_c = inverse_cos_pitch(guarded);
    const double t = sth * inv_c;
    Eigen::Matrix3d m;
    m << 1.0, sphi * t, cphi * t,  //
        0.0, cphi, -sphi,          //
        0.0, sphi * inv_c, cphi * inv_c;
    return m;
  }
  // eq. 4 for this attitude: [R nu1; T^-1 nu2], the pitch guard as above.
  Vector6d pose_rate(const Vector6d& nu, bool* guarded) const {
    const double inv_c = inverse_cos_pitch(guarded);
    const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), rr = nu(5);
    const double qr = sphi * q + cphi * rr;  // shared by the roll and yaw rates
    Vector6d d;
    d << r[0][0] * u + r[0][1] * v + r[0][2] * w,  //
        r[1][0] * u + r[1][1] * v + r[1][2] * w,   //
        r[2][0] * u + r[2][1] * v + r[2][2] * w,   //
        p + qr * sth * inv_c,                      //
        cphi * q - sphi * rr,                      //
        qr * inv_c;
    return d;
  }
  // R^T a: an {E} vector in {G} components.
  Eigen::Vector3d to_G(const Eigen::Vector3d& a_E) const {
    return {r[0][0] * a_E.x() + r[1][0] * a_E.y() + r[2][0] * a_E.z(),
            r[0][1] * a_E.x() + r[1][1] * a_E.y() + r[2][1] * a_E.z(),
            r[0][2] * a_E.x() + r[1][2] * a_E.y() + r[2][2] * a_E.z()};
  }
  // R^T e_z: the direction of gravity (down) in {G}.
  Eigen::Vector3d down_G() const { return {r[2][0], r[2][1], r[2][2]}; }

  double sphi, cphi, sth, cth, spsi, cpsi;
  double r[3][3];  // ^E R_G, row major
};

// S(a) with S(a) b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

// ^E R_G(Theta), Theta = (phi, theta, psi).
Eigen::Matrix3d rotation_E_from_G(const Eigen::Vector3d& theta_rad);

// T(Theta)^-1 of eq. 4: Theta_dot = T^-1 omega_G. Sets *guarded (if given) when |cos(theta)| was
// below kMinCosPitch and was replaced by it.
Eigen::Matrix3d euler_rate_transform(const Eigen::Vector3d& theta_rad, bool* guarded = nullptr);

// eq. 4: eta_dot = [R nu1; T^-1 nu2].
Vector6d pose_rate(const Vector6d& eta, const Vector6d& nu, bool* guarded = nullptr);

// The same attitude with theta in [-pi/2, pi/2] and phi, psi in [-pi, pi): (phi, theta, psi) and
// (phi + pi, pi - theta, psi + pi) give the same R. Position is unchanged.
Vector6d normalize_pose(const Vector6d& eta);

// The acceleration of the origin of {G} relative to {E}, in {G} components: v_dot + omega x v.
// (nu_dot itself, the paper's acceleration vector, is the rate of the {G} components.)
Eigen::Vector3d linear_acceleration_G(const Vector6d& nu, const Vector6d& nu_dot);

}  // namespace devre::dynamics
