#include "nearfar/gi/direct_light.h"

#include <algorithm>
#include <cmath>

#include "nearfar/math/frame.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

Rgb sample_direct_light(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo,
                        Sampler& sampler, RayCounters& rays, bool use_mis, bool skip_environment,
                        bool skip_delta) {
  float pmf = 0;
  const int li = scene.sample_light(sampler.get_1d(), &pmf, skip_environment, skip_delta);
  const Vec2f u = sampler.get_2d();
  if (li < 0 || pmf <= 0) return Rgb(0.0f);
  LightSample ls;
  if (!scene.lights()[li]->sample(hit.p, u, &ls)) return Rgb(0.0f);
  const float cos_theta = dot(n, ls.wi);
  if (cos_theta <= 0 || dot(ng, ls.wi) <= 0 || !(ls.pdf > 0)) return Rgb(0.0f);
  if (scene.occluded(spawn_shadow_ray(hit.p, ng, ls.wi, ls.distance), rays)) return Rgb(0.0f);
  const Rgb f = albedo * kInvPi;
  if (ls.is_delta) return f * ls.radiance * (cos_theta / pmf);
  const float light_pdf = pmf * ls.pdf;
  const float weight = use_mis ? power_heuristic(1, light_pdf, 1, cosine_hemisphere_pdf(cos_theta)) : 1.0f;
  return f * ls.radiance * (cos_theta * weight / light_pdf);
}

Rgb sample_direct_light_for_gather(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng,
                                   Rgb albedo, Sampler& sampler, RayCounters& rays, bool skip_environment,
                                   bool skip_delta) {
  Rgb L(0.0f);
  // Light sampling; MIS weights only for the lights that the BSDF ray below can also reach.
  float pmf = 0;
  const int li = scene.sample_light(sampler.get_1d(), &pmf, skip_environment, skip_delta);
  const Vec2f u = sampler.get_2d();
  LightSample ls;
  if (li >= 0 && pmf > 0 && scene.lights()[li]->sample(hit.p, u, &ls)) {
    const float cos_theta = dot(n, ls.wi);
    if (cos_theta > 0 && dot(ng, ls.wi) > 0 && ls.pdf > 0 &&
        !scene.occluded(spawn_shadow_ray(hit.p, ng, ls.wi, ls.distance), rays)) {
      const Rgb f = albedo * kInvPi;
      if (ls.is_delta) {
        L += f * ls.radiance * (cos_theta / pmf);
      } else {
        const float light_pdf = pmf * ls.pdf;
        const bool at_infinity = !std::isfinite(ls.distance);
        const float weight = at_infinity ? power_heuristic(1, light_pdf, 1, cosine_hemisphere_pdf(cos_theta)) : 1.0f;
        L += f * ls.radiance * (cos_theta * weight / light_pdf);
      }
    }
  }
  // BSDF sampling towards the lights at infinity.
  const Vec3f local = sample_cosine_hemisphere(sampler.get_2d());
  if (scene.infinite_lights().empty() || local.z <= 0) return L;
  const Vec3f wi = normalize(Frame(n).to_world(local));
  if (dot(wi, ng) <= 0) return L;
  Rgb Le(0.0f);
  const float bsdf_pdf = cosine_hemisphere_pdf(local.z);
  for (int i : scene.infinite_lights()) {
    if (skip_environment && i == scene.environment_light()) continue;
    const Light& light = *scene.lights()[i];
    const Rgb e = light.escaped_radiance(wi);
    if (is_black(e)) continue;
    Le += e * power_heuristic(1, bsdf_pdf, 1, scene.light_pmf(i, skip_environment, skip_delta) * light.escaped_pdf(wi));
  }
  if (is_black(Le) || scene.occluded(spawn_shadow_ray(hit.p, ng, wi, INFINITY), rays)) return L;
  return L + albedo * Le;  // f cos / pdf = albedo for a Lambertian surface
}

Rgb delta_light(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo, int light,
                RayCounters& rays) {
  LightSample ls;
  if (!scene.lights()[light]->sample(hit.p, Vec2f(0.5f, 0.5f), &ls)) return Rgb(0.0f);
  const float cos_theta = dot(n, ls.wi);
  if (cos_theta <= 0 || dot(ng, ls.wi) <= 0 || !(ls.pdf > 0)) return Rgb(0.0f);
  if (scene.occluded(spawn_shadow_ray(hit.p, ng, ls.wi, ls.distance), rays)) return Rgb(0.0f);
  return albedo * kInvPi * ls.radiance * cos_theta;
}

bool exact_delta_lights(const Scene& scene, int light_samples) {
  const size_t delta = scene.delta_lights().size();
  return delta > 0 && delta <= size_t(std::max(1, light_samples));
}

}  // namespace nearfar
