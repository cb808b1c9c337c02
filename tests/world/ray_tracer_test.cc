// Ray tracers: analytic cases (flat bottom, wall, surface, map edge) for both, and agreement of the
// accelerated GridTracer with the BruteForceMarcher reference on 10,000 random rays over a random
// world with steep walls and pillars.

#include "world/ray_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace devre::world {
namespace {

// 100 x 100 cells of 0.5 m, flat at `depth_m`: x in [-25, 25], y in [-25, 25].
HeightMap flat_map(float depth_m) {
  return HeightMap::filled(100, 100, 0.5, Vec2(25.0, -25.0), depth_m);
}

Ray make_ray(const Eigen::Vector3f& origin_E_m, const Eigen::Vector3f& direction_E,
             float max_range_m = 100.0f) {
  return Ray{origin_E_m, direction_E.normalized(), max_range_m};
}

// Runs a check against both tracers.
template <typename Check>
void for_both(const HeightMap& map, Check check) {
  const GridTracer grid(map);
  const BruteForceMarcher brute(map);
  {
    SCOPED_TRACE("GridTracer");
    check(grid, 1e-4);
  }
  {
    SCOPED_TRACE("BruteForceMarcher");
    check(brute, brute.step_m());
  }
}

TEST(RayTracer, StraightDownOnAFlatBottom) {
  for_both(flat_map(10.0f), [](const RayTracer& tracer, double tol_m) {
    const RayHit hit = tracer.trace(make_ray({1.0f, 2.0f, 2.0f}, {0.0f, 0.0f, 1.0f}));
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.distance_m, 8.0, tol_m);
  });
}

TEST(RayTracer, SlantedOnAFlatBottom) {
  for_both(flat_map(10.0f), [](const RayTracer& tracer, double tol_m) {
    // 30 degrees below the horizontal: 8 m of depth to go = 16 m along the ray.
    const RayHit hit =
        tracer.trace(make_ray({0.0f, 0.0f, 2.0f}, {std::cos(0.5236f), 0.0f, std::sin(0.5236f)}));
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.distance_m, 16.0, tol_m + 1e-3);
  });
}

TEST(RayTracer, HorizontalOntoAVerticalWall) {
  // The cells north of x = 10 reach above the surface: a wall facing south at x = 10.
  HeightMap map = flat_map(20.0f);
  for (int r = 0; r < 30; ++r) {  // rows 0..29 cover x in [10, 25]
    for (int c = 0; c < map.cols(); ++c) map.set_depth_cell_m(r, c, -1.0f);
  }
  for_both(map, [](const RayTracer& tracer, double tol_m) {
    const RayHit north = tracer.trace(make_ray({-3.0f, 4.0f, 5.0f}, {1.0f, 0.0f, 0.0f}));
    ASSERT_TRUE(north.hit);
    EXPECT_NEAR(north.distance_m, 13.0, tol_m);
    // At 45 degrees in azimuth the wall is sqrt(2) times as far.
    const RayHit diagonal = tracer.trace(make_ray({-3.0f, 4.0f, 5.0f}, {1.0f, 1.0f, 0.0f}));
    ASSERT_TRUE(diagonal.hit);
    EXPECT_NEAR(diagonal.distance_m, 13.0 * std::sqrt(2.0), tol_m + 1e-4);
    // At the surface, z = 0, the wall is still there (it reaches above the surface).
    EXPECT_TRUE(tracer.trace(make_ray({-3.0f, 4.0f, 0.0f}, {1.0f, 0.0f, 0.0f})).hit);
    // Beyond max range: no hit.
    EXPECT_FALSE(tracer.trace(make_ray({-3.0f, 4.0f, 5.0f}, {1.0f, 0.0f, 0.0f}, 12.5f)).hit);
  });
}

TEST(RayTracer, TheSurfaceDoesNotReflect) {
  for_both(flat_map(10.0f), [](const RayTracer& tracer, double) {
    EXPECT_FALSE(tracer.trace(make_ray({0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, -1.0f})).hit);
    EXPECT_FALSE(tracer.trace(make_ray({0.0f, 0.0f, 2.0f}, {1.0f, 0.0f, -0.2f})).hit);
    EXPECT_FALSE(tracer.trace(make_ray({0.0f, 0.0f, -0.5f}, {0.0f, 0.0f, 1.0f})).hit);  // origin in the air
  });
}

