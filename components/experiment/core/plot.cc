#include "experiment/plot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace devre::plot {

std::vector<double> ticks(double lo, double hi, int count) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double raw = (hi - lo) / std::max(count, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push_back(std::abs(t) < 1e-12 ? 0.0 : t);
  return out;
}

namespace {
std::string label_of(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

cv::Mat time_series(const std::vector<Series>& series, const Options& o) {
  cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 30, top = 50, bottom = 60;
  const cv::Rect area(left, top, o.width - left - right, o.height - top - bottom);
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    for (const auto& p : s.points) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-9) x1 = x0 + 1.0;
  const double pad = std::max((y1 - y0) * 0.08, 0.1);
  y0 -= pad;
  y1 += pad;
  if (o.fixed_x) x0 = o.x_min, x1 = o.x_max;
  if (o.fixed_y) y0 = o.y_min, y1 = o.y_max;
  auto px = [&](const cv::Point2d& p) {
    const double fx = (p.x - x0) / (x1 - x0);
    double fy = (p.y - y0) / (y1 - y0);
    if (!o.invert_y) fy = 1.0 - fy;
    return cv::Point(area.x + static_cast<int>(std::lround(fx * area.width)),
                     area.y + static_cast<int>(std::lround(fy * area.height)));
  };
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double t : ticks(x0, x1, 10)) {
    const cv::Point a = px({t, y0}), b = px({t, y1});
    cv::line(img, a, b, grid, 1);
    const std::string s = label_of(t);
    cv::putText(img, s, {a.x - 4 * static_cast<int>(s.size()), area.y + area.height + 22}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  for (double t : ticks(y0, y1, 8)) {
    const cv::Point a = px({x0, t}), b = px({x1, t});
    cv::line(img, a, b, grid, 1);
    cv::putText(img, label_of(t), {8, a.y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, ink, 1);
  int band_row = 0;
  for (const auto& b : o.bands) {  // light, behind the series, each label on its own row
    const double from = std::max(b.from, x0), to = std::min(b.to, x1);
    if (!(to > from)) continue;
    const cv::Point a = px({from, y0}), c = px({to, y1});
    cv::Rect r(cv::Point(std::min(a.x, c.x), area.y), cv::Point(std::max(a.x, c.x), area.y + area.height));
    cv::Mat roi = img(r & cv::Rect(0, 0, img.cols, img.rows));
    cv::Mat tint(roi.size(), roi.type(), b.color);
    cv::addWeighted(roi, 0.75, tint, 0.25, 0.0, roi);
    cv::putText(img, b.label, {r.x + 3, area.y + 14 + 16 * (band_row++ % 3)}, font, 0.42, ink, 1, cv::LINE_AA);
  }
  for (const auto& s : series) {
    if (s.points.empty()) continue;
    if (s.dots) {
      for (const auto& p : s.points) cv::circle(img, px(p), 1, s.color, cv::FILLED, cv::LINE_AA);
      continue;
    }
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (s.steps && i > 0) line.push_back(px({s.points[i].x, s.points[i - 1].y}));
      line.push_back(px(s.points[i]));
    }
    cv::polylines(img, line, false, s.color, 2, cv::LINE_AA);
  }
  int baseline = 0;
  const cv::Size title = cv::getTextSize(o.title, font, 0.7, 2, &baseline);
  cv::putText(img, o.title, {(o.width - title.width) / 2, 28}, font, 0.7, ink, 2, cv::LINE_AA);
  cv::putText(img, o.x_label, {area.x + area.width / 2 - 40, o.height - 12}, font, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(img, o.y_label, {8, top - 8}, font, 0.5, ink, 1, cv::LINE_AA);
  int ly = area.y + 20;
  for (const auto& s : series) {
    const int lx = area.x + area.width - 230;
    cv::line(img, {lx, ly - 5}, {lx + 30, ly - 5}, s.color, 3, cv::LINE_AA);
    cv::putText(img, s.label, {lx + 38, ly}, font, 0.5, ink, 1, cv::LINE_AA);
    ly += 22;
  }
  return img;
}

}  // namespace devre::plot
