#include "nearfar/integrators/final_gather.h"

#include "nearfar/gi/secondary_radiance.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"

namespace nearfar {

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

}  // namespace nearfar
