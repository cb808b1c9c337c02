#include "world/height_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace devre::world {

HeightMap::HeightMap(int rows, int cols, double resolution_m, const Vec2& origin_E_m,
                     std::vector<float> depth_m)
    : rows_(rows),
      cols_(cols),
      resolution_m_(resolution_m),
      origin_E_m_(origin_E_m),
      depth_m_(std::move(depth_m)) {
  if (rows_ <= 0 || cols_ <= 0) {
    throw std::invalid_argument("HeightMap: empty grid (" + std::to_string(rows_) + " x " +
                                std::to_string(cols_) + ")");
  }
  if (!(resolution_m_ > 0.0) || !std::isfinite(resolution_m_)) {
    throw std::invalid_argument("HeightMap: resolution_m must be > 0, got " + std::to_string(resolution_m_));
  }
  if (!origin_E_m_.allFinite()) throw std::invalid_argument("HeightMap: origin_E_m is not finite");
  if (depth_m_.size() != static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_)) {
    throw std::invalid_argument("HeightMap: " + std::to_string(depth_m_.size()) + " depths for " +
                                std::to_string(rows_) + " x " + std::to_string(cols_) + " cells");
  }
  for (const float d : depth_m_) {
    if (!std::isfinite(d)) throw std::invalid_argument("HeightMap: non-finite depth");
  }
}

HeightMap HeightMap::filled(int rows, int cols, double resolution_m, const Vec2& origin_E_m, float depth_m) {
  const std::size_t n =
      static_cast<std::size_t>(std::max(rows, 0)) * static_cast<std::size_t>(std::max(cols, 0));
  return HeightMap(rows, cols, resolution_m, origin_E_m, std::vector<float>(n, depth_m));
}

std::optional<Cell> HeightMap::cell_at(double x_m, double y_m) const {
  const double u = (y_m - y_min_m()) / resolution_m_;
  const double v = (x_max_m() - x_m) / resolution_m_;
  if (!(u >= 0.0 && v >= 0.0 && u < cols_ && v < rows_)) return std::nullopt;  // also rejects NaN
  return Cell{static_cast<int>(v), static_cast<int>(u)};
}

Vec2 HeightMap::cell_center_E_m(int row, int col) const {
  return {x_max_m() - (row + 0.5) * resolution_m_, y_min_m() + (col + 0.5) * resolution_m_};
}

std::optional<double> HeightMap::depth_at(double x_m, double y_m) const {
  const auto cell = cell_at(x_m, y_m);
  if (!cell) return std::nullopt;
  return static_cast<double>(depth_cell_m(cell->row, cell->col));
}

std::optional<double> HeightMap::depth_bilinear(double x_m, double y_m) const {
  if (!contains(x_m, y_m)) return std::nullopt;
  // Cell centres sit at half-integer grid coordinates.
  const double u = std::clamp((y_m - y_min_m()) / resolution_m_ - 0.5, 0.0, cols_ - 1.0);
  const double v = std::clamp((x_max_m() - x_m) / resolution_m_ - 0.5, 0.0, rows_ - 1.0);
  const int c0 = std::min(static_cast<int>(u), cols_ - 1);
  const int r0 = std::min(static_cast<int>(v), rows_ - 1);
  const int c1 = std::min(c0 + 1, cols_ - 1);
  const int r1 = std::min(r0 + 1, rows_ - 1);
  const double fu = u - c0;
  const double fv = v - r0;
  const auto d = [this](int r, int c) { return static_cast<double>(depth_cell_m(r, c)); };
  const double top = (1.0 - fu) * d(r0, c0) + fu * d(r0, c1);
  const double bottom = (1.0 - fu) * d(r1, c0) + fu * d(r1, c1);
  return (1.0 - fv) * top + fv * bottom;
}

float HeightMap::min_depth_m() const {
  return *std::min_element(depth_m_.begin(), depth_m_.end());
}
float HeightMap::max_depth_m() const {
  return *std::max_element(depth_m_.begin(), depth_m_.end());
}

}  // namespace devre::world
