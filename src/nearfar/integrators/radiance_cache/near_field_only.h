// Integrator `near_field_only` (method.md 3.6): local illumination, the near field with
// direct-only piece radiance, and ambient light occluded by max(1 - sum F, 0); no gather rays.
//
//   alpha = 0 (auto), alpha_fraction = 0.015   the near-field radius, as for radiance_cache
//   near_samples = 4, light_samples = 0         as for radiance_cache
//   near_visibility = assumed, near_resolution = 16, near_reference_rays = 256, near_solid_angle = 0,
//   near_cluster_distance = 4                   as for radiance_cache
//   ambient = (the environment's mean radiance)  the ambient radiance the near field occludes
#pragma once

#include <memory>
#include <optional>

#include "nearfar/integrators/first_hit_shading.h"
#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/radiance_cache/near_field.h"

namespace nearfar {

class Params;

struct NearFieldOnlySettings {
  float alpha = 0;
  float alpha_fraction = 0.015f;
  int near_samples = 4;
  int light_samples = 0;  // 0: kLightSamplesPerPixel over the spp (resolve_light_samples)
  std::optional<Rgb> ambient;  // unset: the environment's mean radiance
  NearFieldSettings near_field;
};

NearFieldOnlySettings read_near_field_only_settings(Params& params);

class NearFieldOnlyIntegrator final : public Integrator {
 public:
  explicit NearFieldOnlyIntegrator(NearFieldOnlySettings settings);
  std::string name() const override { return "near_field_only"; }
  Json settings() const override;
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override;

 private:
  NearFieldOnlySettings settings_;
  float alpha_ = 0;
  Rgb ambient_{0.0f};
  int environment_light_ = -1;  // replaced by the ambient term, so not sampled as direct light
  int light_samples_ = kDefaultLightSamples;  // per camera sample, resolved by prepare()
  std::unique_ptr<NearField> near_;
};

}  // namespace nearfar
