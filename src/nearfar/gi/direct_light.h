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
// other lights are sampled (the environment is accounted for elsewhere); with `skip_delta`, only
// the lights that are not Scene::delta_lights() (the caller adds delta_lights_direct).
Rgb sample_direct_light(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo,
                        Sampler& sampler, RayCounters& rays, bool use_mis, bool skip_environment = false,
                        bool skip_delta = false);

// Direct light for the final gathers, whose gather rays never count emitters, and for the photon
// atlas's texels (a texel's noise is read by every gather ray that lands in it): one light sample
// (area lights, sun disks and delta lights count fully), plus, for the environment, one
// cosine-sampled BSDF ray MIS-combined with it (power heuristic). Light sampling alone is
// hopeless for a sky seen through a window (most of its directions are occluded); the BSDF ray
// finds the window. A sun disk's own samples cover its small cone better than a BSDF ray
// could. `skip_environment` and `skip_delta` as above.
Rgb sample_direct_light_for_gather(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng,
                                   Rgb albedo, Sampler& sampler, RayCounters& rays, bool skip_environment,
                                   bool skip_delta = false);

// The exact direct light at `hit` from all of Scene::delta_lights(): one shadow ray each, no
// sample.
Rgb delta_lights_direct(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo,
                        RayCounters& rays);

// Whether an estimate that spends `light_samples` samples at a point should instead evaluate
// each delta light once, exactly (delta_lights_direct), and spend the samples on the other lights
// (skip_delta): a delta light's shadow ray gives the same answer every time, so this keeps the
// expectation with less noise and fewer rays, while there are at most light_samples of them.
bool exact_delta_lights(const Scene& scene, int light_samples);

}  // namespace nearfar
