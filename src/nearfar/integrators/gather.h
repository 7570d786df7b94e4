// Integrator `gather`: the brute-force final gather that every cache is measured against.
//
// At the first diffuse hit of a camera ray: emission + exact direct light (light_samples light
// samples, NEE) + rho/pi * E_indirect, with E_indirect = pi/N * sum of the radiance that N
// stratified cosine-weighted gather rays read from the secondary source (emission excluded:
// direct light already counts the emitters). Rays that escape read the sky (environment=gather,
// the default, as the caches do), or nothing when environment=direct samples it as direct light.
//
// Parameters (defaults):
//   rays = 64              gather rays per shading point (stratified: an Owen-scrambled Sobol
//                          (0,2)-sequence over the hemisphere)
//   light_samples = 0      light samples per camera sample for the direct light at the shading
//                          point (delta lights once each, exactly: emitted_and_direct); 0: 32 a
//                          pixel over its samples, 1 to 8 each (8 up to 4 spp, 2 at 16:
//                          resolve_light_samples, first_hit_shading.h)
//   environment = gather   where the sky comes from: gather (the gather rays that escape read
//                          it, as in the caches, so that a gather is their reference from the
//                          same GI solution) | direct (light sampling). Measured, FLIP against
//                          path references, 4 spp, 64 rays: Breakfast Room 0.0911 vs 0.1552
//                          direct (the sky through the blinds is a small light for the light
//                          samples), Sponza 0.0759 vs 0.0766, default scene 0.0443 vs 0.0522,
//                          dragon room 0.0456 vs 0.0547; the displaced floor with 1024 rays
//                          0.0417 vs 0.0492 (docs/integrators.md)
//   secondary = photon     what a gather ray reads: photon | path
//   direct = texel, photons = 200000, photon_k = 50, photon_precompute_fraction = 1, ...: the
//                          photon source's, as for every final gather (docs/integrators.md,
//                          "The secondary source")
//   photon_continue = 1, photon_continue_bounces = 1   Jensen's rule for near gather hits
//                          (secondary_sources.h)
//   photon_lookup = atlas, photon_atlas_texel = 1   the estimate per triangle texel
//                          (gi/photon_atlas.h) or by a tree search at each hit (nearest)
//   max_depth = 64, rr_depth = 3    for secondary=path
// References: Jensen 1996 (photon maps, final gathering); Christensen 1999; method.md section 2.
#pragma once

#include <memory>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/final_gather.h"
#include "nearfar/integrators/first_hit_shading.h"
#include "nearfar/integrators/integrator.h"

namespace nearfar {

class Params;

struct GatherSettings {
  int rays = 64;
  int light_samples = 0;  // 0: kLightSamplesPerPixel over the spp (resolve_light_samples)
  EnvironmentLighting environment = EnvironmentLighting::kGather;
  SecondarySettings secondary;
};

GatherSettings read_gather_settings(Params& params);

class GatherIntegrator final : public Integrator {
 public:
  explicit GatherIntegrator(GatherSettings settings);
  std::string name() const override { return "gather"; }
  Json settings() const override;
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override;

 private:
  GatherSettings settings_;
  std::unique_ptr<SecondaryRadiance> source_;
  int light_samples_ = kDefaultLightSamples;  // per camera sample, resolved by prepare()
};

}  // namespace nearfar