TEST(RayTracer, OriginInsideTheSolidHitsAtZero) {
  for_both(flat_map(10.0f), [](const RayTracer& tracer, double) {
    const RayHit hit = tracer.trace(make_ray({0.0f, 0.0f, 12.0f}, {1.0f, 0.0f, 0.0f}));
    ASSERT_TRUE(hit.hit);
    EXPECT_EQ(hit.distance_m, 0.0f);
  });
}

TEST(RayTracer, RaysLeavingTheMapDoNotHitRaysEnteringItCan) {
  for_both(flat_map(10.0f), [](const RayTracer& tracer, double tol_m) {
    // Horizontal above the bottom: leaves the map after 25 m, no terrain outside.
    EXPECT_FALSE(tracer.trace(make_ray({0.0f, 0.0f, 5.0f}, {0.0f, 1.0f, 0.0f}, 1000.0f)).hit);
    // From 10 m west of the map at the surface, horizontally: crosses the whole map, no hit.
    EXPECT_FALSE(tracer.trace(make_ray({0.0f, -35.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 1000.0f)).hit);
    // Descending 0.7 m per metre east: enters the map at z = 7 and meets the bottom (z = 10) 30/7 m
    // further east, 100/7 m east of the origin.
    const RayHit entering = tracer.trace(make_ray({0.0f, -35.0f, 0.0f}, {0.0f, 1.0f, 0.7f}));
    ASSERT_TRUE(entering.hit);
    EXPECT_NEAR(entering.distance_m, 100.0 / 7.0 * std::sqrt(1.49), tol_m + 1e-4);
  });
}

TEST(RayTracer, ParallelToTheGridAxesAndAlongCellEdges) {
  HeightMap map = flat_map(10.0f);
  map.set_depth_cell_m(50, 60, 0.0f);  // one pillar: x in (-0.5, 0], y in [5, 5.5)
  for_both(map, [](const RayTracer& tracer, double tol_m) {
    // Along the row through the pillar, eastwards, exactly on the cell edge x = 0: x = 0 belongs to row 50.
    const RayHit east = tracer.trace(make_ray({0.0f, 0.0f, 3.0f}, {0.0f, 1.0f, 0.0f}));
    ASSERT_TRUE(east.hit);
    EXPECT_NEAR(east.distance_m, 5.0, tol_m);
    const RayHit south = tracer.trace(make_ray({10.0f, 5.25f, 3.0f}, {-1.0f, 0.0f, 0.0f}));
    ASSERT_TRUE(south.hit);
    EXPECT_NEAR(south.distance_m, 10.0, tol_m + 1e-4);
  });
}

TEST(GridTracer, PyramidReachesOneBlock) {
  const GridTracer tracer(HeightMap::filled(300, 217, 1.0, Vec2::Zero(), 5.0f));
  EXPECT_EQ(tracer.levels(), 10);  // 300 -> 150 -> ... -> 1 takes 9 halvings
}

// A random world: a wavy basin, rectangles with vertical walls at random heights (some above the
// surface), pillars of one or two cells, and a patch of per-cell roughness. 301 x 217 cells, so that
// the pyramid has partial blocks at the edges.
HeightMap random_world(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int rows = 301;
  const int cols = 217;
  const double res_m = 0.5;
  HeightMap map = HeightMap::filled(rows, cols, res_m, Vec2(80.0, -40.0), 0.0f);
  const double a1 = unit(rng) * 6.0, a2 = unit(rng) * 6.0, f1 = 0.02 + 0.05 * unit(rng),
               f2 = 0.02 + 0.05 * unit(rng);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double d =
          14.0 + 4.0 * std::sin(f1 * r + a1) * std::cos(f2 * c + a2) + 2.0 * std::sin(0.013 * (r + c));
      map.set_depth_cell_m(r, c, static_cast<float>(d));
    }
  }
  for (int k = 0; k < 25; ++k) {  // walls
    const int r0 = static_cast<int>(unit(rng) * rows), c0 = static_cast<int>(unit(rng) * cols);
    const int h = 1 + static_cast<int>(unit(rng) * 30), w = 1 + static_cast<int>(unit(rng) * 30);
    const float depth = static_cast<float>(-1.0 + 14.0 * unit(rng));
    for (int r = r0; r < std::min(rows, r0 + h); ++r) {
      for (int c = c0; c < std::min(cols, c0 + w); ++c) map.set_depth_cell_m(r, c, depth);
    }
  }
  for (int k = 0; k < 150; ++k) {  // pillars
    const int r0 = static_cast<int>(unit(rng) * (rows - 1)), c0 = static_cast<int>(unit(rng) * (cols - 1));
    const int size = unit(rng) < 0.5 ? 1 : 2;
    const float depth = unit(rng) < 0.5 ? -0.5f : static_cast<float>(1.0 + 10.0 * unit(rng));
    for (int r = r0; r < r0 + size; ++r) {
      for (int c = c0; c < c0 + size; ++c) map.set_depth_cell_m(r, c, depth);
    }
  }
  for (int r = 200; r < 260; ++r) {  // roughness
    for (int c = 20; c < 90; ++c) {
      map.set_depth_cell_m(r, c, map.depth_cell_m(r, c) - static_cast<float>(3.0 * unit(rng)));
    }
  }
  return map;
}

