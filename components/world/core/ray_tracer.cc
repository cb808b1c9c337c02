#include "world/ray_tracer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include "core/avx2.h"
#include "core/grid_setup.h"

namespace devre::world {
void RayTracer::trace_batch(const Ray* rays, RayHit* hits, std::size_t count) const {
  for (std::size_t i = 0; i < count; ++i) hits[i] = trace(rays[i]);
}

// ---------------------------------------------------------------------------------------------
// BruteForceMarcher

BruteForceMarcher::BruteForceMarcher(const HeightMap& map, double step_m)
    : map_(&map), step_m_(step_m > 0.0 ? step_m : map.resolution_m() / 8.0) {}

RayHit BruteForceMarcher::trace(const Ray& ray) const {
  const Eigen::Vector3d o = ray.origin_E_m.cast<double>();
  const Eigen::Vector3d d = ray.direction_E.cast<double>();
  const double max_range_m = ray.max_range_m;
  bool was_on_map = false;
  // i * step rather than a running sum, so that the error does not accumulate.
  for (long i = 0;; ++i) {
    const double t = static_cast<double>(i) * step_m_;
    if (t > max_range_m) break;
    const Eigen::Vector3d p = o + t * d;
    if (p.z() < 0.0) break;  // above the surface: the surface does not reflect
    const auto cell = map_->cell_at(p.x(), p.y());
    if (!cell) {
      if (was_on_map) break;  // left the map
      continue;
    }
    was_on_map = true;
    if (p.z() >= static_cast<double>(map_->depth_cell_m(cell->row, cell->col)))
      return {true, static_cast<float>(t)};
  }
  return {};
}


namespace {

constexpr float kBig = 1e30f;
constexpr float kTiny = 1e-20f;  // smaller direction components count as zero
// Start this many levels below the level whose blocks span the ray's reach: high enough to skip
// open water at once, low enough not to spend the first steps descending from the top.
constexpr int kStartBelowReach = 3;

int floor_log2(unsigned v) {
  return v == 0 ? 0 : 31 - __builtin_clz(v);
}

}  // namespace

void GridTracer::FreeData::operator()(void* p) const {
  std::free(p);
}

// 64-byte aligned (a cache line); big buffers on huge pages where Linux gives them, which keeps the
// random accesses of incoherent rays from missing the TLB.
void* GridTracer::allocate(std::size_t bytes) {
  constexpr std::size_t kHugePage = std::size_t{1} << 21;
  const std::size_t alignment = bytes >= kHugePage ? kHugePage : 64;
  bytes = (bytes + alignment - 1) / alignment * alignment;
  void* p = std::aligned_alloc(alignment, bytes);
  if (p == nullptr) throw std::bad_alloc();
#ifdef __linux__
  if (alignment == kHugePage) madvise(p, bytes, MADV_HUGEPAGE);
#endif
  return p;
}

GridTracer::GridTracer(const HeightMap& map)
    : cols_(map.cols()),
      rows_(map.rows()),
      inv_resolution_(static_cast<float>(1.0 / map.resolution_m())),
      x_max_m_(static_cast<float>(map.x_max_m())),
      y_min_m_(static_cast<float>(map.y_min_m())) {
  // Level k has ceil(cols / 2^k) x ceil(rows / 2^k) blocks, up to a single block; all levels in
  // one buffer, row major, rows padded to a power-of-two stride (addresses by shifts).
  std::int64_t total = 0;
  for (int cols = cols_, rows = rows_;; cols = (cols + 1) / 2, rows = (rows + 1) / 2) {
    Level level;
    level.cols = cols;
    level.rows = rows;
    level.log_stride = floor_log2(static_cast<unsigned>(cols));
    if ((1 << level.log_stride) < cols) ++level.log_stride;
    level.offset = static_cast<std::int32_t>(total);
    total += static_cast<std::int64_t>(rows) << level.log_stride;
    if (total > std::numeric_limits<std::int32_t>::max())
      throw std::invalid_argument("GridTracer: map too large");
    levels_.push_back(level);
    if (cols == 1 && rows == 1) break;
  }
  data_.reset(static_cast<float*>(allocate(static_cast<std::size_t>(total) * sizeof(float))));
  std::fill(data_.get(), data_.get() + total, 0.0f);
  const Level& base = levels_.front();
  for (int r = 0; r < rows_; ++r) {
    std::copy_n(map.depths_m().data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_), cols_,
                data_.get() + (static_cast<std::size_t>(r) << base.log_stride));
  }
  // Level k + 1 block (r, c) holds the shallowest of level k blocks (2r..2r+1, 2c..2c+1) that exist.
  for (std::size_t k = 1; k < levels_.size(); ++k) {
    const Level& fine = levels_[k - 1];
    const Level& coarse = levels_[k];
    for (int r = 0; r < coarse.rows; ++r) {
      for (int c = 0; c < coarse.cols; ++c) {
        float m = std::numeric_limits<float>::infinity();
        for (int rr = 2 * r; rr < std::min(2 * r + 2, fine.rows); ++rr) {
          for (int cc = 2 * c; cc < std::min(2 * c + 2, fine.cols); ++cc) {
            m = std::min(m, data_[static_cast<std::size_t>(fine.offset + (rr << fine.log_stride) + cc)]);
          }
        }
        data_[static_cast<std::size_t>(coarse.offset + (r << coarse.log_stride) + c)] = m;
      }
    }
  }
#if DEVRE_WORLD_AVX2
  vectorised_ = levels_.size() <= 16 && __builtin_cpu_supports("avx2");
#endif
}

