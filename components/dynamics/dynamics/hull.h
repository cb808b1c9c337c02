#pragma once
// The hull as the world sees it: the vehicle file's envelope box (dimensions_m, centred on the
// origin of {G}), posed in {E}. Used by the dynamics (its hull against the terrain and against
// the other vehicles of a fleet) and by the sonar (the other vehicles' hulls in its cone). No DDS.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "dynamics/kinematics.h"

namespace devre::dynamics {

class HullBox {
 public:
  explicit HullBox(const Eigen::Vector3d& dimensions_m);

  // The points that stand for the hull in {G}: its 8 corners and 6 face centres.
  const std::vector<Eigen::Vector3d>& points_G_m() const { return points_G_m_; }
  // The same at pose `eta` in {E}.
  std::vector<Eigen::Vector3d> points_E_m(const Vector6d& eta) const;
  // True if `p_E` is inside this box posed at `eta` (on its faces counts as inside).
  bool contains(const Vector6d& eta, const Eigen::Vector3d& p_E) const;
  // True if any of `other`'s hull points at `eta_other` is inside this box at `eta`, or any of
  // this box's points inside `other`'s: two hulls touching.
  bool touches(const Vector6d& eta, const HullBox& other, const Vector6d& eta_other) const;
  // Where the ray p + t d (d a unit vector in {E}, t >= 0) enters this box at `eta`: t [m], or
  // nullopt when it misses it (a ray starting inside enters at t = 0).
  std::optional<double> ray_entry(const Vector6d& eta, const Eigen::Vector3d& p_E, const Eigen::Vector3d& d_E) const;
  const Eigen::Vector3d& half_m() const { return half_m_; }

 private:
  Eigen::Vector3d half_m_;
  std::vector<Eigen::Vector3d> points_G_m_;
};

}  // namespace devre::dynamics
