#pragma once
// HeightMap: the virtual world's bottom (paper section 4), a 2D grid holding the bottom depth of
// each cell. The world is solid below the bottom depth of a cell and water above it (no caves).
//
// Frames and units: earth frame {E} as in the paper, x north, y east, z down, metres; the water
// surface is z = 0. Depths are positive down; a cell whose depth is <= 0 is dry land or an object
// (a dock, a pier) that reaches the surface.
//
// Grid layout = the picture as drawn, north up and east right. With grid coordinates
//   u = (y - y_min) / res   (columns, east grows with u)
//   v = (x_max - x) / res   (rows, row 0 is the north edge)
// the point (x, y) belongs to cell (row, col) = (floor(v), floor(u)). origin_E_m is the {E} (x, y)
// of the outer corner of cell (0, 0), the north-west corner of the map: origin_E_m = (x_max, y_min).
// Depths are stored row major, row 0 first.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace devre::world {

using Vec2 = Eigen::Vector2d;

struct Cell {
  int row = 0;  // 0 = north edge
  int col = 0;  // 0 = west edge
};

class HeightMap {
 public:
  // `depth_m` is row major, rows * cols values. Throws std::invalid_argument for an empty grid, a
  // size mismatch, a resolution that is not > 0 or a non-finite depth.
  HeightMap(int rows, int cols, double resolution_m, const Vec2& origin_E_m, std::vector<float> depth_m);
  // A grid of `rows` x `cols` cells all at `depth_m`.
  static HeightMap filled(int rows, int cols, double resolution_m, const Vec2& origin_E_m, float depth_m);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double resolution_m() const { return resolution_m_; }
  const Vec2& origin_E_m() const { return origin_E_m_; }
  // The map's extent in {E}.
  double x_min_m() const { return origin_E_m_.x() - rows_ * resolution_m_; }
  double x_max_m() const { return origin_E_m_.x(); }
  double y_min_m() const { return origin_E_m_.y(); }
  double y_max_m() const { return origin_E_m_.y() + cols_ * resolution_m_; }

  // True if (x, y) has a cell (see the grid layout above).
  bool contains(double x_m, double y_m) const { return cell_at(x_m, y_m).has_value(); }
  // The cell holding (x, y), or nullopt off the map.
  std::optional<Cell> cell_at(double x_m, double y_m) const;
  // {E} (x, y) of the centre of a cell.
  Vec2 cell_center_E_m(int row, int col) const;

  float depth_cell_m(int row, int col) const { return depth_m_[index(row, col)]; }
  void set_depth_cell_m(int row, int col, float depth_m) { depth_m_[index(row, col)] = depth_m; }
  // The bottom depth at (x, y): the depth of the cell holding the point (the same flat-topped
  // columns the ray tracers see), or nullopt off the map.
  std::optional<double> depth_at(double x_m, double y_m) const;
  // Bilinear interpolation between cell centres (smooth, for profiles and contact models); near
  // the edge the nearest edge cells are used. nullopt off the map.
  std::optional<double> depth_bilinear(double x_m, double y_m) const;

  // Row-major depths [m], rows() * cols() values.
  const std::vector<float>& depths_m() const { return depth_m_; }
  float min_depth_m() const;  // shallowest cell (highest terrain)
  float max_depth_m() const;  // deepest cell

 private:
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col);
  }

  int rows_;
  int cols_;
  double resolution_m_;
  Vec2 origin_E_m_;
  std::vector<float> depth_m_;
};

}  // namespace devre::world
