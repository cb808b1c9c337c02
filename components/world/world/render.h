#pragma once
// Pictures of a world for people (paper Fig. 4 and the HMI's two 2D views, XY and Z):
//  - render_map: the XY map view, north up and east right, depth colour-mapped (light = shallow,
//    dark = deep, sand = dry land or an object reaching the surface), contour lines every
//    contour_interval_m, the shoreline in black, axis ticks labelled in {E} metres, a scale bar,
//    a north arrow, a depth colour bar and optionally a trajectory and markers.
//  - render_profile: the vertical section along a line, depth on a downward axis against the
//    distance from the line's start, optionally with a trajectory projected onto the section.
// Both return an 8-bit BGR image (CV_8UC3), ready for image::write_png.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "world/height_map.h"

namespace devre::world {

struct RenderOptions {
  int max_side_px = 1000;            // the map area's longer side [px], >= 64
  double contour_interval_m = 1.0;   // between contour lines [m]; <= 0: none
  int major_contour_every = 5;       // every n-th contour is drawn darker; <= 0: none
  std::string title;                 // drawn above the map; empty: none
  std::vector<Vec2> trajectory_E_m;  // polyline of (x, y) in {E} [m], drawn in red
  std::vector<Vec2> markers_E_m;     // points of interest (x, y) in {E} [m], e.g. the start
  bool colour_bar = true;            // depth legend on the right
};

// Where the map area lies in a rendered map image, for drawing further overlays.
struct MapFrame {
  cv::Rect area_px;  // the map area inside the image
  double metres_per_px = 1.0;
  double x_max_m = 0.0;  // {E} x of the area's top edge
  double y_min_m = 0.0;  // {E} y of the area's left edge
  // Image pixel (column, row) of (x, y) in {E}.
  cv::Point2d to_px(const Vec2& p_E_m) const {
    return {area_px.x + (p_E_m.y() - y_min_m) / metres_per_px,
            area_px.y + (x_max_m - p_E_m.x()) / metres_per_px};
  }
};

// Throws std::invalid_argument for options out of range. `frame`, if given, receives the layout.
cv::Mat render_map(const HeightMap& map, const RenderOptions& options = {}, MapFrame* frame = nullptr);

// Overlays on a rendered map. A legend on white at the top left of the map area, one swatch and
// line of text per entry.
void draw_legend(cv::Mat& img, const MapFrame& frame, const std::vector<std::pair<std::string, cv::Scalar>>& entries,
                 int width_px = 300);
// A polyline through points in {E} (nothing for fewer than two).
void draw_polyline(cv::Mat& img, const MapFrame& frame, const std::vector<Vec2>& points_E_m, const cv::Scalar& colour,
                   int thickness);
// The occupied cells (probability above 0.25, unknown 255 left out) of an occupancy grid of
// size_x x size_y cells of `resolution_m` from (origin_x_m, origin_y_m), row-major in x: a local
// map from the sonar (world::LocalMap's fields).
void draw_occupied(cv::Mat& img, const MapFrame& frame, double origin_x_m, double origin_y_m, double resolution_m,
                   std::uint32_t size_x, std::uint32_t size_y, const std::vector<std::uint8_t>& occupancy,
                   const cv::Scalar& colour);

struct ProfileOptions {
  int width_px = 1000;                          // plot area [px], >= 64
  int height_px = 360;                          // plot area [px], >= 64
  std::string title;                            // empty: "profile (x0, y0) -> (x1, y1)"
  std::vector<Eigen::Vector3d> trajectory_E_m;  // (x, y, z) in {E} [m], projected onto the section
};

// The section from `from_E_m` to `to_E_m` ((x, y) in {E} [m], distinct points). Parts of the line
// that are off the map are left blank.
cv::Mat render_profile(const HeightMap& map, const Vec2& from_E_m, const Vec2& to_E_m,
                       const ProfileOptions& options = {});

}  // namespace devre::world
