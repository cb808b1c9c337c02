#include "world/ray_tracer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/avx2.h"
#include "core/grid_setup.h"

namespace devre::world {

// ---------------------------------------------------------------------------------------------
// AVX2 kernel: rays in packets of 8 lanes, one traversal step for all 8 per loop. Every decision of
// trace() is a lane mask here, so a step has no data-dependent branch. On a big map the steps wait
// on memory: a step's block depends on the previous step's outcome (one chain of loads per ray), and
// the out-of-order window holds only a few steps, so a gather that misses the caches stalls the
// packets behind it too. So each step ends by working out its lanes' next blocks and prefetching
// them, and kPackets packets are stepped in turn: when a packet steps again, kPackets steps later,
// its blocks have arrived, and the prefetches, which retire at once, keep many misses in flight.
// A lane whose ray is done takes the next ray right after the step (whose first block is
// prefetched as it is loaded), so that the lanes stay busy.

#if DEVRE_WORLD_AVX2
namespace {

// 8 x 8 rays in flight. Without the prefetches more packets did not help (4 was best), with them
// 8, 12 and 16 are as fast on batches of 1024 rays of bench_sonar's 4096^2 world (4: 15 % slower);
// fewer packets leave fewer idle lanes at the end of a batch: 8 is faster on batches of 128-256.
constexpr int kPackets = 8;

// One packet: the rays' constants and their traversal state, lane by lane.
struct alignas(32) Packet {
  float ou[8], ov[8], oz[8], du[8], dv[8], inv_du[8], inv_dv[8], dz_pos[8], dz_neg[8], inv_dz[8], t1[8];
  float t[8], hit_t[8];
  std::int32_t iu[8], iv[8], level[8];
  std::int32_t address[8];                  // of block (iu, iv) >> level in data; 0 if idle
  std::int32_t u_forward[8], v_forward[8];  // -1 forward, 0 backward
  std::int32_t active[8];                   // -1 tracing
  std::int32_t hit[8];                      // -1 the ray hit (valid once idle)
  std::int64_t index[8];                    // the ray in this lane, -1 none
  unsigned idle;                            // bit per lane: the ray is done, its result not yet written
};

// Constants of a batch, for the step.
struct StepConstants {
  __m256i offsets_lo, offsets_hi, strides_lo, strides_hi;  // per level, levels 0-7 and 8-15
  __m256i zero, one, minus_one, seven, top, last_col, last_row;
  const float* data;
};

__attribute__((target("avx2"))) inline __m256i load_i(const std::int32_t* v) {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(v));
}
__attribute__((target("avx2"))) inline void store_i(std::int32_t* v, __m256i x) {
  _mm256_store_si256(reinterpret_cast<__m256i*>(v), x);
}

// One traversal step for the 8 lanes of a packet: the body of trace()'s loop, lane-wise.
__attribute__((target("avx2"))) void step(Packet& p, const StepConstants& c) {
  const __m256 ou = _mm256_load_ps(p.ou), ov = _mm256_load_ps(p.ov), oz = _mm256_load_ps(p.oz);
  const __m256 t1 = _mm256_load_ps(p.t1);
  const __m256 t = _mm256_load_ps(p.t);
  const __m256i iu = load_i(p.iu), iv = load_i(p.iv), level = load_i(p.level);
  const __m256i u_forward = load_i(p.u_forward), v_forward = load_i(p.v_forward);
  const __m256i active = load_i(p.active);

  const __m256i bu = _mm256_srlv_epi32(iu, level);
  const __m256i bv = _mm256_srlv_epi32(iv, level);
  const __m256i size = _mm256_sllv_epi32(c.one, level);
  const __m256i lo_u = _mm256_sllv_epi32(bu, level);
  const __m256i lo_v = _mm256_sllv_epi32(bv, level);
  // The block was prefetched at the end of the previous step (or when the ray was loaded).
  const __m256 shallowest =
      _mm256_mask_i32gather_ps(_mm256_setzero_ps(), c.data, load_i(p.address), _mm256_castsi256_ps(active), 4);

  const __m256 tu = _mm256_mul_ps(
      _mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_add_epi32(lo_u, _mm256_and_si256(u_forward, size))), ou),
      _mm256_load_ps(p.inv_du));
  const __m256 tv = _mm256_mul_ps(
      _mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_add_epi32(lo_v, _mm256_and_si256(v_forward, size))), ov),
      _mm256_load_ps(p.inv_dv));
  const __m256 t_exit = _mm256_min_ps(tu, tv);
  const __m256 t_end = _mm256_min_ps(t_exit, t1);
  const __m256 dz_pos = _mm256_load_ps(p.dz_pos), dz_neg = _mm256_load_ps(p.dz_neg);
  const __m256 z_deepest = _mm256_add_ps(_mm256_add_ps(oz, _mm256_mul_ps(t, dz_neg)),
                                         _mm256_mul_ps(_mm256_max_ps(t_end, t), dz_pos));
  // If skipping: the neighbouring block.
  const __m256 t_next = _mm256_max_ps(t, t_exit);
  const __m256i next_u =
      _mm256_blendv_epi8(_mm256_add_epi32(lo_u, c.minus_one), _mm256_add_epi32(lo_u, size), u_forward);
  const __m256i next_v =
      _mm256_blendv_epi8(_mm256_add_epi32(lo_v, c.minus_one), _mm256_add_epi32(lo_v, size), v_forward);
  const __m256i hi_u = _mm256_add_epi32(lo_u, _mm256_sub_epi32(size, c.one));
  const __m256i hi_v = _mm256_add_epi32(lo_v, _mm256_sub_epi32(size, c.one));
  const __m256i slide_u = _mm256_min_epi32(
      _mm256_max_epi32(_mm256_cvttps_epi32(_mm256_add_ps(ou, _mm256_mul_ps(t_next, _mm256_load_ps(p.du)))),
                       lo_u),
      hi_u);
  const __m256i slide_v = _mm256_min_epi32(
      _mm256_max_epi32(_mm256_cvttps_epi32(_mm256_add_ps(ov, _mm256_mul_ps(t_next, _mm256_load_ps(p.dv)))),
                       lo_v),
      hi_v);
  const __m256i new_u =
      _mm256_blendv_epi8(slide_u, next_u, _mm256_castps_si256(_mm256_cmp_ps(tu, tv, _CMP_LE_OQ)));
  const __m256i new_v =
      _mm256_blendv_epi8(slide_v, next_v, _mm256_castps_si256(_mm256_cmp_ps(tv, tu, _CMP_LE_OQ)));
  const __m256i off_map = _mm256_or_si256(
      _mm256_or_si256(_mm256_cmpgt_epi32(c.zero, new_u), _mm256_cmpgt_epi32(new_u, c.last_col)),
      _mm256_or_si256(_mm256_cmpgt_epi32(c.zero, new_v), _mm256_cmpgt_epi32(new_v, c.last_row)));
  const __m256i crossed =
      _mm256_srlv_epi32(_mm256_or_si256(_mm256_xor_si256(new_u, iu), _mm256_xor_si256(new_v, iv)),
                        _mm256_add_epi32(level, c.one));
  const __m256i climb =
      _mm256_andnot_si256(_mm256_cmpeq_epi32(crossed, c.zero), _mm256_cmpgt_epi32(c.top, level));

  // Outcomes: cell-level hit, miss (past the end or off the map), descend, or skip.
  const __m256i blocked = _mm256_castps_si256(_mm256_cmp_ps(z_deepest, shallowest, _CMP_GE_OQ));
  const __m256 dz = _mm256_add_ps(dz_pos, dz_neg);
  const __m256 z_now = _mm256_add_ps(oz, _mm256_mul_ps(t, dz));
  const __m256 through_top = _mm256_min_ps(
      _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(shallowest, oz), _mm256_load_ps(p.inv_dz)), t), t_end);
  const __m256 t_hit = _mm256_blendv_ps(through_top, t, _mm256_cmp_ps(z_now, shallowest, _CMP_GE_OQ));
  const __m256i hit_now = _mm256_and_si256(blocked, _mm256_cmpeq_epi32(level, c.zero));
  const __m256i past_end = _mm256_castps_si256(_mm256_cmp_ps(t_exit, t1, _CMP_GE_OQ));
  const __m256i miss_now = _mm256_andnot_si256(blocked, _mm256_or_si256(past_end, off_map));
  const __m256i done = _mm256_and_si256(active, _mm256_or_si256(hit_now, miss_now));
  const __m256i skip = _mm256_andnot_si256(blocked, active);
  const __m256i hit_done = _mm256_and_si256(done, hit_now);

  const __m256i next_level = _mm256_blendv_epi8(
      level, _mm256_blendv_epi8(_mm256_sub_epi32(level, climb), _mm256_sub_epi32(level, c.one), blocked),
      active);
  const __m256i next_iu = _mm256_blendv_epi8(iu, new_u, skip);
  const __m256i next_iv = _mm256_blendv_epi8(iv, new_v, skip);
  store_i(p.level, next_level);
  store_i(p.iu, next_iu);
  store_i(p.iv, next_iv);
  _mm256_store_ps(p.t, _mm256_blendv_ps(t, t_next, _mm256_castsi256_ps(skip)));
  _mm256_store_ps(p.hit_t, _mm256_blendv_ps(_mm256_load_ps(p.hit_t), t_hit, _mm256_castsi256_ps(hit_done)));
  store_i(p.hit, _mm256_or_si256(load_i(p.hit), hit_done));
  const __m256i still_active = _mm256_andnot_si256(done, active);
  store_i(p.active, still_active);
  p.idle |= static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(done)));

  // The next step's blocks: offset[level] + ((iv >> level) << log_stride[level]) + (iu >> level),
  // prefetched for every lane; 0 for an idle lane (whose iu, iv may be off the map).
  const __m256i high = _mm256_cmpgt_epi32(next_level, c.seven);
  const __m256i offset = _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(c.offsets_lo, next_level),
                                            _mm256_permutevar8x32_epi32(c.offsets_hi, next_level), high);
  const __m256i log_stride = _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(c.strides_lo, next_level),
                                                _mm256_permutevar8x32_epi32(c.strides_hi, next_level), high);
  const __m256i address = _mm256_add_epi32(
      offset, _mm256_add_epi32(_mm256_sllv_epi32(_mm256_srlv_epi32(next_iv, next_level), log_stride),
                               _mm256_srlv_epi32(next_iu, next_level)));
  store_i(p.address, _mm256_and_si256(address, still_active));
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[0]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[1]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[2]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[3]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[4]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[5]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[6]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(c.data + p.address[7]), _MM_HINT_T0);
}

}  // namespace

