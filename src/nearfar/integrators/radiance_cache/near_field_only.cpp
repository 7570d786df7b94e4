#include "nearfar/integrators/radiance_cache/near_field_only.h"

#include "nearfar/integrators/gather.h"
#include "nearfar/integrators/radiance_cache/settings.h"
#include "nearfar/math/equirect.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"

namespace nearfar {

NearFieldOnlySettings read_near_field_only_settings(Params& p) {
  NearFieldOnlySettings s;
  s.alpha = p.get_float("alpha", s.alpha, 0.0f, 1e30f);
  s.alpha_fraction = p.get_float("alpha_fraction", s.alpha_fraction, 1e-5f, 1.0f);
  s.near_samples = p.get_int("near_samples", s.near_samples, 1, 4096);
  s.light_samples = p.get_int("light_samples", s.light_samples, 0, 4096);
  if (p.has("ambient")) s.ambient = p.get_rgb("ambient", Rgb(0.0f));
  else p.get_rgb("ambient", Rgb(0.0f));  // listed as a known parameter all the same
  s.near_field = read_near_field_settings(p);
  return s;
}

NearFieldOnlyIntegrator::NearFieldOnlyIntegrator(NearFieldOnlySettings settings) : settings_(std::move(settings)) {}

Json NearFieldOnlyIntegrator::settings() const {
  Json j{{"alpha", settings_.alpha}, {"alpha_fraction", settings_.alpha_fraction},
         {"near_samples", settings_.near_samples}, {"light_samples", settings_.light_samples}};
  if (settings_.ambient) j["ambient"] = {settings_.ambient->x, settings_.ambient->y, settings_.ambient->z};
  j.update(near_field_settings_json(settings_.near_field));
  if (alpha_ > 0) j["alpha_resolved"] = alpha_;
  if (settings_.light_samples == 0) j["light_samples_resolved"] = light_samples_;
  return j;
}

void NearFieldOnlyIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  alpha_ = resolve_alpha(scene, settings_.alpha, settings_.alpha_fraction);
  light_samples_ = resolve_light_samples(settings_.light_samples, context.spp);
  environment_light_ = scene.environment_light();
  if (settings_.ambient) {
    ambient_ = *settings_.ambient;
  } else {
    // The environment's mean radiance over the sphere.
    Rgb sum(0.0f);
    const int n = 64;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const Vec2f uv{(j + 0.5f) / (2 * n), (i + 0.5f) / n};
        const Vec3f w = equirect_to_direction(uv);
        const Rgb L = environment_light_ >= 0 ? scene.lights()[environment_light_]->escaped_radiance(w) : Rgb(0.0f);
        sum += L * std::sin(kPi * uv.y);
      }
    ambient_ = sum * (kPi / n) * (kPi / n) / (4 * kPi);  // (integral over the sphere) / 4 pi
  }
  ScopedTimer timer(context.stats, "near_field_only.near_mesh");
  near_ = std::make_unique<NearField>(scene, alpha_, nullptr, PieceRadiance::kDirectOnly, settings_.near_samples,
                                      context.image.seed(), settings_.near_field);
}

Rgb NearFieldOnlyIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                      FirstHit* first_hit) const {
  ShadingContext shading;
  Rgb background;
  if (!shade_first_hit(ray, scene, rays, &shading, &background, first_hit)) return background;
  const NearFieldContribution near = near_->evaluate(shading.hit.p, shading.n, nullptr, rays);
  // Ambient irradiance pi L_amb, occluded analytically by the near geometry.
  const Rgb e = ambient_ * (kPi * std::max(1.0f - near.sum_f, 0.0f)) + near.irradiance;
  // The environment is the ambient term here; every other light is exact direct light.
  return emitted_and_direct(scene, shading, sampler, rays, light_samples_, /*skip_environment=*/true) +
         shading.albedo * kInvPi * e;
}

void NearFieldOnlyIntegrator::report(Stats& stats) const {
  stats.add("near_field_only.alpha", alpha_);
  if (near_) stats.add("near_field_only.near_pieces", double(near_->piece_count()));
}

}  // namespace nearfar
