// Unidirectional path tracing for diffuse scenes: next-event estimation with multiple importance
// sampling (power heuristic) against cosine-weighted BSDF sampling for area lights, sun disks and
// the environment; Russian roulette on the throughput. Used by the `path` integrator and by the
// `path` secondary-radiance source of the final gathers.
#pragma once

#include "nearfar/integrators/integrator.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

struct PathSettings {
  int max_depth = 64;  // maximum number of scattering events; 0: emission seen directly only
  int rr_depth = 3;    // Russian roulette starts after this many bounces
};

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

// Direct light reflected at `hit` towards `wo` from one light sample (MIS-weighted for lights
// that BSDF sampling can also reach). `n` and `ng` face wo. With `skip_environment`, only the
// other lights are sampled (the environment is accounted for elsewhere).
Rgb sample_direct_light(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo,
                        Sampler& sampler, RayCounters& rays, bool use_mis, bool skip_environment = false);

// Direct light for the final gathers, whose gather rays never count emitters: one light sample
// (area and delta lights count fully), plus, for lights at infinity with extent (sky, sun disk),
// one cosine-sampled BSDF ray MIS-combined with it (power heuristic). Light sampling alone is
// hopeless for a sky seen through a window (most of its directions are occluded); the BSDF ray
// finds the window. `skip_environment` as above.
Rgb sample_direct_light_for_gather(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng,
                                   Rgb albedo, Sampler& sampler, RayCounters& rays, bool skip_environment);

// A ray leaving `p` in direction `d`, offset along the normal `n_facing` (on the side of d) so
// that it does not hit the surface it starts on.
Ray spawn_ray(Vec3f p, Vec3f n_facing, Vec3f d);
// A shadow ray from `p` towards a point at `distance` along unit `wi` (infinite for lights at
// infinity), stopping just short of it.
Ray spawn_shadow_ray(Vec3f p, Vec3f n_facing, Vec3f wi, float distance);

}  // namespace nearfar
