// The first diffuse hit of a camera ray, ready to shade, and the part of its radiance that every
// final gather shares (emission seen directly plus exact direct light). Used by `gather`,
// `photon_view`, the irradiance cache, the radiance cache and `near_field_only`.
#pragma once

#include "nearfar/accel/ray.h"
#include "nearfar/gi/first_hit.h"
#include "nearfar/math/sampler.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

// Light samples per camera sample for the exact direct light of the final gathers (`gather`,
// `irradiance_cache`, `radiance_cache`, `near_field_only`): the sky through a window is a small,
// mostly occluded light, and one sample leaves fireflies that no cache can remove.
inline constexpr int kDefaultLightSamples = 8;
// Their parameter `light_samples` = 0 (the default) spends a budget per pixel instead:
// kLightSamplesPerPixel split over the pixel's camera samples, at most kDefaultLightSamples and at
// least 1 each: 8 up to 4 spp (where 8 was chosen), 4 at 8 spp, 2 at 16 (the renderer's default),
// 1 from 32 on. At 16 spp, 8 per sample were 128 shadow rays a pixel for the same image within
// 0.0003 of FLIP as 32 (docs/integrators.md, "How it compares").
inline constexpr int kLightSamplesPerPixel = 32;
// `requested` > 0: that many; 0: the budget over `spp` (spp <= 0, not known: as 1).
int resolve_light_samples(int requested, int spp);

// The first diffuse hit of a camera ray: emission seen directly, or the environment on a miss.
// Returns false on a miss (with *background set), true with *hit filled otherwise; fills AOVs.
bool first_diffuse_hit(const Ray& ray, const Scene& scene, RayCounters& rays, SurfaceHit* hit,
                       Rgb* background, FirstHit* first_hit);

// A first hit ready to shade: the hit, the direction back to the camera, the shading and
// geometric normals turned towards it, and the albedo there.
struct ShadingContext {
  SurfaceHit hit;
  Vec3f wo, n, ng;
  Rgb albedo;
};

// first_diffuse_hit, then the ShadingContext. False on a miss, with *background set.
bool shade_first_hit(const Ray& ray, const Scene& scene, RayCounters& rays, ShadingContext* shading,
                     Rgb* background, FirstHit* first_hit);

// The part of L that every final gather shares: emission towards the camera plus exact direct
// light (gather rays never count emitters): each delta light once, exactly (delta_lights_direct), while
// there are at most `light_samples` of them, plus the mean of `light_samples` samples of
// sample_direct_light_for_gather over the other lights. `skip_environment` as in
// sample_direct_light.
Rgb emitted_and_direct(const Scene& scene, const ShadingContext& shading, Sampler& sampler,
                       RayCounters& rays, int light_samples, bool skip_environment);

}  // namespace nearfar
