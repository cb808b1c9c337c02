#include "world/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/figure.h"

namespace devre::world {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
using figure::kInk;
using figure::nice_step;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kTrajectory(30, 30, 220);
const cv::Scalar kMarker(0, 215, 255);

std::string format_number(double v) {
  char text[32];
  if (std::abs(v - std::round(v)) < 1e-6) {
    std::snprintf(text, sizeof(text), "%.0f", std::round(v) == 0.0 ? 0.0 : v);
  } else if (std::abs(v * 10.0 - std::round(v * 10.0)) < 1e-6) {
    std::snprintf(text, sizeof(text), "%.1f", v);
  } else {
    std::snprintf(text, sizeof(text), "%.2f", v);
  }
  return text;
}

// Text anchored at `at`: h_align -1 left, 0 centre, 1 right; v_align -1 top, 0 middle, 1 baseline.
void label(cv::Mat& image, const std::string& text, cv::Point at, int h_align, int v_align,
           double scale = kFontScale, const cv::Scalar& colour = kInk, int thickness = 1) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  const int x = at.x - (h_align < 0 ? 0 : h_align == 0 ? size.width / 2 : size.width);
  const int y = at.y + (v_align < 0 ? size.height : v_align == 0 ? size.height / 2 : 0);
  cv::putText(image, text, {x, y}, kFont, scale, colour, thickness, cv::LINE_AA);
}

cv::Vec3b mix(const cv::Vec3b& a, const cv::Vec3b& b, double f) {
  return {static_cast<std::uint8_t>(std::lround(a[0] + (b[0] - a[0]) * f)),
          static_cast<std::uint8_t>(std::lround(a[1] + (b[1] - a[1]) * f)),
          static_cast<std::uint8_t>(std::lround(a[2] + (b[2] - a[2]) * f))};
}

// Water: light cyan (shallow) -> mid blue -> navy (deepest of the map). Dry: sand. (BGR.)
cv::Vec3b depth_colour(double depth_m, double max_depth_m) {
  static const cv::Vec3b kShallow(250, 238, 200);
  static const cv::Vec3b kMid(205, 140, 60);
  static const cv::Vec3b kDeep(95, 35, 15);
  static const cv::Vec3b kDry(140, 195, 215);
  if (depth_m <= 0.0) return kDry;
  const double f = std::clamp(depth_m / max_depth_m, 0.0, 1.0);
  return f < 0.5 ? mix(kShallow, kMid, f / 0.5) : mix(kMid, kDeep, (f - 0.5) / 0.5);
}

// The map's depths as an image of the map area's size: area-averaged when shrinking, linear when
// enlarging (nearest would draw every cell's staircase into the contours).
cv::Mat resampled_depths(const HeightMap& map, cv::Size size) {
  cv::Mat depths(map.rows(), map.cols(), CV_32FC1);
  std::copy(map.depths_m().begin(), map.depths_m().end(), depths.ptr<float>());
  cv::Mat out;
  const bool shrink = size.width < map.cols();
  cv::resize(depths, out, size, 0.0, 0.0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

// Contour index of a depth: contour n lies at depth n * interval.
int contour_index(float depth_m, double interval_m) {
  return static_cast<int>(std::floor(static_cast<double>(depth_m) / interval_m));
}

// Shades the area with a soft light from the north-west, so that slopes and walls read as relief.
void hill_shade(cv::Mat& area, const cv::Mat& depth_m, double metres_per_px) {
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      const int r0 = std::max(r - 1, 0), r1 = std::min(r + 1, area.rows - 1);
      const int c0 = std::max(c - 1, 0), c1 = std::min(c + 1, area.cols - 1);
      // Height = -depth; gradient per metre along east (c) and south (r).
      const double dh_de = -static_cast<double>(depth_m.at<float>(r, c1) - depth_m.at<float>(r, c0)) /
                           ((c1 - c0) * metres_per_px);
      const double dh_ds = -static_cast<double>(depth_m.at<float>(r1, c) - depth_m.at<float>(r0, c)) /
                           ((r1 - r0) * metres_per_px);
      // Light from the north-west: slopes facing it (height growing to the south-east) get lighter.
      const double shade = std::clamp(0.35 * (dh_de + dh_ds) / std::sqrt(2.0), -0.35, 0.35);
      cv::Vec3b& p = area.at<cv::Vec3b>(r, c);
      p = shade < 0.0 ? mix(p, {0, 0, 0}, -shade) : mix(p, {255, 255, 255}, shade);
    }
  }
}

}  // namespace

