#pragma once
// Whether the world's AVX2 kernels are built: on x86-64 with GCC or Clang (function-level target
// attribute, run-time CPU check); elsewhere the ray tracer's trace_batch() falls back to trace().
// Private to the world core.

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DEVRE_WORLD_AVX2 1
#else
#define DEVRE_WORLD_AVX2 0
#endif

#if DEVRE_WORLD_AVX2
#include <immintrin.h>
#endif
