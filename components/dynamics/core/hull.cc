#include "dynamics/hull.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace devre::dynamics {

HullBox::HullBox(const Eigen::Vector3d& dimensions_m) : half_m_(0.5 * dimensions_m) {
  for (int i = 0; i < 8; ++i) {
    points_G_m_.emplace_back(i & 1 ? half_m_.x() : -half_m_.x(), i & 2 ? half_m_.y() : -half_m_.y(),
                             i & 4 ? half_m_.z() : -half_m_.z());
  }
  for (int a = 0; a < 3; ++a) {
    for (const double side : {-1.0, 1.0}) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      c(a) = side * half_m_(a);
      points_G_m_.push_back(c);
    }
  }
}

std::vector<Eigen::Vector3d> HullBox::points_E_m(const Vector6d& eta) const {
  const Eigen::Matrix3d r = rotation_E_from_G(eta.tail<3>());
  std::vector<Eigen::Vector3d> out;
  out.reserve(points_G_m_.size());
  for (const auto& p : points_G_m_) out.push_back(eta.head<3>() + r * p);
  return out;
}

bool HullBox::contains(const Vector6d& eta, const Eigen::Vector3d& p_E) const {
  const Eigen::Vector3d p_G = rotation_E_from_G(eta.tail<3>()).transpose() * (p_E - eta.head<3>());
  return (p_G.cwiseAbs() - half_m_).maxCoeff() <= 1e-12;
}

bool HullBox::touches(const Vector6d& eta, const HullBox& other, const Vector6d& eta_other) const {
  // Far apart: no need to look at the points.
  if ((eta.head<3>() - eta_other.head<3>()).norm() > half_m_.norm() + other.half_m_.norm()) return false;
  for (const auto& p : other.points_E_m(eta_other)) {
    if (contains(eta, p)) return true;
  }
  for (const auto& p : points_E_m(eta)) {
    if (other.contains(eta_other, p)) return true;
  }
  return false;
}

std::optional<double> HullBox::ray_entry(const Vector6d& eta, const Eigen::Vector3d& p_E,
                                         const Eigen::Vector3d& d_E) const {
  // The slab method in the box's own frame.
  const Eigen::Matrix3d rt = rotation_E_from_G(eta.tail<3>()).transpose();
  const Eigen::Vector3d o = rt * (p_E - eta.head<3>());
  const Eigen::Vector3d d = rt * d_E;
  double enter = 0.0, leave = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d(a)) < 1e-15) {
      if (std::abs(o(a)) > half_m_(a)) return std::nullopt;  // parallel to the slab, outside it
      continue;
    }
    double t0 = (-half_m_(a) - o(a)) / d(a), t1 = (half_m_(a) - o(a)) / d(a);
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
    if (enter > leave) return std::nullopt;
  }
  return enter;
}

}  // namespace devre::dynamics