cv::Mat render_map(const HeightMap& map, const RenderOptions& options, MapFrame* frame) {
  if (options.max_side_px < 64) throw std::invalid_argument("render_map: max_side_px must be >= 64");
  const double px_per_cell = static_cast<double>(options.max_side_px) / std::max(map.rows(), map.cols());
  const cv::Size area_size(std::max(1, static_cast<int>(std::lround(map.cols() * px_per_cell))),
                           std::max(1, static_cast<int>(std::lround(map.rows() * px_per_cell))));
  const double metres_per_px = map.resolution_m() / px_per_cell;
  const double max_depth_m = std::max(1e-3, static_cast<double>(map.max_depth_m()));

  const int left = 75;
  const int right = options.colour_bar ? 125 : 25;
  const int top = options.title.empty() ? 35 : 60;
  const int bottom = 60;
  cv::Mat image(area_size.height + top + bottom, area_size.width + left + right, CV_8UC3, kWhite);
  cv::Mat area = image(cv::Rect(left, top, area_size.width, area_size.height));

  // Colours, relief, contours.
  const cv::Mat depth = resampled_depths(map, area_size);
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c)
      area.at<cv::Vec3b>(r, c) = depth_colour(depth.at<float>(r, c), max_depth_m);
  }
  hill_shade(area, depth, metres_per_px);
  const cv::Vec3b kContour(110, 70, 40);
  const cv::Vec3b kShore(20, 20, 20);
  const bool contours = options.contour_interval_m > 0.0;
  for (int r = 0; r < area.rows; ++r) {
    for (int c = 0; c < area.cols; ++c) {
      const float d = depth.at<float>(r, c);
      for (const cv::Point n : {cv::Point(c + 1, r), cv::Point(c, r + 1)}) {
        if (n.x >= area.cols || n.y >= area.rows) continue;
        const float e = depth.at<float>(n);
        if ((d > 0.0f) != (e > 0.0f)) {  // shoreline, 2 px wide
          area.at<cv::Vec3b>(r, c) = kShore;
          area.at<cv::Vec3b>(n) = kShore;
          continue;
        }
        if (!contours || d <= 0.0f) continue;
        const int a = contour_index(d, options.contour_interval_m);
        const int b = contour_index(e, options.contour_interval_m);
        if (a == b) continue;
        const int crossed = std::max(a, b);
        const bool major = options.major_contour_every > 0 && crossed % options.major_contour_every == 0;
        cv::Vec3b& p = area.at<cv::Vec3b>(r, c);
        p = mix(p, kContour, major ? 0.9 : 0.55);
      }
    }
  }

  const MapFrame layout{cv::Rect(left, top, area_size.width, area_size.height), metres_per_px, map.x_max_m(),
                        map.y_min_m()};
  if (frame != nullptr) *frame = layout;
  const auto to_px = [&layout](const Vec2& p_E) { return layout.to_px(p_E); };
  constexpr int kShift = 4;  // sub-pixel precision for the overlays
  const auto fixed = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };

  if (options.trajectory_E_m.size() >= 2) {
    std::vector<cv::Point> line;
    for (const Vec2& p : options.trajectory_E_m) line.push_back(fixed(to_px(p)));
    cv::polylines(image, line, false, kWhite, 4, cv::LINE_AA, kShift);
    cv::polylines(image, line, false, kTrajectory, 2, cv::LINE_AA, kShift);
  }
  for (const Vec2& p : options.trajectory_E_m)
    cv::circle(image, fixed(to_px(p)), 3 << kShift, kTrajectory, -1, cv::LINE_AA, kShift);
  for (const Vec2& p : options.markers_E_m) {
    cv::circle(image, fixed(to_px(p)), 6 << kShift, kMarker, -1, cv::LINE_AA, kShift);
    cv::circle(image, fixed(to_px(p)), 6 << kShift, kInk, 1, cv::LINE_AA, kShift);
  }
  cv::rectangle(image, cv::Rect(left - 1, top - 1, area_size.width + 2, area_size.height + 2), kInk, 1);

  // Axis ticks in {E} metres: y (east) along the bottom, x (north) along the left side.
  const double width_m = map.y_max_m() - map.y_min_m();
  const double height_m = map.x_max_m() - map.x_min_m();
  const double step_m = nice_step(std::max(width_m, height_m), 8.0);
  for (double y = std::ceil(map.y_min_m() / step_m - 1e-9) * step_m; y <= map.y_max_m() + 1e-9; y += step_m) {
    const int px = static_cast<int>(std::lround(to_px({map.x_max_m(), y}).x));
    cv::line(image, {px, top + area_size.height}, {px, top + area_size.height + 5}, kInk, 1);
    label(image, format_number(y), {px, top + area_size.height + 9}, 0, -1);
  }
  for (double x = std::ceil(map.x_min_m() / step_m - 1e-9) * step_m; x <= map.x_max_m() + 1e-9; x += step_m) {
    const int py = static_cast<int>(std::lround(to_px({x, map.y_min_m()}).y));
    cv::line(image, {left - 6, py}, {left - 1, py}, kInk, 1);
    label(image, format_number(x), {left - 9, py}, 1, 0);
  }
  label(image, "y east [m]", {left + area_size.width / 2, top + area_size.height + 32}, 0, -1);
  label(image, "x north [m]", {8, top - 10}, -1, 1);
  if (!options.title.empty()) label(image, options.title, {left, 28}, -1, 1, 0.6, kInk, 1);

  // Scale bar, bottom left inside the map.
  {
    const double bar_m = nice_step(width_m, 5.0);
    const int bar_px = static_cast<int>(std::lround(bar_m / metres_per_px));
    const cv::Point origin(left + 12, top + area_size.height - 14);
    cv::Mat box = image(cv::Rect(origin.x - 6, origin.y - 26, bar_px + 12 + 40, 36) &
                        cv::Rect(0, 0, image.cols, image.rows));
    box = box * 0.3 + cv::Scalar(255, 255, 255) * 0.7;
    cv::rectangle(image, cv::Rect(origin.x, origin.y - 4, bar_px, 6), kInk, -1);
    cv::rectangle(image, cv::Rect(origin.x + bar_px / 2, origin.y - 3, bar_px - bar_px / 2 - 1, 4), kWhite,
                  -1);
    label(image, "0", {origin.x, origin.y - 9}, 0, 1);
    label(image, format_number(bar_m) + " m", {origin.x + bar_px, origin.y - 9}, 0, 1);
  }
  // North arrow, top right inside the map.
  {
    const cv::Point tip(left + area_size.width - 24, top + 14);
    cv::arrowedLine(image, {tip.x, tip.y + 34}, tip, kInk, 2, cv::LINE_AA, 0, 0.35);
    label(image, "N", {tip.x, tip.y + 52}, 0, -1, 0.5, kInk, 1);
  }
  // Depth colour bar.
  if (options.colour_bar) {
    const int x0 = left + area_size.width + 30;
    const int bar_h = std::min(area_size.height - 40, 400);
    const int y0 = top;
    for (int i = 0; i < bar_h; ++i) {
      const double d = max_depth_m * (i + 0.5) / bar_h;
      const cv::Vec3b c = depth_colour(d, max_depth_m);
      cv::line(image, {x0, y0 + i}, {x0 + 18, y0 + i}, cv::Scalar(c[0], c[1], c[2]), 1);
    }
    cv::rectangle(image, cv::Rect(x0, y0, 19, bar_h), kInk, 1);
    const double tick_m = nice_step(max_depth_m, 5.0);
    for (double d = 0.0; d <= max_depth_m + 1e-9; d += tick_m) {
      const int py = y0 + static_cast<int>(std::lround(d / max_depth_m * bar_h));
      cv::line(image, {x0 + 19, py}, {x0 + 24, py}, kInk, 1);
      label(image, format_number(d), {x0 + 28, py}, -1, 0);
    }
    label(image, "depth [m]", {x0 - 6, y0 - 10}, -1, 1);
    const cv::Vec3b dry = depth_colour(0.0, max_depth_m);
    cv::rectangle(image, cv::Rect(x0, y0 + bar_h + 14, 19, 14), cv::Scalar(dry[0], dry[1], dry[2]), -1);
    cv::rectangle(image, cv::Rect(x0, y0 + bar_h + 14, 19, 14), kInk, 1);
    label(image, "dry", {x0 + 28, y0 + bar_h + 21}, -1, 0);
    if (contours) {
      label(image, "contours", {x0, y0 + bar_h + 46}, -1, 0, 0.4);
      label(image, "every " + format_number(options.contour_interval_m) + " m", {x0, y0 + bar_h + 62}, -1, 0,
            0.4);
    }
  }
  return image;
}

