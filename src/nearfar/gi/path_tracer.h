// Unidirectional path tracing for diffuse scenes: next-event estimation with multiple importance
// sampling (power heuristic) against cosine-weighted BSDF sampling for area lights, sun disks and
// the environment (direct_light.h); Russian roulette on the throughput. Used by the `path`
// integrator and by the `path` secondary-radiance source of the final gathers.
#pragma once

#include "nearfar/accel/ray.h"
#include "nearfar/gi/first_hit.h"
#include "nearfar/math/sampler.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Params;
class Scene;
struct SurfaceHit;

struct PathSettings {
  int max_depth = 64;  // maximum number of scattering events; 0: emission seen directly only
  int rr_depth = 3;    // Russian roulette starts after this many bounces
};

// Reads `max_depth` and `rr_depth`.
PathSettings read_path_settings(Params& params);
Json path_settings_json(const PathSettings& settings);

// Radiance arriving along `ray`. `bounces_so_far` counts scattering events already on the path
// (0 for a camera ray). When `prior_pdf` > 0 the ray was BSDF-sampled with that solid-angle
// density, and emitters it hits are MIS-weighted against light sampling from `prior_point`;
// prior_pdf == 0 means nothing sampled those emitters (camera rays, gathers), so they count fully.
Rgb trace_path(const Scene& scene, Ray ray, Sampler& sampler, RayCounters& rays,
               const PathSettings& settings, int bounces_so_far, float prior_pdf,
               Vec3f prior_point, FirstHit* first_hit);

// Radiance reflected from `hit` towards `wo` (direct light by NEE + MIS, then a continued path):
// the outgoing radiance without the surface's own emission. `bounces_so_far` includes this hit.
Rgb reflected_radiance(const Scene& scene, const SurfaceHit& hit, Vec3f wo, Sampler& sampler,
                       RayCounters& rays, const PathSettings& settings, int bounces_so_far);

}  // namespace nearfar
