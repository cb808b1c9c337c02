// devre_make_worlds: draws the shipped worlds' height images with OpenCV, as a person would with a
// drawing program (shapes, blur), and writes them as grayscale PNGs:
//
//   devre_make_worlds OUTPUT_DIR [PREVIEW_DIR]
//
// writes OUTPUT_DIR/lake.png (8 bit) and OUTPUT_DIR/dock.png (16 bit); with PREVIEW_DIR, also the
// rendered maps lake_map.png and dock_map.png there. The geometry constants below must match
// worlds/lake.yaml and worlds/dock.yaml (resolution, origin, black and white depths); the tests
// check the shipped PNGs against this tool's output and the dock's position against the paper's
// experiment 2. Deterministic: no random numbers, only fixed shapes and sums of sines.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "devre/image/png.h"
#include "devre/units.h"
#include "world/height_map.h"
#include "world/render.h"
#include "world/world_file.h"

namespace {

using devre::world::HeightMap;
using devre::world::Vec2;


double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Fills a map cell by cell from a depth function of the cell centre (x, y) in {E}.
template <typename DepthFn>
HeightMap draw(int rows, int cols, double resolution_m, const Vec2& origin_E_m, DepthFn depth_m) {
  HeightMap map = HeightMap::filled(rows, cols, resolution_m, origin_E_m, 0.0f);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Vec2 p = map.cell_center_E_m(r, c);
      map.set_depth_cell_m(r, c, static_cast<float>(depth_m(p.x(), p.y())));
    }
  }
  return map;
}

// worlds/dock.yaml: 0.1 m/px, x in [-20, 80], y in [-20, 60] (origin = north-west corner).
// A harbour basin about 9 m deep with shores all round, a free-standing pier x in [39, 44],
// y in [12, 31] reaching 1 m above the surface, mooring piles north of it, a few rocks and a
// sunken block. The paper's experiment-2 leg (35, 10) -> (35, 33) at 3 m runs 4 m south of the pier.
constexpr double kDockResolution_m = 0.1;
const Vec2 kDockOrigin_m(80.0, -20.0);
constexpr double kDockBlack_m = 10.0;
constexpr double kDockWhite_m = -2.0;

HeightMap make_dock() {
  const auto depth = [](double x, double y) {
    // Basin floor with a gentle swell of +-0.4 m.
    double d = 9.0 + 0.25 * std::sin(x / 11.0) * std::cos(y / 7.0) + 0.15 * std::sin((x + y) / 5.0);
    // Shores: the floor rises to dry land over the 14 m nearest to the map's edge.
    const double to_edge_m = std::min({x + 20.0, 80.0 - x, y + 20.0, 60.0 - y});
    d = -1.5 + (d + 1.5) * smoothstep(0.0, 14.0, to_edge_m);
    // Rocks: smooth bumps, (x, y, radius, height).
    const double rocks[][4] = {{15.0, 40.0, 3.0, 4.0}, {60.0, 5.0, 2.5, 3.0}, {58.0, 42.0, 4.0, 5.5}};
    for (const auto& rock : rocks) {
      const double r2 = (x - rock[0]) * (x - rock[0]) + (y - rock[1]) * (y - rock[1]);
      d -= rock[3] * std::exp(-r2 / (2.0 * rock[2] * rock[2]));
    }
    // A sunken block (a wreck or a concrete caisson): 3 m high, vertical sides.
    if (x >= 18.0 && x <= 24.0 && y >= -9.0 && y <= -7.0) d = std::min(d, 6.0);
    // The pier, vertical walls from the bottom to 1 m above the surface.
    if (x >= 39.0 && x <= 44.0 && y >= 12.0 && y <= 31.0) d = -1.0;
    // Mooring piles, 0.4 m square, 2.5 m north of the pier.
    for (const double py : {14.0, 21.5, 29.0}) {
      if (x >= 46.3 && x <= 46.7 && y >= py - 0.2 && y <= py + 0.2) d = -1.0;
    }
    return d;
  };
  return draw(1000, 800, kDockResolution_m, kDockOrigin_m, depth);
}

// worlds/lake.yaml: 0.5 m/px, x in [-100, 200], y in [-150, 150]. An irregular lake about 240 m
// across, deepest about 18 m, with smooth shores, a small island and a shoal; (0, 0) is in water
// about 15 m deep.
constexpr double kLakeResolution_m = 0.5;
const Vec2 kLakeOrigin_m(200.0, -150.0);
constexpr double kLakeBlack_m = 20.0;
constexpr double kLakeWhite_m = -2.0;