cv::Mat render_profile(const HeightMap& map, const Vec2& from_E_m, const Vec2& to_E_m,
                       const ProfileOptions& options) {
  if (options.width_px < 64 || options.height_px < 64) {
    throw std::invalid_argument("render_profile: width_px and height_px must be >= 64");
  }
  const Vec2 along = to_E_m - from_E_m;
  const double length_m = along.norm();
  if (!(length_m > 0.0)) throw std::invalid_argument("render_profile: from and to are the same point");
  const Vec2 unit = along / length_m;

  // One depth sample per pixel column, nearest cell: walls stay vertical.
  const int w = options.width_px;
  const int h = options.height_px;
  std::vector<double> depth_m(static_cast<std::size_t>(w), std::numeric_limits<double>::quiet_NaN());
  double shallowest_m = 0.0;
  double deepest_m = 1.0;
  for (int i = 0; i < w; ++i) {
    const Vec2 p = from_E_m + unit * (length_m * (i + 0.5) / w);
    if (const auto d = map.depth_at(p.x(), p.y())) {
      depth_m[static_cast<std::size_t>(i)] = *d;
      shallowest_m = std::min(shallowest_m, *d);
      deepest_m = std::max(deepest_m, *d);
    }
  }
  for (const Eigen::Vector3d& p : options.trajectory_E_m) deepest_m = std::max(deepest_m, p.z());
  const double pad_m = 0.08 * (deepest_m - shallowest_m);
  const double z_top_m = shallowest_m - pad_m;
  const double z_bottom_m = deepest_m + pad_m;

  const int left = 75, right = 25, top = 50, bottom = 60;
  cv::Mat image(h + top + bottom, w + left + right, CV_8UC3, kWhite);
  const auto z_px = [&](double z) { return top + (z - z_top_m) / (z_bottom_m - z_top_m) * h; };
  const auto s_px = [&](double s) { return left + s / length_m * w; };

  const cv::Scalar kWater(250, 232, 205);
  const cv::Scalar kSolid(70, 105, 140);
  const cv::Scalar kNoData(235, 235, 235);
  const int surface_py = static_cast<int>(std::lround(z_px(0.0)));
  for (int i = 0; i < w; ++i) {
    const double d = depth_m[static_cast<std::size_t>(i)];
    const int px = left + i;
    if (std::isnan(d)) {
      cv::line(image, {px, top}, {px, top + h - 1}, kNoData, 1);
      continue;
    }
    const int bottom_py = std::clamp(static_cast<int>(std::lround(z_px(d))), top, top + h);
    if (bottom_py > surface_py)
      cv::line(image, {px, std::max(surface_py, top)}, {px, bottom_py - 1}, kWater, 1);
    if (bottom_py < top + h) cv::line(image, {px, bottom_py}, {px, top + h - 1}, kSolid, 1);
  }
  // Depth grid and ticks (depth grows downwards).
  const double step_m = nice_step(z_bottom_m - z_top_m, 6.0);
  for (double z = std::ceil(z_top_m / step_m - 1e-9) * step_m; z <= z_bottom_m + 1e-9; z += step_m) {
    const int py = static_cast<int>(std::lround(z_px(z)));
    for (int px = left; px < left + w; px += 6)
      cv::line(image, {px, py}, {std::min(px + 2, left + w - 1), py}, {170, 170, 170}, 1);
    cv::line(image, {left - 6, py}, {left - 1, py}, kInk, 1);
    label(image, format_number(z), {left - 9, py}, 1, 0);
  }
  cv::line(image, {left, surface_py}, {left + w - 1, surface_py}, {200, 120, 30}, 1, cv::LINE_AA);
  const double s_step_m = nice_step(length_m, 8.0);
  for (double s = 0.0; s <= length_m + 1e-9; s += s_step_m) {
    const int px = static_cast<int>(std::lround(s_px(s)));
    cv::line(image, {px, top + h}, {px, top + h + 5}, kInk, 1);
    label(image, format_number(s), {px, top + h + 9}, 0, -1);
  }
  if (!options.trajectory_E_m.empty()) {
    constexpr int kShift = 4;
    std::vector<cv::Point> line;
    for (const Eigen::Vector3d& p : options.trajectory_E_m) {
      const double s = (p.head<2>() - from_E_m).dot(unit);
      line.emplace_back(static_cast<int>(std::lround(s_px(s) * (1 << kShift))),
                        static_cast<int>(std::lround(z_px(p.z()) * (1 << kShift))));
    }
    cv::polylines(image, line, false, kTrajectory, 2, cv::LINE_AA, kShift);
  }
  cv::rectangle(image, cv::Rect(left - 1, top - 1, w + 2, h + 2), kInk, 1);
  label(image, "distance along the section [m]", {left + w / 2, top + h + 32}, 0, -1);
  label(image, "depth [m]", {8, top - 10}, -1, 1);
  const std::string title = !options.title.empty()
                                ? options.title
                                : "profile (" + format_number(from_E_m.x()) + ", " +
                                      format_number(from_E_m.y()) + ") -> (" + format_number(to_E_m.x()) +
                                      ", " + format_number(to_E_m.y()) + ")";
  label(image, title, {left, 22}, -1, 1, 0.55);
  return image;
}

