#pragma once
// A ray's traversal set-up in the grid tracer (world/ray_tracer.h), shared by the scalar trace()
// and the AVX2 kernel. Private to the world core.

#include "world/ray_tracer.h"

namespace devre::world {

// ---------------------------------------------------------------------------------------------
// GridTracer
//
// Grid coordinates: u along columns (east), v along rows (south), both in cells; z and the ray
// parameter t stay in metres. The scalar trace() and the AVX2 kernel do the same float operations
// in the same order (no FMA), so they agree bit for bit.
struct GridTracer::Setup {
  float ou, ov, oz;           // origin [cells, cells, m]
  float du, dv;               // direction [cells per m along the ray]
  float inv_du, inv_dv;       // 1 / du, 1 / dv; huge for a zero component (never reaches its boundary)
  float dz_pos, dz_neg;       // dz split by sign, so that the deepest z needs no branch
  float inv_dz;               // 1 / dz for a descending ray, else 0
  float t0, t1;               // the part of the ray to walk [m]
  int iu, iv, level;          // start cell and level
  bool u_forward, v_forward;  // du >= 0, dv >= 0
};

}  // namespace devre::world
