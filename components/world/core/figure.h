#pragma once
// What the world core's pictures share (the map view in render.cc, the local map in
// occupancy_grid.cc) and its parameter checks. Private to the world core.

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

namespace devre::world::figure {

inline const cv::Scalar kInk(40, 40, 40);  // axes, ticks and text (BGR)

// 1, 2 or 5 times a power of ten, close to span / target: the step of a figure's ticks.
inline double nice_step(double span, double target) {
  const double raw = std::max(span, 1e-9) / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  const double nice = f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0;
  return nice * power;
}

// A parameter check: throws std::invalid_argument("WHAT: PROBLEM") unless ok.
inline void require(bool ok, const std::string& what, const std::string& problem) {
  if (!ok) throw std::invalid_argument(what + ": " + problem);
}

}  // namespace devre::world::figure
