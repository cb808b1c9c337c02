#include "dynamics/kinematics.h"

#include <cmath>

#include "devre/units.h"

namespace devre::dynamics {
namespace {

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return s;
}

Eigen::Matrix3d rotation_E_from_G(const Eigen::Vector3d& theta_rad) {
  return AttitudeTrig(theta_rad).rotation_E_from_G();
}

Eigen::Matrix3d euler_rate_transform(const Eigen::Vector3d& theta_rad, bool* guarded) {
  return AttitudeTrig(theta_rad).euler_rate_transform(guarded);
}

Vector6d pose_rate(const Vector6d& eta, const Vector6d& nu, bool* guarded) {
  return AttitudeTrig(eta.tail<3>()).pose_rate(nu, guarded);  // eq. 4
}

Vector6d normalize_pose(const Vector6d& eta) {
  Vector6d out = eta;
  double phi = eta(3), theta = wrap_pi_rad(eta(4)), psi = eta(5);
  if (theta > 0.5 * kPi) {
    theta = kPi - theta;
    phi += kPi;
    psi += kPi;
  } else if (theta < -0.5 * kPi) {
    theta = -kPi - theta;
    phi += kPi;
    psi += kPi;
  }
  out(3) = wrap_pi_rad(phi);
  out(4) = theta;
  out(5) = wrap_pi_rad(psi);
  return out;
}

Eigen::Vector3d linear_acceleration_G(const Vector6d& nu, const Vector6d& nu_dot) {
  const Eigen::Vector3d v = nu.head<3>();
  const Eigen::Vector3d w = nu.tail<3>();
  return nu_dot.head<3>() + w.cross(v);
}

}  // namespace devre::dynamics
