#include "world/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/figure.h"
#include "devre/units.h"

namespace devre::world {
namespace {

const cv::Scalar kTrack(30, 30, 220);  // BGR red
const cv::Scalar kStart(40, 170, 40);
const cv::Scalar kLast(200, 110, 20);
constexpr int kUnknownGrey = 165;

using figure::kInk;
using figure::nice_step;
using figure::require;

std::string format_m(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), std::abs(v - std::round(v)) < 1e-6 ? "%.0f" : "%.1f", v == 0.0 ? 0.0 : v);
  return text;
}

void text(cv::Mat& image, const std::string& s, cv::Point at, int h_align, double scale = 0.45) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  const int x = at.x - (h_align < 0 ? 0 : h_align == 0 ? size.width / 2 : size.width);
  cv::putText(image, s, {x, at.y + size.height / 2}, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

}  // namespace

void LogOddsParams::validate() const {
  require(std::isfinite(hit) && hit > 0.0, "LogOddsParams.hit", "must be > 0");
  require(std::isfinite(miss) && miss < 0.0, "LogOddsParams.miss", "must be < 0");
  require(std::isfinite(min) && min < 0.0, "LogOddsParams.min", "must be < 0");
  require(std::isfinite(max) && max > 0.0, "LogOddsParams.max", "must be > 0");
  require(std::isfinite(thickness_m), "LogOddsParams.thickness_m", "not finite");
  require(free_confidence > 0.0 && free_confidence <= 1.0, "LogOddsParams.free_confidence",
          "must be in (0, 1]");
  require(std::isfinite(spread_cells) && spread_cells >= 1.0, "LogOddsParams.spread_cells", "must be >= 1");
}

std::optional<SonarBeam2D> beam_in_plane(const BeamInput& in, const Eigen::Vector2d& position_E_m,
                                         double heading_rad, double max_vertical) {
  const double axis_norm = in.axis_G.norm();
  if (!(axis_norm > 1e-9)) return std::nullopt;
  const Eigen::Vector3d axis = in.axis_G / axis_norm;
  if (std::abs(axis.z()) > max_vertical) return std::nullopt;
  const double horizontal = std::hypot(axis.x(), axis.y());
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  // Yaw only: x_E = c x_G - s y_G, y_E = s x_G + c y_G.
  const Eigen::Vector2d mount_E(c * in.mount_G_m.x() - s * in.mount_G_m.y(),
                                s * in.mount_G_m.x() + c * in.mount_G_m.y());
  const Eigen::Vector2d axis_E(c * axis.x() - s * axis.y(), s * axis.x() + c * axis.y());
  SonarBeam2D b;
  b.kind = in.blanked ? SonarBeam2D::Kind::kBlanked
           : in.echo  ? SonarBeam2D::Kind::kEcho
                      : SonarBeam2D::Kind::kNoEcho;
  b.apex_E_m = position_E_m + mount_E;
  b.azimuth_rad = std::atan2(axis_E.y(), axis_E.x());
  b.half_aperture_rad = 0.5 * deg_to_rad(in.aperture_deg);
  b.range_m = in.range_m * horizontal;
  b.max_range_m = in.max_range_m * horizontal;
  return b;
}

OccupancyGrid::OccupancyGrid(int size_x, int size_y, double resolution_m, const Eigen::Vector2d& origin_E_m,
                             LogOddsParams params)
    : size_x_(size_x),
      size_y_(size_y),
      resolution_m_(resolution_m),
      origin_E_m_(origin_E_m),
      params_(params) {
  require(size_x >= 1 && size_y >= 1, "OccupancyGrid.size", "must be at least 1 x 1 cells");
  require(std::isfinite(resolution_m) && resolution_m > 0.0, "OccupancyGrid.resolution_m", "must be > 0");
  require(origin_E_m.allFinite(), "OccupancyGrid.origin_E_m", "not finite");
  params_.validate();
  if (params_.thickness_m <= 0.0) params_.thickness_m = 1.5 * resolution_m_;
  const std::size_t n = static_cast<std::size_t>(size_x) * static_cast<std::size_t>(size_y);
  log_odds_.assign(n, 0.0f);
  known_.assign(n, 0);
}

