// Rays and the raw hits of the acceleration structure (no shading data).
#pragma once

#include <algorithm>
#include <cmath>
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
// kEmbreeMaxRayComponent (false for NaN and infinities: every comparison with NaN is false), and
// tnear, tfar not NaN (tfar may be +inf). Scene::intersect and Scene::occluded, the only callers of
// accel/, refuse rays that fail it (counted in RayCounters::refused). Six compares a ray.
inline bool ray_is_traceable(const Ray& r) {
  constexpr float m = kEmbreeMaxRayComponent;
  return std::fabs(r.origin.x) <= m && std::fabs(r.origin.y) <= m && std::fabs(r.origin.z) <= m &&
         std::fabs(r.direction.x) <= m && std::fabs(r.direction.y) <= m && std::fabs(r.direction.z) <= m &&
         !std::isnan(r.tnear) && !std::isnan(r.tfar);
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