// The marcher is compared at two steps. At its default step (resolution / 8) it steps over slivers:
// about 0.5 % of these rays cross a cell's corner, or graze a column's top, over less than a step,
// which the exact tracer hits and the marcher misses (the grid's hit is then later confirmed by the
// fine marcher). At resolution / 512 it misses none of them here, and the two must agree on every
// ray. Either way a marcher sample is a point inside the solid, so the exact tracer must never hit
// later than the marcher.
TEST(GridTracer, AgreesWithTheBruteForceMarcherOnRandomRays) {
  const HeightMap map = random_world(20241213);
  const GridTracer grid(map);
  const BruteForceMarcher brute(map, map.resolution_m() / 512.0);
  const BruteForceMarcher coarse(map);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float x_min = static_cast<float>(map.x_min_m()), x_max = static_cast<float>(map.x_max_m());
  const float y_min = static_cast<float>(map.y_min_m()), y_max = static_cast<float>(map.y_max_m());
  const float tolerance_m = static_cast<float>(map.resolution_m());

  int hits = 0, misses = 0, disagreements = 0, off_map_origins = 0, inside_origins = 0, slivers = 0;
  constexpr int kRays = 10000;
  std::vector<Ray> rays;
  std::vector<RayHit> grid_hits;
  for (int i = 0; i < kRays; ++i) {
    Ray ray;
    // Origins mostly on the map in the water; a few off the map (entering) or inside the solid.
    const float margin = unit(rng) < 0.05f ? 10.0f : 0.0f;
    const float x = x_min - margin + unit(rng) * (x_max - x_min + 2.0f * margin);
    const float y = y_min - margin + unit(rng) * (y_max - y_min + 2.0f * margin);
    const auto depth = map.depth_at(x, y);
    float z = 0.0f;
    if (!depth) {
      ++off_map_origins;
      z = 15.0f * unit(rng);
    } else if (unit(rng) < 0.02f) {
      ++inside_origins;
      z = static_cast<float>(*depth) + 0.5f;
    } else {
      z = std::max(0.0f, static_cast<float>(*depth)) * unit(rng);
    }
    ray.origin_E_m = {x, y, z};
    // Half isotropic, half grazing (within 10 degrees of the horizontal): the hard cases.
    const float azimuth = 6.2831853f * unit(rng);
    const float elevation =
        unit(rng) < 0.5f ? std::asin(2.0f * unit(rng) - 1.0f) : 0.1745f * (2.0f * unit(rng) - 1.0f);
    ray.direction_E = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                       std::sin(elevation)};
    ray.max_range_m = 1.0f + 149.0f * unit(rng);

    const RayHit a = grid.trace(ray);
    const RayHit b = brute.trace(ray);
    const RayHit c = coarse.trace(ray);
    rays.push_back(ray);
    grid_hits.push_back(a);
    const bool agree = a.hit == b.hit && (!a.hit || std::abs(a.distance_m - b.distance_m) <= tolerance_m);
    for (const RayHit& marched : {b, c}) {
      EXPECT_FALSE(marched.hit && (!a.hit || a.distance_m > marched.distance_m + 1e-3f))
          << "ray " << i << ": the marcher found solid at " << marched.distance_m
          << " before the grid tracer";
    }
    slivers += a.hit != c.hit || (a.hit && std::abs(a.distance_m - c.distance_m) > tolerance_m);
    if (a.hit)
      ++hits;
    else
      ++misses;
    if (!agree) {
      ++disagreements;
      if (disagreements <= 10) {
        ADD_FAILURE() << "ray " << i << " origin " << ray.origin_E_m.transpose() << " direction "
                      << ray.direction_E.transpose() << " max " << ray.max_range_m << ": grid "
                      << (a.hit ? std::to_string(a.distance_m) : "miss") << ", brute force "
                      << (b.hit ? std::to_string(b.distance_m) : "miss");
      }
    }
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_LT(slivers, kRays / 50);
  // The batch path (AVX2 where available) on the same rays: the same results, bit for bit.
  std::vector<RayHit> batch(rays.size());
  grid.trace_batch(rays.data(), batch.data(), rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(batch[i].hit, grid_hits[i].hit) << "ray " << i;
    if (batch[i].hit) {
      ASSERT_EQ(batch[i].distance_m, grid_hits[i].distance_m) << "ray " << i;
    }
  }
  // The sample is meaningful: plenty of both outcomes and of the special origins.
  EXPECT_GT(hits, kRays / 5);
  EXPECT_GT(misses, kRays / 10);
  EXPECT_GT(off_map_origins, 50);
  EXPECT_GT(inside_origins, 50);
  std::printf(
      "random rays: %d hits, %d misses, %d off-map origins, %d inside the solid; %d slivers missed at "
      "the default marcher step\n",
      hits, misses, off_map_origins, inside_origins, slivers);
}

