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
  // The one light that the BSDF ray below also samples: the environment, unless skipped.
  const int env = skip_environment ? -1 : scene.environment_light();
  // Light sampling; MIS weights only for the environment.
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
        const float weight = li == env ? power_heuristic(1, light_pdf, 1, cosine_hemisphere_pdf(cos_theta)) : 1.0f;
        L += f * ls.radiance * (cos_theta * weight / light_pdf);
      }
    }
  }
  // BSDF sampling towards the environment. A sun disk is left to its own light samples: they
  // cover its cone evenly, where a cosine ray reaches it with about its solid angle's
  // probability (7e-5 for the sun's 0.53 degrees), and the power heuristic then gives such a
  // hit almost no weight anyway.
  if (env < 0) return L;
  const Vec3f local = sample_cosine_hemisphere(sampler.get_2d());
  if (local.z <= 0) return L;
  const Vec3f wi = normalize(Frame(n).to_world(local));
  if (dot(wi, ng) <= 0) return L;
  const Light& light = *scene.lights()[env];
  const Rgb e = light.escaped_radiance(wi);
  if (is_black(e)) return L;
  const float bsdf_pdf = cosine_hemisphere_pdf(local.z);
  const Rgb Le = e * power_heuristic(1, bsdf_pdf, 1, scene.light_pmf(env, false, skip_delta) * light.escaped_pdf(wi));
  if (scene.occluded(spawn_shadow_ray(hit.p, ng, wi, INFINITY), rays)) return L;
  return L + albedo * Le;  // f cos / pdf = albedo for a Lambertian surface
}

Rgb delta_lights_direct(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo,
                        RayCounters& rays) {
  Rgb L(0.0f);
  for (int li : scene.delta_lights()) {
    LightSample ls;
    if (!scene.lights()[li]->sample(hit.p, Vec2f(0.5f, 0.5f), &ls)) continue;
    const float cos_theta = dot(n, ls.wi);
    if (cos_theta <= 0 || dot(ng, ls.wi) <= 0 || !(ls.pdf > 0)) continue;
    if (scene.occluded(spawn_shadow_ray(hit.p, ng, ls.wi, ls.distance), rays)) continue;
    L += albedo * kInvPi * ls.radiance * cos_theta;
  }
  return L;
}

bool exact_delta_lights(const Scene& scene, int light_samples) {
  const size_t delta = scene.delta_lights().size();
  return delta > 0 && delta <= size_t(std::max(1, light_samples));
}

}  // namespace nearfar
