// HeightMap: grid layout (north up, origin = north-west corner), conversions, sampling, and the
// gray-level <-> depth mapping of world images.

#include "world/height_map.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <stdexcept>

#include "world/world_file.h"

namespace devre::world {
namespace {

// 4 rows x 3 cols, 2 m cells, north-west corner at (10, -4): x in [2, 10], y in [-4, 2].
HeightMap small_map() {
  std::vector<float> depth_m(12);
  for (int i = 0; i < 12; ++i) depth_m[static_cast<std::size_t>(i)] = static_cast<float>(i + 1);
  return HeightMap(4, 3, 2.0, Vec2(10.0, -4.0), depth_m);
}

TEST(HeightMap, ExtentFollowsTheNorthWestOrigin) {
  const HeightMap map = small_map();
  EXPECT_DOUBLE_EQ(map.x_max_m(), 10.0);
  EXPECT_DOUBLE_EQ(map.x_min_m(), 2.0);
  EXPECT_DOUBLE_EQ(map.y_min_m(), -4.0);
  EXPECT_DOUBLE_EQ(map.y_max_m(), 2.0);
}

TEST(HeightMap, RowZeroIsNorthColumnZeroIsWest) {
  const HeightMap map = small_map();
  const auto nw = map.cell_at(9.9, -3.9);
  ASSERT_TRUE(nw);
  EXPECT_EQ(nw->row, 0);
  EXPECT_EQ(nw->col, 0);
  const auto se = map.cell_at(2.1, 1.9);
  ASSERT_TRUE(se);
  EXPECT_EQ(se->row, 3);
  EXPECT_EQ(se->col, 2);
  // East grows with the column, south with the row.
  EXPECT_EQ(map.cell_at(9.0, -1.0)->col, 1);
  EXPECT_EQ(map.cell_at(7.0, -3.0)->row, 1);
}

TEST(HeightMap, PointsOffTheMapHaveNoCell) {
  const HeightMap map = small_map();
  EXPECT_FALSE(map.cell_at(10.1, 0.0));
  EXPECT_FALSE(map.cell_at(1.9, 0.0));
  EXPECT_FALSE(map.cell_at(5.0, -4.1));
  EXPECT_FALSE(map.cell_at(5.0, 2.0));  // the east edge is open
  EXPECT_FALSE(map.cell_at(std::nan(""), 0.0));
  EXPECT_FALSE(map.depth_at(0.0, 0.0));
  EXPECT_FALSE(map.depth_bilinear(0.0, 0.0));
}

TEST(HeightMap, CellCentresRoundTrip) {
  const HeightMap map = small_map();
  EXPECT_EQ(map.cell_center_E_m(0, 0), Vec2(9.0, -3.0));
  EXPECT_EQ(map.cell_center_E_m(3, 2), Vec2(3.0, 1.0));
  for (int r = 0; r < map.rows(); ++r) {
    for (int c = 0; c < map.cols(); ++c) {
      const Vec2 p = map.cell_center_E_m(r, c);
      const auto cell = map.cell_at(p.x(), p.y());
      ASSERT_TRUE(cell);
      EXPECT_EQ(cell->row, r);
      EXPECT_EQ(cell->col, c);
    }
  }
}

TEST(HeightMap, DepthAtIsTheCellsDepthBilinearInterpolatesCentres) {
  const HeightMap map = small_map();
  EXPECT_DOUBLE_EQ(*map.depth_at(9.5, -3.5), 1.0);  // cell (0, 0)
  EXPECT_DOUBLE_EQ(*map.depth_at(8.5, -3.5), 1.0);
  EXPECT_DOUBLE_EQ(*map.depth_at(7.5, -1.5), 5.0);        // cell (1, 1)
  EXPECT_DOUBLE_EQ(*map.depth_bilinear(9.0, -3.0), 1.0);  // at a centre
  // Halfway between centres (0, 0) = 1 and (0, 1) = 2, and between rows 0 and 1 (+3).
  EXPECT_NEAR(*map.depth_bilinear(9.0, -2.0), 1.5, 1e-12);
  EXPECT_NEAR(*map.depth_bilinear(8.0, -2.0), 3.0, 1e-12);
  // Near the edge the edge cells hold.
  EXPECT_NEAR(*map.depth_bilinear(9.9, -3.9), 1.0, 1e-12);
  EXPECT_FLOAT_EQ(map.min_depth_m(), 1.0f);
  EXPECT_FLOAT_EQ(map.max_depth_m(), 12.0f);
}

TEST(HeightMap, RejectsBadGrids) {
  EXPECT_THROW(HeightMap(0, 3, 1.0, Vec2::Zero(), {}), std::invalid_argument);
  EXPECT_THROW(HeightMap(2, 2, 0.0, Vec2::Zero(), std::vector<float>(4, 1.0f)), std::invalid_argument);
  EXPECT_THROW(HeightMap(2, 2, -1.0, Vec2::Zero(), std::vector<float>(4, 1.0f)), std::invalid_argument);
  EXPECT_THROW(HeightMap(2, 2, 1.0, Vec2::Zero(), std::vector<float>(3, 1.0f)), std::invalid_argument);
  EXPECT_THROW(HeightMap(1, 1, 1.0, Vec2::Zero(), {std::numeric_limits<float>::quiet_NaN()}),
               std::invalid_argument);
}

TEST(WorldImage, GrayLevelsAreLinearBetweenBlackAndWhite) {
  cv::Mat gray8(1, 3, CV_8UC1);
  gray8.at<std::uint8_t>(0, 0) = 0;
  gray8.at<std::uint8_t>(0, 1) = 51;  // 1/5
  gray8.at<std::uint8_t>(0, 2) = 255;
  const HeightMap m8 = height_map_from_image(gray8, 1.0, Vec2::Zero(), 20.0, -5.0);
  EXPECT_FLOAT_EQ(m8.depth_cell_m(0, 0), 20.0f);
  EXPECT_FLOAT_EQ(m8.depth_cell_m(0, 1), 15.0f);
  EXPECT_FLOAT_EQ(m8.depth_cell_m(0, 2), -5.0f);

  cv::Mat gray16(2, 1, CV_16UC1);
  gray16.at<std::uint16_t>(0, 0) = 13107;  // 1/5 of 65535
  gray16.at<std::uint16_t>(1, 0) = 65535;
  const HeightMap m16 = height_map_from_image(gray16, 0.5, Vec2::Zero(), 10.0, 0.0);
  EXPECT_FLOAT_EQ(m16.depth_cell_m(0, 0), 8.0f);
  EXPECT_FLOAT_EQ(m16.depth_cell_m(1, 0), 0.0f);
}

TEST(WorldImage, EncodingRoundTripsWithinHalfAGrayLevel) {
  std::vector<float> depth_m = {-2.0f, 0.0f, 3.3f, 9.99f, 10.0f, 12.0f};
  const HeightMap map(2, 3, 0.1, Vec2::Zero(), depth_m);
  const cv::Mat gray = image_from_height_map(map, CV_16U, 10.0, -2.0);
  ASSERT_EQ(gray.type(), CV_16UC1);
  const HeightMap back = height_map_from_image(gray, 0.1, Vec2::Zero(), 10.0, -2.0);
  const double half_level_m = 0.5 * 12.0 / 65535.0;
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(back.depths_m()[static_cast<std::size_t>(i)], depth_m[static_cast<std::size_t>(i)],
                half_level_m + 1e-6);
  }
  EXPECT_FLOAT_EQ(back.depths_m()[5], 10.0f);  // deeper than black saturates at black
  EXPECT_THROW(height_map_from_image(cv::Mat(2, 2, CV_8UC3), 1.0, Vec2::Zero(), 1.0, 0.0),
               std::invalid_argument);
  EXPECT_THROW(height_map_from_image(cv::Mat(2, 2, CV_32FC1), 1.0, Vec2::Zero(), 1.0, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace devre::world