TEST(GridTracer, BatchesGiveBitForBitTheResultsOfSingleRays) {
  const HeightMap map = random_world(99);
  const GridTracer grid(map);
  std::printf("trace_batch %s\n", grid.vectorised() ? "uses the AVX2 kernel" : "is scalar on this CPU");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Ray> rays(5000);
  for (Ray& ray : rays) {
    // Everything at once: on and off the map, in the air and in the solid, every direction.
    ray.origin_E_m = {static_cast<float>(map.x_min_m()) - 5.0f + unit(rng) * 160.0f,
                      static_cast<float>(map.y_min_m()) - 5.0f + unit(rng) * 118.0f,
                      -1.0f + 20.0f * unit(rng)};
    const float azimuth = 6.2831853f * unit(rng);
    const float elevation = std::asin(2.0f * unit(rng) - 1.0f);
    ray.direction_E = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                       std::sin(elevation)};
    if (unit(rng) < 0.05f) ray.direction_E = {unit(rng) < 0.5f ? 1.0f : 0.0f, 0.0f, 0.0f};  // axis-aligned
    ray.max_range_m = 0.5f + 120.0f * unit(rng);
  }
  std::vector<RayHit> single(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) single[i] = grid.trace(rays[i]);
  for (const std::size_t chunk :
       {std::size_t{1}, std::size_t{3}, std::size_t{8}, std::size_t{25}, std::size_t{1000}, rays.size()}) {
    std::vector<RayHit> batch(rays.size());
    for (std::size_t first = 0; first < rays.size(); first += chunk) {
      grid.trace_batch(rays.data() + first, batch.data() + first, std::min(chunk, rays.size() - first));
    }
    int differ = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      differ +=
          batch[i].hit != single[i].hit || (single[i].hit && batch[i].distance_m != single[i].distance_m);
    }
    EXPECT_EQ(differ, 0) << "chunks of " << chunk;
  }
  grid.trace_batch(rays.data(), single.data(), 0);  // nothing to do
}

}  // namespace
}  // namespace devre::world
