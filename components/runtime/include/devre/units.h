#pragma once
// Units and angles, in one place for the whole tree (no DDS; part of devre_config): the one pi, the
// degree conversions, the angle wraps and the scenario clock's nanoseconds. Names carry their
// units (_deg, _rad, _ns, _s) everywhere else; only these functions cross between them.

#include <cmath>
#include <cstdint>

namespace devre {

inline constexpr double kPi = 3.14159265358979323846;  // the same double as M_PI

// Degrees and radians. Every conversion in the tree goes through these two (x * pi / 180 in that
// order of operations, so a conversion rounds the same wherever it is made).
inline double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// A heading in degrees wrapped to [0, 360).
inline double wrap_360_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w >= 360.0 ? 0.0 : w;  // fmod of a tiny negative number can round up to 360
}
// A difference of headings the short way round, in degrees: [-180, 180] (exact: IEEE remainder).
inline double wrap_180_deg(double deg) { return std::remainder(deg, 360.0); }
// An angle in radians wrapped to [-pi, pi).
inline double wrap_pi_rad(double rad) { return rad - 2.0 * kPi * std::floor((rad + kPi) / (2.0 * kPi)); }

// The deepest a depth can be: the Challenger Deep, rounded up [m]. A vehicle's rating (its file's
// max_depth_m) narrows it.
inline constexpr double kDeepestOceanM = 11000.0;

// The scenario clock's nanoseconds.
inline constexpr double kNsPerS = 1e9;
inline double ns_to_s(std::int64_t ns) { return static_cast<double>(ns) / kNsPerS; }
inline std::int64_t s_to_ns(double s) { return static_cast<std::int64_t>(s * kNsPerS); }

}  // namespace devre
