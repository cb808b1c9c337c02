#include "reactive/wall_tracker.h"

#include <cmath>

#include "devre/units.h"

namespace devre::reactive_core {
namespace {


}  // namespace


Point2 hit_point(double x_m, double y_m, double heading_deg, double mount_x_m, double mount_y_m, double axis_x,
                 double axis_y, double range_m) {
  const double norm = std::hypot(axis_x, axis_y);
  const double ax = norm > 0 ? axis_x / norm : 1.0, ay = norm > 0 ? axis_y / norm : 0.0;
  const double bx = mount_x_m + range_m * ax, by = mount_y_m + range_m * ay;  // in {G}, horizontal
  const double c = std::cos(deg_to_rad(heading_deg)), s = std::sin(deg_to_rad(heading_deg));
  return {x_m + c * bx - s * by, y_m + s * bx + c * by};  // {E}: x north, y east, heading clockwise
}

WallTracker::WallTracker(int side, double window_s) { reset(side, window_s); }

void WallTracker::reset(int side, double window_s) {
  side_ = side >= 0 ? 1 : -1;
  window_s_ = window_s;
  hits_.clear();
  last_hit_.reset();
  echo_now_ = false;
  last_echo_t_s_ = -1e18;
}

void WallTracker::expire(double t_s) {
  while (!hits_.empty() && hits_.front().t_s < t_s - window_s_) hits_.pop_front();
}

void WallTracker::add_echo(double t_s, Point2 hit) {
  if (t_s - last_echo_t_s_ > kGap_s) hits_.clear();  // a new wall: do not fit across the gap
  hits_.push_back({t_s, hit});
  last_hit_ = hits_.back();
  last_echo_t_s_ = t_s;
  echo_now_ = true;
  expire(t_s);
}

void WallTracker::add_no_echo(double t_s) {
  echo_now_ = false;
  expire(t_s);
}

WallTracker::Wall WallTracker::from_line(Point2 c, double tx, double ty, double x_m, double y_m,
                                         double heading_deg) const {
  // n = right of t (t rotated clockwise, {E} x north y east): the wall must lie on the vehicle's
  // `side` of the direction t, i.e. side * (c - v) . n > 0; flip t when it does not.
  double nx = -ty, ny = tx;
  const double dot = (c.x_m - x_m) * nx + (c.y_m - y_m) * ny;
  if (side_ * dot < 0) {
    tx = -tx, ty = -ty, nx = -nx, ny = -ny;
  }
  Wall w;
  w.distance_m = std::abs((c.x_m - x_m) * nx + (c.y_m - y_m) * ny);
  w.direction_deg = rad_to_deg(std::atan2(ty, tx));
  w.angle_deg = side_ * wrap_180_deg(heading_deg - w.direction_deg);
  return w;
}

std::optional<WallTracker::Wall> WallTracker::wall(double x_m, double y_m, double heading_deg) const {
  if (!last_hit_) return std::nullopt;
  if (echo_now_ && hits_.size() >= kMinPoints) {
    // Total least squares: the line through the centroid along the principal axis.
    double mx = 0, my = 0;
    for (const auto& h : hits_) mx += h.p.x_m, my += h.p.y_m;
    mx /= static_cast<double>(hits_.size());
    my /= static_cast<double>(hits_.size());
    double sxx = 0, syy = 0, sxy = 0;
    for (const auto& h : hits_) {
      const double dx = h.p.x_m - mx, dy = h.p.y_m - my;
      sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
    }
    if (sxx + syy > 0.25 * 0.25 * static_cast<double>(hits_.size()) / 4.0) {  // spread over ~0.5 m at least
      const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
      return from_line({mx, my}, std::cos(theta), std::sin(theta), x_m, y_m, heading_deg);
    }
  }
  // Corner mode: the tangent through the last hit point, perpendicular to the line of sight.
  const Point2 p = last_hit_->p;
  const double dx = p.x_m - x_m, dy = p.y_m - y_m, d = std::hypot(dx, dy);
  if (d < 1e-9) return std::nullopt;
  Wall w = from_line(p, dy / d, -dx / d, x_m, y_m, heading_deg);
  w.corner = true;
  return w;
}

}  // namespace devre::reactive_core
