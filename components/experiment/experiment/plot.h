#pragma once
// Time-series plots as PNG, with OpenCV: axes with ticks and labels, a legend, and optionally
// an inverted value axis (depth grows downward, as people read a dive).

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace devre::plot {

struct Series {
  std::string label;
  cv::Scalar color;  // BGR
  std::vector<cv::Point2d> points;  // (time, value)
  bool steps = false;   // draw as a staircase (set points)
  bool dots = false;    // draw each point as a dot (raw readings)
};

// An interval of time shaded behind the series (a fault in force), labelled at its top.
struct Band {
  double from, to;
  std::string label;
  cv::Scalar color;  // BGR, drawn light
};

struct Options {
  std::string title;
  std::string x_label = "time [s]";
  std::string y_label;
  bool invert_y = false;
  int width = 1200, height = 600;
  std::vector<Band> bands;
  // Fixed ranges (default: the data's, the value axis padded): panels of one figure share x.
  bool fixed_x = false, fixed_y = false;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
};

cv::Mat time_series(const std::vector<Series>& series, const Options& options);

// "Nice" tick positions covering [lo, hi] with about `count` ticks.
std::vector<double> ticks(double lo, double hi, int count);

}  // namespace devre::plot