bool GridTracer::setup(const Ray& ray, Setup& s) const {
  const float oz = ray.origin_E_m.z();
  float dz = ray.direction_E.z();
  if (!(oz >= 0.0f) || !ray.origin_E_m.allFinite() || !ray.direction_E.allFinite())
    return false;  // in the air
  float du = ray.direction_E.y() * inv_resolution_;
  float dv = -ray.direction_E.x() * inv_resolution_;
  if (std::abs(du) < kTiny) du = 0.0f;
  if (std::abs(dv) < kTiny) dv = 0.0f;
  if (std::abs(dz) < kTiny) dz = 0.0f;
  s.ou = (ray.origin_E_m.y() - y_min_m_) * inv_resolution_;
  s.ov = (x_max_m_ - ray.origin_E_m.x()) * inv_resolution_;
  s.oz = oz;
  s.du = du;
  s.dv = dv;
  s.inv_du = du != 0.0f ? 1.0f / du : kBig;
  s.inv_dv = dv != 0.0f ? 1.0f / dv : kBig;
  s.u_forward = du >= 0.0f;
  s.v_forward = dv >= 0.0f;
  s.dz_pos = dz > 0.0f ? dz : 0.0f;
  s.dz_neg = dz > 0.0f ? 0.0f : dz;
  s.inv_dz = dz > 0.0f ? 1.0f / dz : 0.0f;

  float t0 = 0.0f;
  float t1 = ray.max_range_m;
  if (dz < 0.0f) t1 = std::min(t1, -oz / dz);  // rises through the surface there
  // Clip to the map's box [0, cols] x [0, rows], one slab an axis: from `o` cells along `d` cells
  // a metre (`inv_d` = 1/d), the ray is inside [0, size) between t = -o/d and (size - o)/d.
  const auto slab = [&](float o, float d, float inv_d, int size) {
    if (d == 0.0f) return o >= 0.0f && o < static_cast<float>(size);
    const float ta = (0.0f - o) * inv_d;
    const float tb = (static_cast<float>(size) - o) * inv_d;
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
    return true;
  };
  if (!slab(s.ou, du, s.inv_du, cols_) || !slab(s.ov, dv, s.inv_dv, rows_)) return false;
  if (!(t0 <= t1)) return false;
  s.t0 = t0;
  s.t1 = t1;
  // The start cell; an entry exactly on the box edge may round to just outside, hence the clamp.
  s.iu = std::clamp(static_cast<int>(s.ou + t0 * du), 0, cols_ - 1);
  s.iv = std::clamp(static_cast<int>(s.ov + t0 * dv), 0, rows_ - 1);
  const float reach_cells = (t1 - t0) * std::max(std::abs(du), std::abs(dv));
  const int reach_level = floor_log2(static_cast<unsigned>(std::min(reach_cells, 1e9f)) + 1u);
  s.level = std::clamp(reach_level - kStartBelowReach, 0, static_cast<int>(levels_.size()) - 1);
  return true;
}

