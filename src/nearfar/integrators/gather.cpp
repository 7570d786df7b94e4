#include "nearfar/integrators/gather.h"

#include "nearfar/gi/direct_light.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"

namespace nearfar {

GatherSettings read_gather_settings(Params& p) {
  GatherSettings s;
  s.rays = p.get_int("rays", s.rays, 1, 1 << 20);
  s.light_samples = p.get_int("light_samples", s.light_samples, 1, 4096);
  s.environment = read_environment_lighting(p, s.environment);
  s.secondary = read_secondary_settings(p);
  return s;
}

bool first_diffuse_hit(const Ray& ray, const Scene& scene, RayCounters& rays, SurfaceHit* hit,
                       Rgb* background, FirstHit* first_hit) {
  if (!scene.intersect(ray, hit, rays)) {
    const Vec3f w = normalize(ray.direction);
    Rgb L(0.0f);
    for (int li : scene.infinite_lights()) L += scene.lights()[li]->escaped_radiance(w);
    *background = L;
    return false;
  }
  if (first_hit) {
    const Vec3f wo = -ray.direction;
    first_hit->valid = true;
    first_hit->albedo = scene.material(hit->material).albedo_at(hit->uv);
    first_hit->normal = dot(hit->ng, wo) < 0 ? -hit->ns : hit->ns;
    first_hit->depth = hit->t * length(ray.direction);
  }
  return true;
}

bool shade_first_hit(const Ray& ray, const Scene& scene, RayCounters& rays, ShadingContext* s,
                     Rgb* background, FirstHit* first_hit) {
  if (!first_diffuse_hit(ray, scene, rays, &s->hit, background, first_hit)) return false;
  s->wo = -normalize(ray.direction);
  s->ng = s->hit.ng;
  s->n = s->hit.ns;
  if (dot(s->ng, s->wo) < 0) {
    s->ng = -s->ng;
    s->n = -s->n;
  }
  s->albedo = scene.material(s->hit.material).albedo_at(s->hit.uv);
  return true;
}

Rgb emitted_and_direct(const Scene& scene, const ShadingContext& s, Sampler& sampler, RayCounters& rays,
                       int light_samples, bool skip_environment) {
  Rgb direct(0.0f);
  for (int i = 0; i < light_samples; ++i)
    direct += sample_direct_light_for_gather(scene, s.hit, s.n, s.ng, s.albedo, sampler, rays, skip_environment);
  return scene.emitted_radiance(s.hit, s.wo) + direct / float(light_samples);
}

EnvironmentLighting read_environment_lighting(Params& p, EnvironmentLighting fallback) {
  const std::string v = p.get_choice("environment", environment_lighting_name(fallback), {"direct", "gather"});
  return v == "gather" ? EnvironmentLighting::kGather : EnvironmentLighting::kDirect;
}

const char* environment_lighting_name(EnvironmentLighting e) {
  return e == EnvironmentLighting::kGather ? "gather" : "direct";
}

Rgb escaped_gather_radiance(const Scene& scene, Vec3f w, EnvironmentLighting e) {
  if (e != EnvironmentLighting::kGather || scene.environment_light() < 0) return Rgb(0.0f);
  return scene.lights()[size_t(scene.environment_light())]->escaped_radiance(w);
}

Rgb gather_indirect_irradiance(const Scene& scene, const SecondaryRadiance& source, Vec3f p, Vec3f n,
                               Vec3f ng, int rays, uint64_t seed, EnvironmentLighting environment,
                               RayCounters& counters) {
  const Frame frame(n);
  Rgb sum(0.0f);
  for (int j = 0; j < rays; ++j) {
    // Ray j takes point j of one scrambled (0,2)-sequence: the N directions are stratified.
    Sampler gather_sampler(seed, 0, 0, uint32_t(j));
    const Vec3f local = sample_cosine_hemisphere(gather_sampler.get_2d());
    const Vec3f wi = normalize(frame.to_world(local));
    if (dot(wi, ng) <= 0) continue;  // below the geometric surface: sees nothing
    SurfaceHit hit;
    if (!scene.intersect(spawn_ray(p, ng, wi), &hit, counters)) {
      sum += escaped_gather_radiance(scene, wi, environment);
      continue;
    }
    sum += source.outgoing(hit, -wi, scene, gather_sampler, counters, /*include_emission=*/false);
  }
  // Cosine-weighted: E = integral L cos = pi * E_pdf[L].
  return sum * (kPi / float(rays));
}

uint64_t gather_seed(Sampler& sampler) {
  return hash_combine(uint64_t(sampler.get_1d() * 16777216.0f), sampler.sample_index(), 0x9a7e);
}

GatherIntegrator::GatherIntegrator(GatherSettings settings)
    : settings_(std::move(settings)), source_(make_secondary(settings_.secondary)) {}

Json GatherIntegrator::settings() const {
  Json j{{"rays", settings_.rays}, {"light_samples", settings_.light_samples},
         {"environment", environment_lighting_name(settings_.environment)}};
  j.update(secondary_settings_json(settings_.secondary));
  return j;
}

void GatherIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  ScopedTimer timer(context.stats, "gi_solution");
  source_->prepare(scene, context);
}

Rgb GatherIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                               FirstHit* first_hit) const {
  ShadingContext s;
  Rgb background;
  if (!shade_first_hit(ray, scene, rays, &s, &background, first_hit)) return background;
  const EnvironmentLighting env = settings_.environment;
  Rgb L = emitted_and_direct(scene, s, sampler, rays, settings_.light_samples, env == EnvironmentLighting::kGather);
  const uint64_t seed = gather_seed(sampler);
  L += s.albedo * kInvPi * gather_indirect_irradiance(scene, *source_, s.hit.p, s.n, s.ng, settings_.rays, seed, env, rays);
  return L;
}

void GatherIntegrator::report(Stats& stats) const {
  source_->report(stats);
}

PhotonViewIntegrator::PhotonViewIntegrator(SecondarySettings settings)
    : settings_(std::move(settings)),
      source_(std::make_unique<PhotonSecondary>(settings_.photon, settings_.direct == "exact")) {}

Json PhotonViewIntegrator::settings() const { return secondary_settings_json(settings_); }

void PhotonViewIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  ScopedTimer timer(context.stats, "gi_solution");
  source_->prepare(scene, context);
}

Rgb PhotonViewIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                   FirstHit* first_hit) const {
  SurfaceHit hit;
  Rgb background;
  if (!first_diffuse_hit(ray, scene, rays, &hit, &background, first_hit)) return background;
  return source_->outgoing(hit, -normalize(ray.direction), scene, sampler, rays, /*include_emission=*/true);
}

void PhotonViewIntegrator::report(Stats& stats) const { source_->report(stats); }

}  // namespace nearfar
