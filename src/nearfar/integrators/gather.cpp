#include "nearfar/integrators/gather.h"

#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"

namespace nearfar {

GatherSettings read_gather_settings(Params& p) {
  GatherSettings s;
  s.rays = p.get_int("rays", s.rays, 1, 1 << 20);
  s.light_samples = p.get_int("light_samples", s.light_samples, 0, 4096);
  s.environment = read_environment_lighting(p, s.environment);
  s.secondary = read_secondary_settings(p);
  return s;
}

GatherIntegrator::GatherIntegrator(GatherSettings settings)
    : settings_(std::move(settings)), source_(make_secondary(settings_.secondary)) {}

Json GatherIntegrator::settings() const {
  Json j{{"rays", settings_.rays}, {"light_samples", settings_.light_samples},
         {"environment", environment_lighting_name(settings_.environment)}};
  j.update(secondary_settings_json(settings_.secondary));
  if (settings_.light_samples == 0) j["light_samples_resolved"] = light_samples_;
  return j;
}

void GatherIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  light_samples_ = resolve_light_samples(settings_.light_samples, context.spp);
  ScopedTimer timer(context.stats, "gi_solution");
  source_->prepare(scene, context);
}

Rgb GatherIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                               FirstHit* first_hit) const {
  ShadingContext s;
  Rgb background;
  if (!shade_first_hit(ray, scene, rays, &s, &background, first_hit)) return background;
  const EnvironmentLighting env = settings_.environment;
  Rgb L = emitted_and_direct(scene, s, sampler, rays, light_samples_, env == EnvironmentLighting::kGather);
  const uint64_t seed = gather_seed(sampler);
  L += s.albedo * kInvPi * gather_indirect_irradiance(scene, *source_, s.hit.p, s.n, s.ng, settings_.rays, seed, env, rays);
  return L;
}

void GatherIntegrator::report(Stats& stats) const {
  source_->report(stats);
}

}  // namespace nearfar
