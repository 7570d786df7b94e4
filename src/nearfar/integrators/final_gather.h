// The final gather that `gather` and the caches share: N stratified cosine-weighted gather rays
// from a shading point, each reading the secondary source where it lands (method.md, section 2).
#pragma once

#include <cstdint>

#include "nearfar/accel/ray.h"
#include "nearfar/math/sampler.h"

namespace nearfar {

class Params;
class Scene;
class SecondaryRadiance;

// Where a final gather takes the environment (sky) from, parameter `environment`:
//   direct  sampled with the other lights at every camera sample (light sample + BSDF ray, MIS);
//   gather  read by the gather (and far-field) rays that escape, so that it is cached and
//           interpolated with the rest of the indirect light (method.md 3.2: "a miss: the
//           environment"); the direct light then samples the other lights only.
// Lights at infinity that are not the environment (sun disks) are always direct light.
enum class EnvironmentLighting { kDirect, kGather };
EnvironmentLighting read_environment_lighting(Params& params, EnvironmentLighting fallback);
const char* environment_lighting_name(EnvironmentLighting environment);

// What a gather ray that escapes in direction w reads: the environment when it is gathered,
// else nothing.
Rgb escaped_gather_radiance(const Scene& scene, Vec3f w, EnvironmentLighting environment);

// E_indirect at a shading point from `rays` gather rays (W/m^2): pi/N * sum L_secondary.
// `n` is the shading normal, `ng` the geometric one, both facing the viewer. Ray j reads
// Sampler(seed, 0, 0, j), so the same seed gives the same rays.
Rgb gather_indirect_irradiance(const Scene& scene, const SecondaryRadiance& source, Vec3f p, Vec3f n,
                               Vec3f ng, int rays, uint64_t seed, EnvironmentLighting environment,
                               RayCounters& ray_counters);

// The seed of a shading point's gather rays, drawn from the camera sample's sampler (one 1-D
// value). Every integrator that gathers like `gather` uses it, so that a fresh gather at the same
// sample sees the same rays.
uint64_t gather_seed(Sampler& sampler);

}  // namespace nearfar