void draw_legend(cv::Mat& img, const MapFrame& f, const std::vector<std::pair<std::string, cv::Scalar>>& entries,
                 int width_px) {
  const int rows = static_cast<int>(entries.size());
  cv::rectangle(img, cv::Rect(f.area_px.x + 4, f.area_px.y + 4, width_px, 8 + 18 * rows), cv::Scalar(255, 255, 255), cv::FILLED);
  int y = f.area_px.y + 22;
  for (const auto& [text, colour] : entries) {
    cv::rectangle(img, cv::Rect(f.area_px.x + 10, y - 10, 22, 10), colour, cv::FILLED);
    cv::putText(img, text, cv::Point(f.area_px.x + 38, y), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    y += 18;
  }
}

void draw_polyline(cv::Mat& img, const MapFrame& f, const std::vector<Vec2>& points_E_m, const cv::Scalar& colour,
                   int thickness) {
  std::vector<cv::Point> pts;
  pts.reserve(points_E_m.size());
  for (const auto& p : points_E_m) pts.push_back(f.to_px(p));
  if (pts.size() > 1) cv::polylines(img, pts, false, colour, thickness, cv::LINE_AA);
}

void draw_occupied(cv::Mat& img, const MapFrame& f, double origin_x_m, double origin_y_m, double resolution_m,
                   std::uint32_t size_x, std::uint32_t size_y, const std::vector<std::uint8_t>& occupancy,
                   const cv::Scalar& colour) {
  const double side = std::max(2.0, resolution_m / f.metres_per_px);
  for (std::uint32_t i = 0; i < size_x; ++i) {
    for (std::uint32_t j = 0; j < size_y; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * size_y + j;
      if (k >= occupancy.size()) return;
      const std::uint8_t occ = occupancy[k];
      if (occ == 255 || occ < 65) continue;
      const cv::Point2d a = f.to_px(Vec2(origin_x_m + (i + 1) * resolution_m, origin_y_m + j * resolution_m));
      cv::rectangle(img, cv::Rect2d(a.x, a.y, side, side), colour, cv::FILLED);
    }
  }
}

}  // namespace devre::world
