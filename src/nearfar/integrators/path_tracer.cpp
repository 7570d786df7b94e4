#include "nearfar/integrators/path_tracer.h"

#include <cmath>
#include <limits>

#include "nearfar/math/frame.h"
#include "nearfar/math/sampling.h"

namespace nearfar {
namespace {

// Offsets scale with the magnitude of the coordinates: float hit points are accurate to a few
// ulps of max|p|, and 2e-5 relative is ~170 ulps, far above that and far below any feature size.
float offset_scale(Vec3f p) {
  return 2e-5f * (1.0f + std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z))));
}

struct Scatter {
  Rgb direct{0.0f};        // NEE estimate of the reflected direct light
  bool continues = false;  // a BSDF direction was found above the surface
  Ray next;
  Rgb throughput{0.0f};    // f cos / pdf = albedo for a Lambertian surface
  float pdf = 0;           // solid-angle density of next.direction
};

// Normals facing wo: diffuse surfaces reflect on both sides.
void facing_normals(const SurfaceHit& hit, Vec3f wo, Vec3f* n, Vec3f* ng) {
  *ng = hit.ng;
  *n = hit.ns;
  if (dot(*ng, wo) < 0) {
    *ng = -*ng;
    *n = -*n;
  }
}

Scatter scatter(const Scene& scene, const SurfaceHit& hit, Vec3f wo, Sampler& sampler, RayCounters& rays) {
  Scatter s;
  Vec3f n, ng;
  facing_normals(hit, wo, &n, &ng);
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

Ray spawn_ray(Vec3f p, Vec3f n_facing, Vec3f d) {
  const float eps = offset_scale(p);
  Ray r;
  r.origin = p + n_facing * (dot(n_facing, d) >= 0 ? eps : -eps);
  r.direction = d;
  return r;
}

Ray spawn_shadow_ray(Vec3f p, Vec3f n_facing, Vec3f wi, float distance) {
  Ray r = spawn_ray(p, n_facing, wi);
  if (std::isfinite(distance)) r.tfar = std::max(0.0f, distance * (1.0f - 1e-4f) - 2 * offset_scale(p));
  return r;
}

Rgb sample_direct_light(const Scene& scene, const SurfaceHit& hit, Vec3f n, Vec3f ng, Rgb albedo,
                        Sampler& sampler, RayCounters& rays, bool use_mis, bool skip_environment) {
  float pmf = 0;
  const int li = scene.sample_light(sampler.get_1d(), &pmf, skip_environment);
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
                                   Rgb albedo, Sampler& sampler, RayCounters& rays, bool skip_environment) {
  Rgb L(0.0f);
  // Light sampling; MIS weights only for the lights that the BSDF ray below can also reach.
  float pmf = 0;
  const int li = scene.sample_light(sampler.get_1d(), &pmf, skip_environment);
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
    Le += e * power_heuristic(1, bsdf_pdf, 1, scene.light_pmf(i, skip_environment) * light.escaped_pdf(wi));
  }
  if (is_black(Le) || scene.occluded(spawn_shadow_ray(hit.p, ng, wi, INFINITY), rays)) return L;
  return L + albedo * Le;  // f cos / pdf = albedo for a Lambertian surface
}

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
      Vec3f n, ng;
      facing_normals(hit, wo, &n, &ng);
      first_hit->valid = true;
      first_hit->albedo = scene.material(hit.material).albedo_at(hit.uv);
      first_hit->normal = n;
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
