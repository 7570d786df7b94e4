// Rays and the raw hits of the acceleration structure (no shading data).
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "nearfar/math/vec.h"

namespace nearfar {

struct Ray {
  Vec3f origin;
  Vec3f direction;  // need not be unit length; t is in units of |direction|
  float tnear = 0;
  float tfar = std::numeric_limits<float>::infinity();
};

// Embree's bound on every component of a ray's origin and direction (FLT_LARGE in its
// RayK::valid(); Debian's Embree asserts it and aborts the process otherwise).
inline constexpr float kEmbreeMaxRayComponent = 1.844e18f;

// True when Embree accepts `r`: every origin and direction component of magnitude <=
// kEmbreeMaxRayComponent (false for NaN and infinities), and tnear, tfar not NaN (tfar may be
// +inf). Scene::intersect and Scene::occluded, the only callers of accel/, refuse rays that fail
// it (counted in RayCounters::refused). With SSE2 the eight floats are two vectors: |v| <= limit
// (false for NaN) in two compares, about ten instructions a ray.
inline bool ray_is_traceable(const Ray& r) {
  static_assert(sizeof(Ray) == 8 * sizeof(float) && offsetof(Ray, direction) == 3 * sizeof(float) &&
                    offsetof(Ray, tfar) == 7 * sizeof(float),
                "Ray: origin, direction, tnear, tfar as eight unpadded floats");
  constexpr float m = kEmbreeMaxRayComponent, inf = std::numeric_limits<float>::infinity();
#if defined(__SSE2__)
  const float* f = reinterpret_cast<const float*>(&r);
  const __m128 magnitude = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 a = _mm_and_ps(_mm_loadu_ps(f), magnitude);      // |ox| |oy| |oz| |dx|
  const __m128 b = _mm_and_ps(_mm_loadu_ps(f + 4), magnitude);  // |dy| |dz| |tnear| |tfar|
  return (_mm_movemask_ps(_mm_cmple_ps(a, _mm_set1_ps(m))) &
          _mm_movemask_ps(_mm_cmple_ps(b, _mm_setr_ps(m, m, inf, inf)))) == 0xF;
#else
  return std::fabs(r.origin.x) <= m && std::fabs(r.origin.y) <= m && std::fabs(r.origin.z) <= m &&
         std::fabs(r.direction.x) <= m && std::fabs(r.direction.y) <= m && std::fabs(r.direction.z) <= m &&
         std::fabs(r.tnear) <= inf && std::fabs(r.tfar) <= inf;
#endif
}

struct RayHit {
  float t = 0;
  uint32_t triangle = 0;  // global triangle index into the scene's arrays
  float b1 = 0, b2 = 0;   // barycentrics of vertices 1 and 2
};

// The offset that lifts a ray's origin off the surface it starts on at `p`. It scales with the
// magnitude of the coordinates: float hit points are accurate to a few ulps of max|p|, and 2e-5
// relative is ~170 ulps, far above that and far below any feature size.
inline float ray_offset_scale(Vec3f p) {
  return 2e-5f * (1.0f + std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z))));
}

// A ray leaving `p` in direction `d`, offset along the normal `n_facing` (on the side of d) so
// that it does not hit the surface it starts on.
inline Ray spawn_ray(Vec3f p, Vec3f n_facing, Vec3f d) {
  const float eps = ray_offset_scale(p);
  Ray r;
  r.origin = p + n_facing * (dot(n_facing, d) >= 0 ? eps : -eps);
  r.direction = d;
  return r;
}

// A shadow ray from `p` towards a point at `distance` along unit `wi` (infinite for lights at
// infinity), stopping just short of it.
inline Ray spawn_shadow_ray(Vec3f p, Vec3f n_facing, Vec3f wi, float distance) {
  Ray r = spawn_ray(p, n_facing, wi);
  if (std::isfinite(distance)) r.tfar = std::max(0.0f, distance * (1.0f - 1e-4f) - 2 * ray_offset_scale(p));
  return r;
}

// A traced ray as recorded for benchmarks (bench/ replays them against bare Embree).
struct LoggedRay {
  Ray ray;
  bool shadow = false;
};

// Per-thread ray counts, summed into the render statistics after each tile. When `log` is set,
// every query is also appended to it (benchmarks only; costs one branch per ray otherwise).
struct RayCounters {
  uint64_t closest = 0;  // closest-hit queries
  uint64_t shadow = 0;   // any-hit (occlusion) queries
  uint64_t refused = 0;  // queries refused without tracing: the ray failed ray_is_traceable
  std::vector<LoggedRay>* log = nullptr;
};

}  // namespace nearfar