OccupancyGrid OccupancyGrid::centred(const Eigen::Vector2d& centre_E_m, const Eigen::Vector2d& extent_m,
                                     double resolution_m, LogOddsParams params) {
  require(extent_m.allFinite() && extent_m.minCoeff() > 0.0, "OccupancyGrid.extent_m", "must be > 0");
  require(std::isfinite(resolution_m) && resolution_m > 0.0, "OccupancyGrid.resolution_m", "must be > 0");
  const int nx = static_cast<int>(std::ceil(extent_m.x() / resolution_m - 1e-9));
  const int ny = static_cast<int>(std::ceil(extent_m.y() / resolution_m - 1e-9));
  const Eigen::Vector2d origin = centre_E_m - 0.5 * resolution_m * Eigen::Vector2d(nx, ny);
  return OccupancyGrid(nx, ny, resolution_m, origin, params);
}

std::optional<Eigen::Vector2i> OccupancyGrid::cell_at(const Eigen::Vector2d& p) const {
  const double u = (p.x() - origin_E_m_.x()) / resolution_m_;
  const double v = (p.y() - origin_E_m_.y()) / resolution_m_;
  if (!(u >= 0.0 && v >= 0.0 && u < size_x_ && v < size_y_)) return std::nullopt;
  return Eigen::Vector2i(std::min(static_cast<int>(u), size_x_ - 1),
                         std::min(static_cast<int>(v), size_y_ - 1));
}

Eigen::Vector2d OccupancyGrid::cell_center_E_m(int i, int j) const {
  return origin_E_m_ + resolution_m_ * Eigen::Vector2d(i + 0.5, j + 0.5);
}

double OccupancyGrid::probability(int i, int j) const {
  return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds(i, j))));
}

std::uint8_t OccupancyGrid::occupancy(int i, int j) const {
  if (!known(i, j)) return 255;
  return static_cast<std::uint8_t>(std::lround(100.0 * probability(i, j)));
}

std::vector<std::uint8_t> OccupancyGrid::occupancy() const {
  std::vector<std::uint8_t> out(log_odds_.size());
  for (int i = 0; i < size_x_; ++i) {
    for (int j = 0; j < size_y_; ++j) out[index(i, j)] = occupancy(i, j);
  }
  return out;
}

std::size_t OccupancyGrid::known_cells() const {
  return static_cast<std::size_t>(std::count(known_.begin(), known_.end(), std::uint8_t{1}));
}

void OccupancyGrid::add(std::size_t k, double delta) {
  log_odds_[k] =
      static_cast<float>(std::clamp(static_cast<double>(log_odds_[k]) + delta, params_.min, params_.max));
  known_[k] = 1;
}

