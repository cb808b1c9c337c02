// The hull as a posed box: its points, what is inside it, two hulls touching, and a ray's entry,
// each against what the geometry gives by hand (a box turned 90 degrees is the same box with L
// and W exchanged; a ray's entry is the face's distance along it).

#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/hull.h"

namespace devre::dynamics {
namespace {

const Eigen::Vector3d kGarbi(1.3, 0.7, 0.9);

Vector6d pose(double x, double y, double z, double yaw_deg = 0.0) {
  Vector6d eta;
  eta << x, y, z, 0.0, 0.0, yaw_deg * M_PI / 180.0;
  return eta;
}

TEST(HullBox, ItsPointsAreTheCornersAndFaceCentresPosedInE) {
  const HullBox h(kGarbi);
  ASSERT_EQ(h.points_G_m().size(), 14u);
  const auto pts = h.points_E_m(pose(10, 20, 3, 90));
  double max_x = -1e9, max_y = -1e9;
  for (const auto& p : pts) {
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  // Turned to the east: its length lies along y, its width along x.
  EXPECT_NEAR(max_x, 10 + 0.35, 1e-12);
  EXPECT_NEAR(max_y, 20 + 0.65, 1e-12);
}

TEST(HullBox, InsideIsWithinHalfTheDimensionsInItsOwnFrame) {
  const HullBox h(kGarbi);
  const Vector6d east = pose(0, 0, 0, 90);
  EXPECT_TRUE(h.contains(east, {0.3, 0.6, 0.4}));
  EXPECT_FALSE(h.contains(east, {0.6, 0.3, 0.0})) << "0.6 m north of an eastward hull is outside its 0.35 m half-width";
  EXPECT_TRUE(h.contains(east, {0.35, 0.65, 0.45})) << "a corner counts";
}

TEST(HullBox, TwoHullsTouchWhenTheirBoxesOverlap) {
  const HullBox a(kGarbi), b(kGarbi);
  // Side by side, both heading north: they touch at 0.7 m between centres, not at 0.71 m.
  EXPECT_TRUE(a.touches(pose(0, 0, 0), b, pose(0, 0.7, 0)));
  EXPECT_FALSE(a.touches(pose(0, 0, 0), b, pose(0, 0.71, 0)));
  // Nose to tail: 1.3 m.
  EXPECT_TRUE(a.touches(pose(0, 0, 0), b, pose(1.29, 0, 0)));
  EXPECT_FALSE(a.touches(pose(0, 0, 0), b, pose(1.31, 0, 0)));
  // One across the other's bow (a T): b turned east, 1.0 m ahead: a's bow face centre at
  // 0.65 m, b's half-width 0.35 m, so they meet at 1.0 m.
  EXPECT_TRUE(a.touches(pose(0, 0, 0), b, pose(0.99, 0, 0, 90)));
  EXPECT_FALSE(a.touches(pose(0, 0, 0), b, pose(1.01, 0, 0, 90)));
  EXPECT_FALSE(a.touches(pose(0, 0, 0), b, pose(30, 0, 0)));
}

TEST(HullBox, ARayEntersAtTheFacesDistanceAndMissesBesideIt) {
  const HullBox h(kGarbi);
  const Vector6d at = pose(10, 0, 3);
  // From the south along +x: the stern face at x = 10 - 0.65.
  const auto t = h.ray_entry(at, {0, 0, 3}, {1, 0, 0});
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 9.35, 1e-12);
  // At 45 degrees onto the starboard face: y = 0.35 at distance (4 - 0.35) * sqrt(2).
  const auto slant = h.ray_entry(pose(0, 0, 3), {0, 4, 3}, Eigen::Vector3d(0.0, -1.0, 0.0));
  ASSERT_TRUE(slant.has_value());
  EXPECT_NEAR(*slant, 4 - 0.35, 1e-12);
  const Eigen::Vector3d d = Eigen::Vector3d(1, -1, 0).normalized();
  const auto diag = h.ray_entry(pose(0, 0, 3), {-4, 4, 3}, d);
  ASSERT_TRUE(diag.has_value());
  // At x = -0.65 (the stern's plane) it is still 0.65 m to starboard, outside the 0.35 m
  // half-width: it enters through the starboard face, y = 0.35, at x = -0.35.
  EXPECT_NEAR(*diag, (4 - 0.35) * std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(h.ray_entry(at, {0, 0.5, 3}, {1, 0, 0}).has_value()) << "0.5 m to starboard passes beside it";
  EXPECT_FALSE(h.ray_entry(at, {0, 0, 3}, {-1, 0, 0}).has_value()) << "behind the ray";
  const auto inside = h.ray_entry(at, {10, 0, 3}, {0, 1, 0});
  ASSERT_TRUE(inside.has_value());
  EXPECT_EQ(*inside, 0.0);
}

}  // namespace
}  // namespace devre::dynamics
