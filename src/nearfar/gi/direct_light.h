// Direct light at a diffuse surface point by next-event estimation: one light sample (the light
// chosen in proportion to its power, Scene::sample_light) and a shadow ray. Shared by the path
// tracer, the photon source's exact direct light and the final gathers.
#pragma once

#include "nearfar/accel/ray.h"
#include "nearfar/math/sampler.h"

namespace nearfar {

class Scene;
struct SurfaceHit;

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

}  // namespace nearfar
