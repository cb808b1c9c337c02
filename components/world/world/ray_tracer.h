#pragma once
// Ray casting against a HeightMap: where does a ray from (x, y, z) along a unit direction first
// meet the bottom? Used by the sonar model (paper section 3.2.2, the graphical method).
//
// Geometry: every cell is a solid column occupying z >= depth_cell (z down, earth frame {E},
// metres); a ray hits at the first distance t where z(t) >= depth of the cell that (x(t), y(t))
// lies in. Cells are flat-topped, so the walls between cells are vertical: a pier drawn in the
// picture is a vertical wall to the ray.
//
// Conventions shared by every tracer:
//  - distance_m is measured along the ray (direction must be unit length), 0 <= t <= max_range_m;
//  - an origin inside the solid hits at t = 0;
//  - outside the map there is no terrain: a ray that leaves the map does not hit; a ray whose
//    origin is off the map can enter it and hit;
//  - the water surface z = 0 does not reflect: a ray that rises through it stops without a hit,
//    and a ray whose origin is above the surface (z < 0) does not hit. A ray at z = 0 exactly is
//    still in the water (it can hit a dock that reaches above the surface).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "world/height_map.h"

namespace devre::world {

struct Ray {
  Eigen::Vector3f origin_E_m = Eigen::Vector3f::Zero();    // {E} position [m]
  Eigen::Vector3f direction_E = Eigen::Vector3f::UnitX();  // {E} unit direction
  float max_range_m = 100.0f;                              // search up to this distance [m]
};

struct RayHit {
  bool hit = false;
  float distance_m = std::numeric_limits<float>::infinity();  // along the ray [m]; inf if no hit
};

// The interface the sonar model uses. Implementations are immutable after construction and
// safe to share between threads.
class RayTracer {
 public:
  virtual ~RayTracer() = default;
  virtual RayHit trace(const Ray& ray) const = 0;
  // `count` rays at once (the cone of one transducer); `hits` has room for `count` results.
  virtual void trace_batch(const Ray* rays, RayHit* hits, std::size_t count) const;
};

// Reference tracer: samples the ray every step_m and reports the first sample inside the solid.
// Its distance error is below one step and it may step over a feature thinner than a step
// (a corner grazed over less than step_m). Keeps a reference to `map`, which must outlive it.
class BruteForceMarcher final : public RayTracer {
 public:
  // step_m <= 0 means resolution / 8.
  explicit BruteForceMarcher(const HeightMap& map, double step_m = 0.0);
  RayHit trace(const Ray& ray) const override;
  double step_m() const { return step_m_; }

 private:
  const HeightMap* map_;
  double step_m_;
};

// Exact tracer: walks the grid cell by cell (Amanatides-Woo) and intersects each cell's flat
// column top exactly, skipping whole 2^k x 2^k blocks with a pyramid of shallowest depths
// (a "maximum mip-map": level k holds, per block, the minimum depth = highest terrain). A block is
// skipped when the ray's deepest z over the block stays shallower than the block's shallowest
// depth. Copies what it needs from the map (the map need not outlive it); memory is about 4/3 of
// the map's depths (rows padded to a power of two).
//
// trace_batch() runs 8 rays at a time in AVX2 lanes where the CPU has AVX2 (checked at run time),
// refilling a lane as soon as its ray is done; it gives bit for bit the same results as trace().
class GridTracer final : public RayTracer {
 public:
  explicit GridTracer(const HeightMap& map);
  RayHit trace(const Ray& ray) const override;
  void trace_batch(const Ray* rays, RayHit* hits, std::size_t count) const override;
  int levels() const { return static_cast<int>(levels_.size()); }  // level 0 = the cells
  // True if trace_batch() uses the 8-lane AVX2 kernel on this CPU.
  bool vectorised() const { return vectorised_; }

  // One ray prepared in grid units (public for the kernels in the .cc; not an API).
  struct Setup;

 private:
  struct Level {
    int cols = 0;
    int rows = 0;
    int log_stride = 0;       // row stride = 2^log_stride >= cols
    std::int32_t offset = 0;  // of the level's first value in its buffer
  };
  struct FreeData {
    void operator()(void* p) const;
  };
  static void* allocate(std::size_t bytes);

  bool setup(const Ray& ray, Setup& s) const;
  void trace_batch_avx2(const Ray* rays, RayHit* hits, std::size_t count) const;

  std::vector<Level> levels_;
  std::unique_ptr<float[], FreeData> data_;  // every level [m], row major, rows padded to the stride
  int cols_;
  int rows_;
  float inv_resolution_;
  float x_max_m_;
  float y_min_m_;
  bool vectorised_ = false;
};

}  // namespace devre::world
