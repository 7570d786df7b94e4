#include "nearfar/integrators/first_hit_shading.h"

#include <algorithm>

#include "nearfar/gi/direct_light.h"

namespace nearfar {

int resolve_light_samples(int requested, int spp) {
  if (requested > 0) return requested;
  const int per_sample = (kLightSamplesPerPixel + std::max(spp, 1) - 1) / std::max(spp, 1);
  return std::clamp(per_sample, 1, kDefaultLightSamples);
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
    first_hit->normal = hit->facing(wo).n;
    first_hit->depth = hit->t * length(ray.direction);
  }
  return true;
}

bool shade_first_hit(const Ray& ray, const Scene& scene, RayCounters& rays, ShadingContext* s,
                     Rgb* background, FirstHit* first_hit) {
  if (!first_diffuse_hit(ray, scene, rays, &s->hit, background, first_hit)) return false;
  s->wo = -normalize(ray.direction);
  const FacingNormals facing = s->hit.facing(s->wo);
  s->n = facing.n;
  s->ng = facing.ng;
  s->albedo = scene.material(s->hit.material).albedo_at(s->hit.uv);
  return true;
}

Rgb emitted_and_direct(const Scene& scene, const ShadingContext& s, Sampler& sampler, RayCounters& rays,
                       int light_samples, bool skip_environment) {
  const bool exact_delta = exact_delta_lights(scene, light_samples);
  Rgb direct = exact_delta ? delta_lights_direct(scene, s.hit, s.n, s.ng, s.albedo, rays) : Rgb(0.0f);
  if (scene.has_light_to_sample(skip_environment, exact_delta)) {
    Rgb sampled(0.0f);
    for (int i = 0; i < light_samples; ++i)
      sampled += sample_direct_light_for_gather(scene, s.hit, s.n, s.ng, s.albedo, sampler, rays, skip_environment,
                                                exact_delta);
    direct += sampled / float(light_samples);
  }
  return scene.emitted_radiance(s.hit, s.wo) + direct;
}

}  // namespace nearfar