RayHit GridTracer::trace(const Ray& ray) const {
  Setup s;
  if (!setup(ray, s)) return {};
  const int top = static_cast<int>(levels_.size()) - 1;
  const float* data = data_.get();
  int iu = s.iu;
  int iv = s.iv;
  int level = s.level;
  float t = s.t0;
  for (;;) {
    const Level& lv = levels_[static_cast<std::size_t>(level)];
    const int bu = iu >> level;
    const int bv = iv >> level;
    const int size = 1 << level;
    const int lo_u = bu << level;
    const int lo_v = bv << level;
    // Where the ray leaves this block.
    const float tu = (static_cast<float>(lo_u + (s.u_forward ? size : 0)) - s.ou) * s.inv_du;
    const float tv = (static_cast<float>(lo_v + (s.v_forward ? size : 0)) - s.ov) * s.inv_dv;
    const float t_exit = std::min(tu, tv);
    const float t_end = std::min(t_exit, s.t1);
    // z is linear along the ray, so its deepest point over [t, t_end] is at one of the ends.
    const float z_deepest = (s.oz + t * s.dz_neg) + std::max(t_end, t) * s.dz_pos;
    const float shallowest_m = data[lv.offset + (bv << lv.log_stride) + bu];
    if (z_deepest >= shallowest_m) {
      if (level > 0) {
        --level;  // something in this block may be hit: look closer
        continue;
      }
      // Exact hit on this cell's column: either already inside, or through its flat top.
      const float z_now = s.oz + t * (s.dz_pos + s.dz_neg);
      return {true,
              z_now >= shallowest_m ? t : std::min(std::max((shallowest_m - s.oz) * s.inv_dz, t), t_end)};
    }
    if (t_exit >= s.t1) return {};
    // Step into the neighbouring block; the other coordinate stays inside the current block.
    const float t_next = std::max(t, t_exit);
    const int next_u = s.u_forward ? lo_u + size : lo_u - 1;
    const int next_v = s.v_forward ? lo_v + size : lo_v - 1;
    const int new_u =
        tu <= tv ? next_u : std::clamp(static_cast<int>(s.ou + t_next * s.du), lo_u, lo_u + size - 1);
    const int new_v =
        tv <= tu ? next_v : std::clamp(static_cast<int>(s.ov + t_next * s.dv), lo_v, lo_v + size - 1);
    if (new_u < 0 || new_v < 0 || new_u >= cols_ || new_v >= rows_) return {};
    // Go up a level only when the step left the parent block: inside the same parent, the parent
    // was just found not skippable.
    if (level < top && (static_cast<unsigned>((new_u ^ iu) | (new_v ^ iv)) >> (level + 1)) != 0) ++level;
    iu = new_u;
    iv = new_v;
    t = t_next;
  }
}

void GridTracer::trace_batch(const Ray* rays, RayHit* hits, std::size_t count) const {
#if DEVRE_WORLD_AVX2
  if (vectorised_) {
    trace_batch_avx2(rays, hits, count);
    return;
  }
#endif
  RayTracer::trace_batch(rays, hits, count);
}

}  // namespace devre::world
