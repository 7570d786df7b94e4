#include "nearfar/gi/path_tracer.h"

#include <cmath>

#include "nearfar/gi/direct_light.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"

namespace nearfar {

PathSettings read_path_settings(Params& params) {
  PathSettings s;
  s.max_depth = params.get_int("max_depth", s.max_depth, 0, 100000);
  s.rr_depth = params.get_int("rr_depth", s.rr_depth, 0, 100000);
  return s;
}

Json path_settings_json(const PathSettings& s) {
  return Json{{"max_depth", s.max_depth}, {"rr_depth", s.rr_depth}};
}

namespace {

struct Scatter {
  Rgb direct{0.0f};        // NEE estimate of the reflected direct light
  bool continues = false;  // a BSDF direction was found above the surface
  Ray next;
  Rgb throughput{0.0f};    // f cos / pdf = albedo for a Lambertian surface
  float pdf = 0;           // solid-angle density of next.direction
};

Scatter scatter(const Scene& scene, const SurfaceHit& hit, Vec3f wo, Sampler& sampler, RayCounters& rays) {
  Scatter s;
  const auto [n, ng] = hit.facing(wo);
  const Rgb albedo = scene.material(hit.material).albedo_at(hit.uv);
  s.direct = sample_direct_light(scene, hit, n, ng, albedo, sampler, rays, /*use_mis=*/true);
  const Vec3f local = sample_cosine_hemisphere(sampler.get_2d());
  const Vec3f wi = normalize(Frame(n).to_world(local));
  // A shading normal can send a direction below the geometric surface: absorb it.
  if (local.z <= 0 || dot(wi, ng) <= 0 || is_black(albedo)) return s;
  s.continues = true;
  s.throughput = albedo;
  s.pdf = cosine_hemisphere_pdf(local.z);
  s.next = spawn_ray(hit.p, ng, wi);
  return s;
}

}  // namespace

Rgb trace_path(const Scene& scene, Ray ray, Sampler& sampler, RayCounters& rays,
               const PathSettings& settings, int bounces, float prior_pdf, Vec3f prior_point,
               FirstHit* first_hit) {
  Rgb L(0.0f), beta(1.0f);
  for (;;) {
    SurfaceHit hit;
    if (!scene.intersect(ray, &hit, rays)) {
      const Vec3f w = normalize(ray.direction);
      for (int li : scene.infinite_lights()) {
        const Light& light = *scene.lights()[li];
        const Rgb Le = light.escaped_radiance(w);
        if (is_black(Le)) continue;
        const float weight = prior_pdf > 0
            ? power_heuristic(1, prior_pdf, 1, scene.light_pmf(li) * light.escaped_pdf(w)) : 1.0f;
        L += beta * Le * weight;
      }
      break;
    }
    const Vec3f wo = -normalize(ray.direction);
    if (first_hit && !first_hit->valid) {
      first_hit->valid = true;
      first_hit->albedo = scene.material(hit.material).albedo_at(hit.uv);
      first_hit->normal = hit.facing(wo).n;
      first_hit->depth = hit.t * length(ray.direction);
    }
    if (hit.light >= 0) {
      const AreaLight* area = scene.area_light(hit.light);
      const Rgb Le = area->emitted(hit.ng, wo);
      if (!is_black(Le)) {
        const float weight = prior_pdf > 0
            ? power_heuristic(1, prior_pdf, 1, scene.light_pmf(hit.light) * area->pdf(prior_point, hit.p, hit.ng))
            : 1.0f;
        L += beta * Le * weight;
      }
    }
    if (bounces >= settings.max_depth) break;
    const Scatter s = scatter(scene, hit, wo, sampler, rays);
    L += beta * s.direct;
    if (!s.continues) break;
    beta *= s.throughput;
    ++bounces;
    if (bounces > settings.rr_depth) {
      const float q = std::min(0.95f, max_component(beta));
      if (sampler.get_1d() >= q) break;
      beta /= q;
    }
    prior_pdf = s.pdf;
    prior_point = hit.p;
    ray = s.next;
  }
  return L;
}

Rgb reflected_radiance(const Scene& scene, const SurfaceHit& hit, Vec3f wo, Sampler& sampler,
                       RayCounters& rays, const PathSettings& settings, int bounces_so_far) {
  if (bounces_so_far > settings.max_depth) return Rgb(0.0f);
  const Scatter s = scatter(scene, hit, wo, sampler, rays);
  Rgb L = s.direct;
  if (s.continues && bounces_so_far < settings.max_depth)
    L += s.throughput * trace_path(scene, s.next, sampler, rays, settings, bounces_so_far, s.pdf, hit.p, nullptr);
  return L;
}

}  // namespace nearfar
