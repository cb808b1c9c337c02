// Sonar cone model: the ray fan, the pose rotation, the axial reading against a flat bottom and a
// wall, the cone's edge (a pillar just inside is seen, one just outside is not), and the statuses.

#include "world/sonar.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "devre/units.h"

namespace devre::world {
namespace {

constexpr double kDeg = kPi / 180.0;

TEST(SonarBeam, RayFanCoversTheConeUpToItsEdge) {
  Transducer t;
  t.axis_G = Eigen::Vector3d(1.0, 1.0, 0.0);
  t.aperture_deg = 24.0;
  const SonarBeam beam(t, ConeSampling{4, 12});
  ASSERT_EQ(beam.ray_count(), 1 + 4 * 12);
  const Eigen::Vector3d axis = t.axis_G.normalized();
  EXPECT_NEAR((beam.directions_G()[0] - axis).norm(), 0.0, 1e-12);
  double widest_deg = 0.0;
  for (int i = 0; i < beam.ray_count(); ++i) {
    const Eigen::Vector3d& d = beam.directions_G()[static_cast<std::size_t>(i)];
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const double angle_deg = std::atan2(d.cross(axis).norm(), d.dot(axis)) / kDeg;
    EXPECT_NEAR(std::cos(angle_deg * kDeg), beam.axial_cos()[static_cast<std::size_t>(i)], 1e-9);
    // Rings at 3, 6, 9, 12 degrees.
    const int ring = i == 0 ? 0 : 1 + (i - 1) / 12;
    EXPECT_NEAR(angle_deg, 3.0 * ring, 1e-9) << "ray " << i;
    widest_deg = std::max(widest_deg, angle_deg);
  }
  EXPECT_NEAR(widest_deg, 12.0, 1e-9);  // the outermost ring is exactly the cone's edge
}

TEST(SonarBeam, RejectsBadTransducers) {
  Transducer t;
  t.aperture_deg = 0.0;
  EXPECT_THROW(SonarBeam(t, {}), std::invalid_argument);
  t = Transducer{};
  t.axis_G = Eigen::Vector3d::Zero();
  EXPECT_THROW(SonarBeam(t, {}), std::invalid_argument);
  t = Transducer{};
  t.max_range_m = t.min_range_m;
  EXPECT_THROW(SonarBeam(t, {}), std::invalid_argument);
  EXPECT_THROW(SonarBeam(Transducer{}, ConeSampling{2, 0}), std::invalid_argument);
}

TEST(SonarBeam, ReadsTransducerAndSamplingFromConfig) {
  const ConfigNode node = ConfigNode::load_string(
      "mount_G_m: [0.5, 0, 0.1]\naxis_G: [0, 2, 0]\naperture_deg: 12\nmin_range_m: 0.5\nmax_range_m: 40\n"
      "rings: 2\nrays_per_ring: 6\n",
      "sonar.yaml");
  const Transducer t = Transducer::from_config(node);
  EXPECT_EQ(t.mount_G_m, Eigen::Vector3d(0.5, 0.0, 0.1));
  EXPECT_EQ(t.axis_G, Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_EQ(t.aperture_deg, 12.0);
  EXPECT_EQ(t.max_range_m, 40.0);
  const ConeSampling s = ConeSampling::from_config(node);
  EXPECT_EQ(s.rings, 2);
  EXPECT_EQ(s.rays_per_ring, 6);

  const ConfigNode bad = ConfigNode::load_string("aperture_deg: 0\n", "bad.yaml");
  try {
    Transducer::from_config(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "aperture_deg");
    EXPECT_EQ(e.line(), 1);
  }
  const ConfigNode short_range = ConfigNode::load_string("min_range_m: 5\nmax_range_m: 2\n", "bad.yaml");
  EXPECT_THROW(Transducer::from_config(short_range), ConfigError);
}

TEST(Pose, RotationIsFossenZyx) {
  const auto rotate = [](double roll, double pitch, double yaw, const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return rotation_G_to_E(Eigen::Vector3d(roll, pitch, yaw)) * v;
  };
  // Yaw 90 degrees: forward points east.
  EXPECT_NEAR((rotate(0, 0, kPi / 2, Eigen::Vector3d::UnitX()) - Eigen::Vector3d::UnitY()).norm(), 0.0,
              1e-12);
  // Pitch 90 degrees, nose up: forward points up (-z).
  EXPECT_NEAR((rotate(0, kPi / 2, 0, Eigen::Vector3d::UnitX()) + Eigen::Vector3d::UnitZ()).norm(), 0.0,
              1e-12);
  // Roll 90 degrees, starboard down: the starboard axis points down (+z).
  EXPECT_NEAR((rotate(kPi / 2, 0, 0, Eigen::Vector3d::UnitY()) - Eigen::Vector3d::UnitZ()).norm(), 0.0,
              1e-12);
  // Order: yaw applied last (R = Rz Ry Rx). Pitch up 90 then yaw 90: the starboard axis points south.
  EXPECT_NEAR((rotate(0, kPi / 2, kPi / 2, Eigen::Vector3d::UnitY()) + Eigen::Vector3d::UnitX()).norm(), 0.0,
              1e-12);
}

// 0.05 m cells, x in [-20, 20], y in [-20, 20], flat at `depth_m`.
HeightMap fine_map(float depth_m) {
  return HeightMap::filled(800, 800, 0.05, Vec2(20.0, -20.0), depth_m);
}

// Sets every cell whose centre lies in the box to `depth_m`.
void fill_box(HeightMap& map, double x0, double x1, double y0, double y1, float depth_m) {
  for (int r = 0; r < map.rows(); ++r) {
    for (int c = 0; c < map.cols(); ++c) {
      const Vec2 p = map.cell_center_E_m(r, c);
      if (p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1) map.set_depth_cell_m(r, c, depth_m);
    }
  }
}

TEST(SonarBeam, DownwardBeamReadsAFlatBottom) {
  const GridTracer tracer(fine_map(10.0f));
  Transducer t;
  t.axis_G = Eigen::Vector3d::UnitZ();
  t.aperture_deg = 20.0;
  const SonarBeam beam(t, ConeSampling{3, 8});
  Pose pose;
  pose.r_E_m = Eigen::Vector3d(1.0, 2.0, 2.5);
  const SonarReading reading = beam.measure(tracer, pose);
  ASSERT_EQ(reading.status, EchoStatus::kEcho);
  EXPECT_NEAR(reading.range_m, 7.5, 0.01);  // every ray of the cone has the same axial distance
  EXPECT_NEAR(reading.hit_E_m.z(), 10.0, 0.01);
}

TEST(SonarBeam, HorizontalBeamReadsAWall) {
  HeightMap map = fine_map(50.0f);
  fill_box(map, 12.0, 20.0, -20.0, 20.0, -1.0f);  // a wall facing south at x = 12
  fill_box(map, -20.0, 20.0, 15.0, 20.0, -1.0f);  // and one facing west at y = 15
  const GridTracer tracer(map);
  Transducer t;
  t.mount_G_m = Eigen::Vector3d(0.5, 0.0, 0.0);
  t.aperture_deg = 10.0;
  t.max_range_m = 30.0;
  const SonarBeam beam(t, ConeSampling{3, 8});
  Pose pose;
  pose.r_E_m = Eigen::Vector3d(2.0, 0.0, 3.0);
  const SonarReading north = beam.measure(tracer, pose);
  ASSERT_EQ(north.status, EchoStatus::kEcho);
  EXPECT_NEAR(north.range_m, 9.5, 0.01);  // 12 - 2 - 0.5 m of mount
  EXPECT_NEAR(north.hit_E_m.x(), 12.0, 0.01);
  // Turned east (yaw 90 degrees), the same transducer sees the other wall.
  pose.theta_rad = Eigen::Vector3d(0.0, 0.0, kPi / 2);
  const SonarReading east = beam.measure(tracer, pose);
  ASSERT_EQ(east.status, EchoStatus::kEcho);
  EXPECT_NEAR(east.range_m, 14.5, 0.01);
}

TEST(SonarBeam, PillarJustInsideTheConeEdgeIsSeenJustOutsideIsNot) {
  // Beam along +x at 5 m depth, half aperture 15 degrees; the edge ray towards +y runs at
  // y = x * tan(15 deg): 2.679 m at x = 10 and 2.733 m at x = 10.2.
  Transducer t;
  t.aperture_deg = 30.0;
  t.max_range_m = 20.0;
  const ConeSampling sampling{3, 8};  // 8 per ring: one edge ray lies in the horizontal plane
  const SonarBeam beam(t, sampling);
  Pose pose;
  pose.r_E_m = Eigen::Vector3d(0.0, 0.0, 5.0);
  const double tan_edge = std::tan(15.0 * kDeg);

  {
    HeightMap map = fine_map(50.0f);
    fill_box(map, 10.0, 10.2, 2.55, 2.75, -1.0f);  // 0.2 m pillar straddling the edge, mostly inside
    ASSERT_LT(2.55 / 10.0, tan_edge);
    const SonarReading r = beam.measure(GridTracer(map), pose);
    ASSERT_EQ(r.status, EchoStatus::kEcho);
    EXPECT_NEAR(r.range_m, 10.0, 0.01);
  }
  {
    HeightMap map = fine_map(50.0f);
    fill_box(map, 10.0, 10.2, 2.75, 2.95, -1.0f);  // the same pillar 0.2 m further out
    ASSERT_GT(2.75 / 10.2, tan_edge);              // every point of it is outside the cone
    const SonarReading r = beam.measure(GridTracer(map), pose);
    EXPECT_EQ(r.status, EchoStatus::kNoEcho);
  }
}

TEST(SonarBeam, BlankedAndNoEcho) {
  HeightMap map = fine_map(50.0f);
  fill_box(map, 12.0, 20.0, -20.0, 20.0, -1.0f);
  const GridTracer tracer(map);
  Transducer t;
  t.min_range_m = 0.5;
  t.max_range_m = 8.0;
  const SonarBeam beam(t, ConeSampling{2, 6});
  Pose pose;
  pose.r_E_m = Eigen::Vector3d(11.8, 0.0, 3.0);  // 0.2 m from the wall
  const SonarReading close = beam.measure(tracer, pose);
  EXPECT_EQ(close.status, EchoStatus::kBlanked);
  EXPECT_NEAR(close.range_m, 0.2, 0.01);
  pose.r_E_m.x() = 2.0;  // 10 m away, beyond max range
  EXPECT_EQ(beam.measure(tracer, pose).status, EchoStatus::kNoEcho);
  pose.r_E_m.x() = 5.0;  // 7 m away
  const SonarReading echo = beam.measure(tracer, pose);
  EXPECT_EQ(echo.status, EchoStatus::kEcho);
  EXPECT_NEAR(echo.range_m, 7.0, 0.01);
}

TEST(SonarBeam, AxialNotSlantDistance) {
  // A tilted wall seen off-axis: the nearest impact is on an edge ray, and the reading is that
  // impact's distance projected on the axis.
  HeightMap map = fine_map(50.0f);
  fill_box(map, -20.0, 20.0, 6.0, 20.0, -1.0f);  // wall at y = 6, parallel to the axis (+x)
  const GridTracer tracer(map);
  Transducer t;
  t.aperture_deg = 40.0;
  t.max_range_m = 30.0;
  const SonarBeam beam(t, ConeSampling{1, 4});
  Pose pose;
  pose.r_E_m = Eigen::Vector3d(0.0, 0.0, 5.0);
  const SonarReading r = beam.measure(tracer, pose);
  ASSERT_EQ(r.status, EchoStatus::kEcho);
  // The +y edge ray (20 degrees) meets the wall 6 / sin(20) m along it, 6 / tan(20) m along the axis.
  EXPECT_NEAR(r.slant_range_m, 6.0 / std::sin(20.0 * kDeg), 0.01);
  EXPECT_NEAR(r.range_m, 6.0 / std::tan(20.0 * kDeg), 0.01);
}

}  // namespace
}  // namespace devre::world