std::size_t OccupancyGrid::update(const SonarBeam2D& b) {
  ++beams_;
  if (b.kind == SonarBeam2D::Kind::kBlanked) return 0;
  if (b.kind == SonarBeam2D::Kind::kNoEcho && !params_.no_echo_is_free) return 0;
  if (!b.apex_E_m.allFinite() || !std::isfinite(b.azimuth_rad) || !std::isfinite(b.range_m) ||
      !std::isfinite(b.max_range_m) || !(b.half_aperture_rad > 0.0)) {
    return 0;
  }
  const double half_t = 0.5 * params_.thickness_m;
  const bool echo = b.kind == SonarBeam2D::Kind::kEcho;
  // Axial reach of the update, and the slant radius of the cone's cells up to it.
  const double reach_m = echo ? std::min(b.range_m, b.max_range_m) + half_t : b.max_range_m;
  if (!(reach_m > 0.0)) return 0;
  const double half = std::min(b.half_aperture_rad, deg_to_rad(85.0));
  const double radius_m = reach_m / std::cos(half) + resolution_m_;
  const Eigen::Vector2d axis(std::cos(b.azimuth_rad), std::sin(b.azimuth_rad));

  // Bounding box of the sector: the apex and the two edge rays' ends, plus the arc's extremes.
  Eigen::Vector2d lo = b.apex_E_m, hi = b.apex_E_m;
  auto extend = [&](double angle) {
    const Eigen::Vector2d p = b.apex_E_m + radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  extend(b.azimuth_rad - half);
  extend(b.azimuth_rad + half);
  for (int k = -4; k <= 4; ++k) {  // the axis directions the arc may cross (multiples of 90 deg)
    const double a = k * 0.5 * kPi;
    if (std::abs(std::remainder(a - b.azimuth_rad, 2.0 * kPi)) <= half) extend(a);
  }
  // Clamped before the cast, so that a far-away apex cannot overflow an int.
  auto cell = [&](double v_m, double origin_m, int size) {
    return static_cast<int>(
        std::clamp(std::floor((v_m - origin_m) / resolution_m_), -1.0, static_cast<double>(size)));
  };
  const int i0 = std::max(0, cell(lo.x(), origin_E_m_.x(), size_x_));
  const int i1 = std::min(size_x_ - 1, cell(hi.x(), origin_E_m_.x(), size_x_));
  const int j0 = std::max(0, cell(lo.y(), origin_E_m_.y(), size_y_));
  const int j1 = std::min(size_y_ - 1, cell(hi.y(), origin_E_m_.y(), size_y_));
  if (i0 > i1 || j0 > j1) return 0;

  // Free cells are updated at once; the chord's cells are collected first, because the impact is
  // on one of them only: cells that earlier beams found confidently free are not its source.
  std::size_t updated = 0;
  std::vector<std::size_t>& chord = chord_;
  chord.clear();
  for (int i = i0; i <= i1; ++i) {
    for (int j = j0; j <= j1; ++j) {
      const Eigen::Vector2d d = cell_center_E_m(i, j) - b.apex_E_m;
      const double dist = d.norm();
      const double axial = d.dot(axis);
      if (dist < 1e-9 || axial <= 0.0) continue;
      // Inside the cone, widened by half a cell as seen from the apex.
      const double tolerance = half + std::atan2(0.5 * resolution_m_, dist);
      if (tolerance < 0.5 * kPi && axial < dist * std::cos(tolerance)) continue;
      if (echo) {
        if (axial < b.range_m - half_t) {
          add(index(i, j), params_.miss);
          ++updated;
        } else if (axial <= b.range_m + half_t) {
          chord.push_back(index(i, j));
        }
      } else if (axial < b.max_range_m) {
        add(index(i, j), params_.miss);
        ++updated;
      }
    }
  }
  if (chord.empty()) return updated;
  const double confident_free = params_.free_confidence * params_.min;
  auto candidate = [&](std::size_t k) {
    return !(known_[k] != 0 && static_cast<double>(log_odds_[k]) < confident_free);
  };
  const auto candidates = static_cast<std::size_t>(std::count_if(chord.begin(), chord.end(), candidate));
  // The evidence of one impact is shared by the cells it may be in, beyond spread_cells of them.
  const std::size_t sharing = candidates > 0 ? candidates : chord.size();
  const double hit = params_.hit * std::min(1.0, params_.spread_cells / static_cast<double>(sharing));
  for (std::size_t k : chord) {
    if (candidates > 0 && !candidate(k)) continue;
    add(k, hit);
    ++updated;
  }
  return updated;
}

cv::Mat OccupancyGrid::render(const std::vector<Eigen::Vector2d>& track_E_m, const std::string& title,
                              int min_side_px) const {
  const int scale =
      std::max(1, (std::max(min_side_px, 64) + std::max(size_x_, size_y_) - 1) / std::max(size_x_, size_y_));
  const int width = size_y_ * scale, height = size_x_ * scale;
  const int left = 70, right = 30, top = title.empty() ? 24 : 48, bottom = 56;
  cv::Mat image(top + height + bottom, left + width + right, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area(left, top, width, height);

  // Cells: row 0 of the picture is the north edge (largest i).
  cv::Mat cells(size_x_, size_y_, CV_8UC3);
  for (int i = 0; i < size_x_; ++i) {
    auto* row = cells.ptr<cv::Vec3b>(size_x_ - 1 - i);
    for (int j = 0; j < size_y_; ++j) {
      if (!known(i, j)) {
        row[j] = cv::Vec3b(kUnknownGrey, kUnknownGrey, kUnknownGrey);
      } else {
        // Stretched over the clamp range: min (surely free) white, 0 mid grey, half of max and more
        // black (a wall that several beams agree on).
        const double l = log_odds(i, j);
        const double f = l <= 0.0 ? 0.5 * (1.0 - l / params_.min) : 0.5 + l / params_.max;
        const auto g = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - std::clamp(f, 0.0, 1.0))));
        row[j] = cv::Vec3b(g, g, g);
      }
    }
  }
  cv::Mat scaled;
  cv::resize(cells, scaled, area.size(), 0.0, 0.0, cv::INTER_NEAREST);
  scaled.copyTo(image(area));

  const double x_max = origin_E_m_.x() + size_x_ * resolution_m_;
  auto to_px = [&](const Eigen::Vector2d& p) {
    return cv::Point2d(left + (p.y() - origin_E_m_.y()) / resolution_m_ * scale,
                       top + (x_max - p.x()) / resolution_m_ * scale);
  };
  auto fixed = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
  };

  // Ticks in {E} metres: y (east) along the bottom, x (north) along the left.
  const double span_y = size_y_ * resolution_m_, span_x = size_x_ * resolution_m_;
  const double step = nice_step(std::max(span_x, span_y), 8.0);
  for (double y = std::ceil(origin_E_m_.y() / step) * step; y <= origin_E_m_.y() + span_y + 1e-9; y += step) {
    const int px = static_cast<int>(std::lround(to_px({x_max, y}).x));
    cv::line(image, {px, top + height}, {px, top + height + 5}, kInk, 1);
    cv::line(image, {px, top}, {px, top + height}, cv::Scalar(215, 200, 185), 1);
    text(image, format_m(y), {px, top + height + 14}, 0);
  }
  for (double x = std::ceil(origin_E_m_.x() / step) * step; x <= x_max + 1e-9; x += step) {
    const int py = static_cast<int>(std::lround(to_px({x, origin_E_m_.y()}).y));
    cv::line(image, {left - 5, py}, {left, py}, kInk, 1);
    cv::line(image, {left, py}, {left + width, py}, cv::Scalar(215, 200, 185), 1);
    text(image, format_m(x), {left - 8, py}, 1);
  }
  cv::rectangle(image, area, kInk, 1);
  text(image, "y east [m]", {left + width, top + height + 36}, 1);
  text(image, "x north [m]", {4, top - 12}, -1);
  if (!title.empty()) text(image, title, {left + width / 2, 18}, 0, 0.55);

  if (track_E_m.size() >= 2) {
    std::vector<cv::Point> line;
    line.reserve(track_E_m.size());
    for (const auto& p : track_E_m) line.push_back(fixed(to_px(p)));
    cv::polylines(image, std::vector<std::vector<cv::Point>>{line}, false, kTrack, 2, cv::LINE_AA, 4);
  }
  if (!track_E_m.empty()) {
    cv::circle(image, fixed(to_px(track_E_m.front())), 5 * 16, kStart, 2, cv::LINE_AA, 4);
    cv::circle(image, fixed(to_px(track_E_m.back())), 5 * 16, kLast, cv::FILLED, cv::LINE_AA, 4);
  }
  // Legend.
  const int ly = top + height + 36;
  int lx = left;
  auto swatch = [&](const cv::Scalar& colour, const std::string& name) {
    cv::rectangle(image, cv::Rect(lx, ly - 6, 12, 12), colour, cv::FILLED);
    cv::rectangle(image, cv::Rect(lx, ly - 6, 12, 12), kInk, 1);
    text(image, name, {lx + 16, ly}, -1, 0.4);
    lx += 26 + static_cast<int>(name.size()) * 7;
  };
  swatch(cv::Scalar(255, 255, 255), "free");
  swatch(cv::Scalar(0, 0, 0), "occupied");
  swatch(cv::Scalar(kUnknownGrey, kUnknownGrey, kUnknownGrey), "unknown");
  swatch(kTrack, "track");
  return image;
}

}  // namespace devre::world
