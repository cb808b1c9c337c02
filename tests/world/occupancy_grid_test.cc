// The mapper's core without DDS: a lateral sonar run along a wall (readings from the world core's
// cone model, as the sonar publishes them) marks the wall's cells occupied, the water in front free
// and what lies behind unknown; the grid's layout is the map/local one.

#include "world/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "devre/units.h"
#include "world/ray_tracer.h"
#include "world/sonar.h"

namespace devre::world {
namespace {


// A basin 10 m deep, x in [-10, 20], y in [-15, 15] at 0.1 m, dry where `solid(x, y)`.
template <typename Solid>
HeightMap basin(Solid solid) {
  HeightMap map = HeightMap::filled(300, 300, 0.1, Vec2(20.0, -15.0), 10.0f);
  for (int r = 0; r < map.rows(); ++r) {
    for (int c = 0; c < map.cols(); ++c) {
      const Vec2 p = map.cell_center_E_m(r, c);
      if (solid(p.x(), p.y())) map.set_depth_cell_m(r, c, -1.0f);
    }
  }
  return map;
}

// GARBI's port transducer (scenarios/vehicles/garbi.yaml).
Transducer port_transducer() {
  Transducer t;
  t.mount_G_m = Eigen::Vector3d(0.0, -0.35, 0.0);
  t.axis_G = -Eigen::Vector3d::UnitY();
  t.aperture_deg = 15.0;
  t.min_range_m = 0.3;
  t.max_range_m = 30.0;
  return t;
}

// Runs the vehicle east along x = 0 at 3 m from y0 to y1, every 0.1 m, feeding the port readings.
void run_along(const HeightMap& map, OccupancyGrid& grid, double y0, double y1) {
  const GridTracer tracer(map);
  const SonarBeam beam(port_transducer(), ConeSampling{3, 8});
  Pose pose;
  pose.theta_rad = Eigen::Vector3d(0.0, 0.0, kPi / 2);  // heading east: port looks north
  for (double y = y0; y <= y1 + 1e-9; y += 0.1) {
    pose.r_E_m = Eigen::Vector3d(0.0, y, 3.0);
    const SonarReading r = beam.measure(tracer, pose);
    BeamInput in;
    in.echo = r.status == EchoStatus::kEcho;
    in.blanked = r.status == EchoStatus::kBlanked;
    in.range_m = r.range_m;
    in.max_range_m = beam.transducer().max_range_m;
    in.aperture_deg = beam.transducer().aperture_deg;
    in.mount_G_m = beam.transducer().mount_G_m;
    in.axis_G = beam.transducer().axis_G;
    const auto b = beam_in_plane(in, Vec2(0.0, y), kPi / 2);
    ASSERT_TRUE(b.has_value());
    grid.update(*b);
  }
}

TEST(OccupancyGrid, WallAlongTheTrackIsOccupiedTheWaterInFrontFreeAndBehindItUnknown) {
  const HeightMap map = basin([](double x, double) { return x >= 10.0; });
  OccupancyGrid grid = OccupancyGrid::centred(Vec2::Zero(), Vec2(40.0, 40.0), 0.25);
  ASSERT_EQ(grid.size_x(), 160);
  ASSERT_EQ(grid.size_y(), 160);
  run_along(map, grid, -8.0, 8.0);
  EXPECT_EQ(grid.beams(), 161u);
  for (double y = -6.0; y <= 6.0; y += 0.25) {
    SCOPED_TRACE("y = " + std::to_string(y));
    // The wall's first row of cells, x in [10, 10.25).
    const auto wall = grid.cell_at(Vec2(10.1, y));
    ASSERT_TRUE(wall.has_value());
    EXPECT_GT(static_cast<int>(grid.occupancy(wall->x(), wall->y())), 50);
    EXPECT_NE(grid.occupancy(wall->x(), wall->y()), 255);
    // The water between the track and the wall.
    for (double x = 1.0; x <= 9.25; x += 0.25) {
      const auto c = grid.cell_at(Vec2(x, y));
      EXPECT_LT(static_cast<int>(grid.occupancy(c->x(), c->y())), 20) << "x = " << x;
    }
    // Behind the wall nothing is seen; south of the track (starboard, not fed) neither.
    const auto behind = grid.cell_at(Vec2(12.0, y));
    EXPECT_EQ(grid.occupancy(behind->x(), behind->y()), 255);
    const auto south = grid.cell_at(Vec2(-3.0, y));
    EXPECT_EQ(grid.occupancy(south->x(), south->y()), 255);
  }
  // Many hits: clamped at max.
  const auto wall = grid.cell_at(Vec2(10.1, 0.0));
  EXPECT_LE(grid.log_odds(wall->x(), wall->y()), grid.params().max + 1e-6);
  EXPECT_GE(grid.log_odds(wall->x(), wall->y()), grid.params().max - 1e-6);
}

TEST(OccupancyGrid, WallSeenObliquelyIsDrawnAsTheWallNotAsAComb) {
  // A wall at 45 deg to the beam: x + y >= 14. The beam's chords at the echo's axial distance stick
  // out of the wall into the water; earlier beams found that water free, so it stays free.
  const HeightMap map = basin([](double x, double y) { return x + y >= 14.0; });
  OccupancyGrid grid = OccupancyGrid::centred(Vec2::Zero(), Vec2(40.0, 40.0), 0.25);
  run_along(map, grid, -8.0, 4.0);
  int water = 0, water_occupied = 0, wall = 0, wall_occupied = 0;
  // Along the part of the wall the beams swept: y in [-6, 2] at the track's side... the cone hits
  // the wall north of the track at x = 14 - y.
  for (double y = -4.0; y <= 2.0; y += 0.25) {
    const double x_wall = 14.0 - y;               // the wall point due north of (0, y)
    for (double d = 0.75; d <= 1.5; d += 0.25) {  // perpendicular distance into the water
      const auto c = grid.cell_at(Vec2(x_wall - d / std::sqrt(2.0), y - d / std::sqrt(2.0)));
      if (grid.known(c->x(), c->y())) {
        ++water;
        water_occupied += grid.occupancy(c->x(), c->y()) > 50 ? 1 : 0;
      }
    }
    const auto w = grid.cell_at(Vec2(x_wall + 0.1, y + 0.1));  // just inside
    if (grid.known(w->x(), w->y())) {
      ++wall;
      wall_occupied += grid.occupancy(w->x(), w->y()) > 50 ? 1 : 0;
    }
  }
  ASSERT_GT(water, 40);
  ASSERT_GT(wall, 10);
  EXPECT_LE(water_occupied, water / 10) << water_occupied << " of " << water << " water cells occupied";
  EXPECT_GE(wall_occupied, wall * 7 / 10) << wall_occupied << " of " << wall << " wall cells occupied";
}

TEST(OccupancyGrid, NoEchoClearsTheConeAndBlankedChangesNothing) {
  OccupancyGrid grid(80, 80, 0.25, Vec2(-10.0, -10.0));
  SonarBeam2D b;
  b.kind = SonarBeam2D::Kind::kBlanked;
  b.apex_E_m = Vec2::Zero();
  b.azimuth_rad = 0.0;
  b.half_aperture_rad = 10.0 * kPi / 180.0;
  b.max_range_m = 8.0;
  EXPECT_EQ(grid.update(b), 0u);
  EXPECT_EQ(grid.known_cells(), 0u);
  b.kind = SonarBeam2D::Kind::kNoEcho;
  EXPECT_GT(grid.update(b), 20u);
  const auto ahead = grid.cell_at(Vec2(5.0, 0.0));
  EXPECT_LT(grid.log_odds(ahead->x(), ahead->y()), 0.0f);
  const auto beyond = grid.cell_at(Vec2(9.0, 0.0));
  EXPECT_FALSE(grid.known(beyond->x(), beyond->y()));
  const auto aside = grid.cell_at(Vec2(5.0, 3.0));  // 31 deg off the axis
  EXPECT_FALSE(grid.known(aside->x(), aside->y()));
  const auto behind = grid.cell_at(Vec2(-2.0, 0.0));
  EXPECT_FALSE(grid.known(behind->x(), behind->y()));
  // Far off the grid: nothing, and no overflow.
  SonarBeam2D far = b;
  far.apex_E_m = Vec2(1e12, -1e12);
  EXPECT_EQ(grid.update(far), 0u);
  // With no_echo_is_free off, a silent beam says nothing.
  LogOddsParams p;
  p.no_echo_is_free = false;
  OccupancyGrid quiet(80, 80, 0.25, Vec2(-10.0, -10.0), p);
  EXPECT_EQ(quiet.update(b), 0u);
}

TEST(OccupancyGrid, LayoutIsTheLocalMapOne) {
  // 4 cells along x (north), 6 along y (east); origin = south-west corner.
  OccupancyGrid grid(4, 6, 0.5, Vec2(10.0, 20.0));
  const auto c = grid.cell_at(Vec2(11.2, 22.7));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->x(), 2);
  EXPECT_EQ(c->y(), 5);
  EXPECT_FALSE(grid.cell_at(Vec2(9.99, 21.0)).has_value());
  EXPECT_FALSE(grid.cell_at(Vec2(12.0, 21.0)).has_value());
  EXPECT_TRUE(grid.cell_center_E_m(2, 5).isApprox(Vec2(11.25, 22.75)));
  // An echo straight north from the south-west corner hits the cell column j = 0.
  SonarBeam2D b;
  b.kind = SonarBeam2D::Kind::kEcho;
  b.apex_E_m = Vec2(10.0, 20.25);
  b.azimuth_rad = 0.0;
  b.half_aperture_rad = 0.01;
  b.range_m = 1.25;
  b.max_range_m = 5.0;
  grid.update(b);
  const auto occupancy = grid.occupancy();
  ASSERT_EQ(occupancy.size(), 24u);
  EXPECT_LT(occupancy[0 * 6 + 0], 50);   // i = 0: free
  EXPECT_GT(occupancy[2 * 6 + 0], 50);   // i = 2 (x 11..11.5): the echo at 1.25 m
  EXPECT_EQ(occupancy[3 * 6 + 0], 255);  // beyond: unknown
  EXPECT_EQ(occupancy[0 * 6 + 3], 255);  // beside: unknown
  EXPECT_EQ(grid.occupancy(2, 0), occupancy[12]);
}

TEST(OccupancyGrid, BeamsAreRotatedByTheHeadingAndDownLookingOnesIgnored) {
  BeamInput port;
  port.echo = true;
  port.range_m = 4.0;
  port.max_range_m = 30.0;
  port.aperture_deg = 15.0;
  port.mount_G_m = Eigen::Vector3d(0.0, -0.35, 0.0);
  port.axis_G = -Eigen::Vector3d::UnitY();
  const auto b = beam_in_plane(port, Vec2(35.0, 20.0), kPi / 2);  // heading east
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->kind, SonarBeam2D::Kind::kEcho);
  EXPECT_TRUE(b->apex_E_m.isApprox(Vec2(35.35, 20.0), 1e-12));
  EXPECT_NEAR(b->azimuth_rad, 0.0, 1e-12);  // port of east is north
  EXPECT_NEAR(b->half_aperture_rad, 7.5 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(b->range_m, 4.0);
  // A beam tilted 30 deg down: the horizontal reach is cos(30 deg) of the axial one.
  BeamInput tilted = port;
  tilted.axis_G = Eigen::Vector3d(0.0, -std::cos(kPi / 6), std::sin(kPi / 6));
  const auto t = beam_in_plane(tilted, Vec2::Zero(), 0.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->range_m, 4.0 * std::cos(kPi / 6), 1e-12);
  EXPECT_NEAR(t->azimuth_rad, -kPi / 2, 1e-12);  // heading north: port is west
  BeamInput down = port;
  down.axis_G = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(beam_in_plane(down, Vec2::Zero(), 0.0).has_value());
  down.axis_G = Eigen::Vector3d(0.6, 0.0, 0.8);  // |z| = 0.8 > 0.7
  EXPECT_FALSE(beam_in_plane(down, Vec2::Zero(), 0.0).has_value());
  EXPECT_TRUE(beam_in_plane(down, Vec2::Zero(), 0.0, 0.9).has_value());
}

TEST(OccupancyGrid, RendersFreeWhiteOccupiedBlackUnknownGrey) {
  const HeightMap map = basin([](double x, double) { return x >= 10.0; });
  OccupancyGrid grid = OccupancyGrid::centred(Vec2::Zero(), Vec2(40.0, 40.0), 0.25);
  run_along(map, grid, -8.0, 8.0);
  const cv::Mat image = grid.render({Vec2(0.0, -8.0), Vec2(0.0, 8.0)}, "wall");
  ASSERT_EQ(image.type(), CV_8UC3);
  EXPECT_GE(std::max(image.cols, image.rows), 800);
  // A cell's centre pixel: 5 px per cell, the map area's top-left at (70, 48), north up.
  auto pixel = [&](double x, double y) {
    const auto c = grid.cell_at(Vec2(x, y));
    return image.at<cv::Vec3b>(48 + (grid.size_x() - 1 - c->x()) * 5 + 2, 70 + c->y() * 5 + 2);
  };
  EXPECT_EQ(pixel(5.0, 3.0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(pixel(10.1, 3.0), cv::Vec3b(0, 0, 0));
  const cv::Vec3b unknown = pixel(15.0, 3.0);
  EXPECT_EQ(unknown[0], unknown[1]);
  EXPECT_GT(unknown[0], 100);
  EXPECT_LT(unknown[0], 200);
}

TEST(OccupancyGrid, RejectsImpossibleGrids) {
  EXPECT_THROW(OccupancyGrid(0, 5, 0.25, Vec2::Zero()), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.0, Vec2::Zero()), std::invalid_argument);
  LogOddsParams p;
  p.miss = 0.1;
  EXPECT_THROW(OccupancyGrid(5, 5, 0.25, Vec2::Zero(), p), std::invalid_argument);
}

}  // namespace
}  // namespace devre::world