__attribute__((target("avx2"))) void GridTracer::trace_batch_avx2(const Ray* rays, RayHit* hits,
                                                                  std::size_t count) const {
  Packet packets[kPackets];
  std::size_t next = 0;
  // Loads the next ray that needs walking into a lane; rays that need none are answered at once.
  const auto refill = [&](Packet& p, int lane) {
    p.active[lane] = 0;
    p.index[lane] = -1;
    while (next < count) {
      const std::size_t i = next++;
      Setup s;
      if (!setup(rays[i], s)) {
        hits[i] = RayHit{};
        continue;
      }
      p.ou[lane] = s.ou;
      p.ov[lane] = s.ov;
      p.oz[lane] = s.oz;
      p.du[lane] = s.du;
      p.dv[lane] = s.dv;
      p.inv_du[lane] = s.inv_du;
      p.inv_dv[lane] = s.inv_dv;
      p.dz_pos[lane] = s.dz_pos;
      p.dz_neg[lane] = s.dz_neg;
      p.inv_dz[lane] = s.inv_dz;
      p.t1[lane] = s.t1;
      p.t[lane] = s.t0;
      p.hit_t[lane] = 0.0f;
      p.iu[lane] = s.iu;
      p.iv[lane] = s.iv;
      p.level[lane] = s.level;
      const Level& lv = levels_[static_cast<std::size_t>(s.level)];
      p.address[lane] = lv.offset + ((s.iv >> s.level) << lv.log_stride) + (s.iu >> s.level);
      _mm_prefetch(reinterpret_cast<const char*>(data_.get() + p.address[lane]), _MM_HINT_T0);
      p.u_forward[lane] = s.u_forward ? -1 : 0;
      p.v_forward[lane] = s.v_forward ? -1 : 0;
      p.active[lane] = -1;
      p.hit[lane] = 0;
      p.index[lane] = static_cast<std::int64_t>(i);
      return true;
    }
    return false;
  };
  // Writes the results of the idle lanes and refills them.
  const auto drain = [&](Packet& p) {
    for (unsigned idle = p.idle; idle != 0; idle &= idle - 1) {
      const int lane = __builtin_ctz(idle);
      hits[static_cast<std::size_t>(p.index[lane])] = p.hit[lane] != 0 ? RayHit{true, p.hit_t[lane]} : RayHit{};
      refill(p, lane);
    }
    p.idle = 0;
  };

  // Level tables for the gathers' addresses: offset and log2 row stride per level (<= 16 levels).
  alignas(32) std::int32_t offsets[16] = {};
  alignas(32) std::int32_t log_strides[16] = {};
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    offsets[k] = levels_[k].offset;
    log_strides[k] = levels_[k].log_stride;
  }
  StepConstants c;
  c.offsets_lo = _mm256_load_si256(reinterpret_cast<const __m256i*>(offsets));
  c.offsets_hi = _mm256_load_si256(reinterpret_cast<const __m256i*>(offsets + 8));
  c.strides_lo = _mm256_load_si256(reinterpret_cast<const __m256i*>(log_strides));
  c.strides_hi = _mm256_load_si256(reinterpret_cast<const __m256i*>(log_strides + 8));
  c.zero = _mm256_setzero_si256();
  c.one = _mm256_set1_epi32(1);
  c.minus_one = _mm256_set1_epi32(-1);
  c.seven = _mm256_set1_epi32(7);
  c.top = _mm256_set1_epi32(static_cast<int>(levels_.size()) - 1);
  c.last_col = _mm256_set1_epi32(cols_ - 1);
  c.last_row = _mm256_set1_epi32(rows_ - 1);
  c.data = data_.get();

  int live = 0;  // packets with a ray in some lane
  bool has_ray[kPackets];
  for (int k = 0; k < kPackets; ++k) {
    Packet& p = packets[k];
    p.idle = 0;
    bool any = false;
    for (int lane = 0; lane < 8; ++lane) {
      p.hit_t[lane] = 0.0f;
      p.iu[lane] = p.iv[lane] = p.level[lane] = p.address[lane] = 0;  // a valid address for inactive lanes
      any = refill(p, lane) || any;
    }
    has_ray[k] = any;
    live += any;
  }
  while (live > 0) {
    for (int k = 0; k < kPackets; ++k) {
      if (!has_ray[k]) continue;
      Packet& p = packets[k];
      step(p, c);
      // Refill a lane as soon as it is idle (the drain visits only the idle lanes); once no ray is
      // left, retire the packet when all its lanes are idle.
      if (p.idle != 0) {
        drain(p);
        if (next >= count && _mm256_testz_si256(load_i(p.active), c.minus_one)) {
          has_ray[k] = false;
          --live;
        }
      }
    }
  }
}
#else
void GridTracer::trace_batch_avx2(const Ray* rays, RayHit* hits, std::size_t count) const {
  RayTracer::trace_batch(rays, hits, count);
}
#endif

}  // namespace devre::world
