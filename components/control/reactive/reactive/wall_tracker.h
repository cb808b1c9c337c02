#pragma once
// The wall a wall-following behaviour follows, estimated from the side sonar's echoes. No DDS.
//
// Each echo of the side transducer is a hit point in {E} (navigation position + heading + the
// transducer's mount and axis + the range along the axis). The wall is the straight line fitted
// (total least squares) through the hit points of the last window_s seconds: a wall does not move,
// so the fit gives its direction and the vehicle's distance to it without the delay a range
// derivative would have, and the sonar's noise (0.057 m) averages out over the window. When the
// echoes stop (the end of a wall: a convex corner), the last hit point is the corner and the wall
// is the tangent, through it, of the circle about it: following that tangent at the standoff goes
// round the corner on a circle. Echoes after a gap (a new wall) start a new fit.

#include <cstdint>
#include <deque>
#include <optional>

namespace devre::reactive_core {

struct Point2 {
  double x_m = 0, y_m = 0;
};

class WallTracker {
 public:
  // side +1: the wall is on starboard, -1: on port.
  explicit WallTracker(int side = 1, double window_s = 3.0);
  void reset(int side, double window_s);

  // One reading of the side transducer at t_s: an echo at `hit` in {E}, or none.
  void add_echo(double t_s, Point2 hit);
  void add_no_echo(double t_s);

  struct Wall {
    double distance_m = 0;   // from the vehicle's centre to the wall
    double angle_deg = 0;    // heading relative to the wall, positive: closing on it
    double direction_deg = 0;  // the wall's direction in {E} (the way the vehicle follows it)
    bool corner = false;     // going round the last hit point (no echo now, or a new wall not yet fitted)
  };
  // The wall seen from the vehicle at (x, y) heading heading_deg; none before any echo.
  std::optional<Wall> wall(double x_m, double y_m, double heading_deg) const;

  std::size_t points() const { return hits_.size(); }
  static constexpr std::size_t kMinPoints = 8;   // fewer: no line (corner mode)
  static constexpr double kGap_s = 0.5;          // echoes resuming after this long: a new wall

 private:
  struct Hit {
    double t_s;
    Point2 p;
  };
  void expire(double t_s);
  Wall from_line(Point2 c, double tx, double ty, double x_m, double y_m, double heading_deg) const;

  int side_ = 1;
  double window_s_ = 3.0;
  std::deque<Hit> hits_;
  std::optional<Hit> last_hit_;
  bool echo_now_ = false;
  double last_echo_t_s_ = -1e18;
};

// The hit point in {E} of a range along a transducer's axis: the vehicle at (x, y) with heading
// heading_deg, the transducer mounted at (mount_x, mount_y) in {G} with horizontal axis
// (axis_x, axis_y).
Point2 hit_point(double x_m, double y_m, double heading_deg, double mount_x_m, double mount_y_m, double axis_x,
                 double axis_y, double range_m);

}  // namespace devre::reactive_core
