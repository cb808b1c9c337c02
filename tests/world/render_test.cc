// Rendering: the map view is north up with the trajectory where it belongs, the profile puts the
// bottom below the surface on a downward depth axis, and both write as PNG.

#include "devre/image/png.h"
#include "world/render.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace devre::world {
namespace {

// 100 x 80 cells of 0.5 m: x in [0, 50], y in [0, 40]; 10 m deep, the northern 10 m dry.
HeightMap test_map() {
  HeightMap map = HeightMap::filled(100, 80, 0.5, Vec2(50.0, 0.0), 10.0f);
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 80; ++c) map.set_depth_cell_m(r, c, -1.0f);
  }
  return map;
}

bool is_colour(const cv::Vec3b& p, const cv::Vec3b& want, int tolerance) {
  return std::abs(p[0] - want[0]) <= tolerance && std::abs(p[1] - want[1]) <= tolerance &&
         std::abs(p[2] - want[2]) <= tolerance;
}

TEST(RenderMap, NorthIsUpAndTheTrajectoryIsRed) {
  const HeightMap map = test_map();
  RenderOptions options;
  options.max_side_px = 400;  // 4 px per cell, 8 px per metre
  options.trajectory_E_m = {Vec2(5.0, 5.0), Vec2(30.0, 5.0)};
  options.title = "test";
  MapFrame frame;
  const cv::Mat image = render_map(map, options, &frame);
  ASSERT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(frame.area_px.size(), cv::Size(320, 400));
  EXPECT_DOUBLE_EQ(frame.metres_per_px, 0.125);
  EXPECT_TRUE(cv::Rect(0, 0, image.cols, image.rows).contains(frame.area_px.br() - cv::Point(1, 1)));
  // Pixel of a point (x, y) in {E}: north up, east right, 8 px per metre.
  const cv::Rect area = frame.area_px;
  const auto pixel = [&](double x, double y) {
    return image.at<cv::Vec3b>(area.y + static_cast<int>((50.0 - x) * 8.0),
                               area.x + static_cast<int>(y * 8.0));
  };
  const cv::Point2d corner = frame.to_px(Vec2(50.0, 0.0));
  EXPECT_DOUBLE_EQ(corner.x, area.x);
  EXPECT_DOUBLE_EQ(corner.y, area.y);
  const cv::Vec3b dry = pixel(47.0, 30.0);
  const cv::Vec3b water = pixel(20.0, 30.0);
  EXPECT_GT(dry[2], dry[0]) << "dry land is sand coloured";  // more red than blue
  EXPECT_GT(water[0], water[2]) << "water is blue";
  EXPECT_TRUE(is_colour(pixel(20.0, 5.0), {30, 30, 220}, 40)) << "the trajectory runs north along y = 5";
  EXPECT_FALSE(is_colour(pixel(20.0, 20.0), {30, 30, 220}, 40));
}

TEST(RenderMap, ShrinksLargeMapsAndRejectsBadOptions) {
  const HeightMap big = HeightMap::filled(2000, 1000, 0.1, Vec2::Zero(), 5.0f);
  RenderOptions options;
  options.max_side_px = 500;
  options.colour_bar = false;
  const cv::Mat image = render_map(big, options);
  EXPECT_LT(image.rows, 700);
  EXPECT_LT(image.cols, 500);
  options.max_side_px = 10;
  EXPECT_THROW(render_map(big, options), std::invalid_argument);
}

TEST(RenderProfile, BottomBelowSurfaceOnADownwardAxis) {
  const HeightMap map = test_map();
  ProfileOptions options;
  options.width_px = 500;
  options.height_px = 300;
  options.trajectory_E_m = {Eigen::Vector3d(10.0, 20.0, 2.0), Eigen::Vector3d(30.0, 20.0, 2.0)};
  // South to north through the dry strip: 0..40 m water 10 m deep, 40..50 m dry (-1 m).
  const cv::Mat image = render_profile(map, Vec2(0.0, 20.0), Vec2(50.0, 20.0), options);
  ASSERT_EQ(image.type(), CV_8UC3);
  const int left = 75, top = 50;
  // Depth axis: z from -1 - pad to 10 + pad over 300 px, pad = 0.08 * 11.
  const double z_top = -1.0 - 0.88, z_bottom = 10.0 + 0.88;
  const auto at = [&](double s_m, double z_m) {
    return image.at<cv::Vec3b>(top + static_cast<int>((z_m - z_top) / (z_bottom - z_top) * 300.0),
                               left + static_cast<int>(s_m / 50.0 * 500.0));
  };
  const cv::Vec3b solid(70, 105, 140);
  const cv::Vec3b water(250, 232, 205);
  EXPECT_TRUE(is_colour(at(20.0, 10.5), solid, 2)) << "below the bottom";
  EXPECT_TRUE(is_colour(at(20.0, 5.0), water, 2)) << "between the surface and the bottom";
  EXPECT_TRUE(is_colour(at(20.0, -0.5), {255, 255, 255}, 2)) << "above the surface";
  EXPECT_TRUE(is_colour(at(45.0, -0.5), solid, 2)) << "the dry strip stands above the surface";
  EXPECT_TRUE(is_colour(at(20.0, 2.0), {30, 30, 220}, 60)) << "the trajectory at 2 m";
  EXPECT_THROW(render_profile(map, Vec2(1.0, 1.0), Vec2(1.0, 1.0)), std::invalid_argument);
}

TEST(Render, WritesPng) {
  const auto path = std::filesystem::temp_directory_path() / "devre_render_test_map.png";
  ASSERT_NO_THROW(devre::image::write_png(path, render_map(test_map())));
  const cv::Mat back = devre::image::read_png(path);
  EXPECT_EQ(back.type(), CV_8UC3);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace devre::world