HeightMap make_lake() {
  constexpr int kRows = 600;
  constexpr int kCols = 600;
  // The shoreline: a wobbly closed curve around (50, 0), drawn as a filled polygon.
  HeightMap grid = HeightMap::filled(kRows, kCols, kLakeResolution_m, kLakeOrigin_m, 0.0f);
  std::vector<cv::Point> shore;
  for (int i = 0; i < 360; ++i) {
    const double a = devre::deg_to_rad(i);
    const double radius_m =
        118.0 + 14.0 * std::sin(3.0 * a) + 9.0 * std::cos(5.0 * a + 1.0) + 4.0 * std::sin(11.0 * a);
    const double x = 50.0 + radius_m * std::cos(a);
    const double y = 0.0 + 0.95 * radius_m * std::sin(a);
    shore.emplace_back(static_cast<int>(std::lround((y - grid.y_min_m()) / kLakeResolution_m)),
                       static_cast<int>(std::lround((grid.x_max_m() - x) / kLakeResolution_m)));
  }
  cv::Mat water(kRows, kCols, CV_8UC1, cv::Scalar(0));
  cv::fillPoly(water, std::vector<std::vector<cv::Point>>{shore}, cv::Scalar(255), cv::LINE_8);
  cv::Mat inside_px;
  cv::Mat outside_px;
  cv::distanceTransform(water, inside_px, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat land = 255 - water;
  cv::distanceTransform(land, outside_px, cv::DIST_L2, cv::DIST_MASK_PRECISE);

  cv::Mat depth(kRows, kCols, CV_32FC1);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      const Vec2 p = grid.cell_center_E_m(r, c);
      const double in_m = static_cast<double>(inside_px.at<float>(r, c)) * kLakeResolution_m;
      const double out_m = static_cast<double>(outside_px.at<float>(r, c)) * kLakeResolution_m;
      double d = in_m > 0.0 ? 18.0 * (1.0 - std::exp(-in_m / 32.0)) : -std::min(2.0, 0.08 * out_m);
      d += 0.6 * std::sin(p.x() / 17.0) * std::sin(p.y() / 23.0) * smoothstep(0.0, 30.0, in_m);
      // Island (north-east) and a shoal (west), Gaussian bumps: (x, y, radius, height).
      const double bumps[][4] = {{110.0, 45.0, 11.0, 21.0}, {60.0, -65.0, 14.0, 9.0}};
      for (const auto& b : bumps) {
        const double r2 = (p.x() - b[0]) * (p.x() - b[0]) + (p.y() - b[1]) * (p.y() - b[1]);
        d -= b[3] * std::exp(-r2 / (2.0 * b[2] * b[2]));
      }
      depth.at<float>(r, c) = static_cast<float>(d);
    }
  }
  // Soften the polygon's steps and the ridges the distance transform leaves, as a blur brush would.
  cv::GaussianBlur(depth, depth, cv::Size(0, 0), 8.0);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) grid.set_depth_cell_m(r, c, depth.at<float>(r, c));
  }
  return grid;
}

bool write_png(const std::filesystem::path& path, const cv::Mat& image) {
  try {
    devre::image::write_png(path, image);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "devre_make_worlds: cannot write %s\n", e.what());
    return false;
  }
  std::printf("wrote %s (%dx%d, %d bit)\n", path.string().c_str(), image.cols, image.rows,
              image.depth() == CV_16U ? 16 : 8);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: devre_make_worlds OUTPUT_DIR [PREVIEW_DIR]\n");
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  std::filesystem::create_directories(out);
  using devre::world::image_from_height_map;
  const HeightMap lake = make_lake();
  const HeightMap dock = make_dock();
  // Store exactly what the PNG holds, so that the preview shows the quantised world.
  const cv::Mat lake_png = image_from_height_map(lake, CV_8U, kLakeBlack_m, kLakeWhite_m);
  const cv::Mat dock_png = image_from_height_map(dock, CV_16U, kDockBlack_m, kDockWhite_m);
  if (!write_png(out / "lake.png", lake_png) || !write_png(out / "dock.png", dock_png)) return 1;

  if (argc == 3) {
    const std::filesystem::path preview(argv[2]);
    std::filesystem::create_directories(preview);
    using devre::world::height_map_from_image;
    devre::world::RenderOptions options;
    options.title = "lake";
    options.markers_E_m = {Vec2(0.0, 0.0)};
    const HeightMap lake_q =
        height_map_from_image(lake_png, kLakeResolution_m, kLakeOrigin_m, kLakeBlack_m, kLakeWhite_m);
    if (!write_png(preview / "lake_map.png", devre::world::render_map(lake_q, options))) return 1;
    options.title = "dock (paper experiment 2)";
    options.contour_interval_m = 0.5;
    options.major_contour_every = 2;
    options.trajectory_E_m = {Vec2(0, 0), Vec2(35, 10), Vec2(35, 33)};
    const HeightMap dock_q =
        height_map_from_image(dock_png, kDockResolution_m, kDockOrigin_m, kDockBlack_m, kDockWhite_m);
    if (!write_png(preview / "dock_map.png", devre::world::render_map(dock_q, options))) return 1;
    devre::world::ProfileOptions profile;
    profile.trajectory_E_m = {{35, 10, 0}, {35, 10, 3}, {35, 33, 3}, {35, 33, 0}};
    if (!write_png(preview / "dock_profile.png",
                   devre::world::render_profile(dock_q, Vec2(30, 20), Vec2(50, 20), profile))) {
      return 1;
    }
  }
  return 0;
}
