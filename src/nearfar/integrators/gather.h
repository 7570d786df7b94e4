// Integrator `gather`: the brute-force final gather that every cache is measured against.
//
// At the first diffuse hit of a camera ray: emission + exact direct light (one light sample,
// NEE) + rho/pi * E_indirect, with E_indirect = pi/N * sum of the radiance that N stratified
// cosine-weighted gather rays read from the secondary source (emission excluded: direct light
// already counts the emitters; rays that escape add nothing for the same reason, unless
// environment=gather moves the sky from the direct light to the gather rays).
//
// Parameters (defaults):
//   rays = 64              gather rays per shading point (stratified: an Owen-scrambled Sobol
//                          (0,2)-sequence over the hemisphere)
//   light_samples = 8      light samples for the direct light at the shading point
//   environment = direct   where the sky comes from: direct (light sampling) | gather (the
//                          gather rays that escape read it; see EnvironmentLighting)
//   secondary = photon     what a gather ray reads: photon | path
//   direct = exact         photon source only: exact (shadow rays at gather hits) | photon
//   photons = 200000, photon_k = 50, photon_precompute_fraction = 0.125, photon_max_bounces = 64
//   max_depth = 64, rr_depth = 3    for secondary=path
// References: Jensen 1996 (photon maps, final gathering); Christensen 1999; method.md section 2.
#pragma once

#include <memory>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/integrator.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

class Params;

// Light samples per camera sample for the exact direct light of the final gathers (`gather`,
// `irradiance_cache`, `radiance_cache`, `near_field_only`): the sky through a window is a small,
// mostly occluded light, and one sample leaves fireflies that no cache can remove.
inline constexpr int kDefaultLightSamples = 8;

// Where a final gather takes the environment (sky) from, parameter `environment`:
//   direct  sampled with the other lights at every camera sample (light sample + BSDF ray, MIS);
//   gather  read by the gather (and far-field) rays that escape, so that it is cached and
//           interpolated with the rest of the indirect light (method.md 3.2: "a miss: the
//           environment"); the direct light then samples the other lights only.
// Lights at infinity that are not the environment (sun disks) are always direct light.
enum class EnvironmentLighting { kDirect, kGather };
EnvironmentLighting read_environment_lighting(Params& params, EnvironmentLighting fallback);
const char* environment_lighting_name(EnvironmentLighting environment);

// What a gather ray that escapes in direction w reads: the environment when it is gathered,
// else nothing.
Rgb escaped_gather_radiance(const Scene& scene, Vec3f w, EnvironmentLighting environment);

struct GatherSettings {
  int rays = 64;
  int light_samples = kDefaultLightSamples;
  EnvironmentLighting environment = EnvironmentLighting::kDirect;
  SecondarySettings secondary;
};

GatherSettings read_gather_settings(Params& params);

// E_indirect at a shading point from `rays` gather rays (W/m^2): pi/N * sum L_secondary.
// `n` is the shading normal, `ng` the geometric one, both facing the viewer. Shared by the
// caches, which gather the same way.
Rgb gather_indirect_irradiance(const Scene& scene, const SecondaryRadiance& source, Vec3f p, Vec3f n,
                               Vec3f ng, int rays, uint64_t seed, EnvironmentLighting environment,
                               RayCounters& ray_counters);

// The seed of a shading point's gather rays, drawn from the camera sample's sampler (one 1-D
// value). Every integrator that gathers like `gather` uses it, so that a fresh gather at the same
// sample sees the same rays.
uint64_t gather_seed(Sampler& sampler);

class GatherIntegrator final : public Integrator {
 public:
  explicit GatherIntegrator(GatherSettings settings);
  std::string name() const override { return "gather"; }
  Json settings() const override;
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override;

 private:
  GatherSettings settings_;
  std::unique_ptr<SecondaryRadiance> source_;
};

// Integrator `photon_view`: the photon map's outgoing radiance at the first hit (emission
// included), to see the GI solution the gathers read. Same photon parameters as `gather`.
class PhotonViewIntegrator final : public Integrator {
 public:
  explicit PhotonViewIntegrator(SecondarySettings settings);
  std::string name() const override { return "photon_view"; }
  Json settings() const override;
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override;

 private:
  SecondarySettings settings_;
  std::unique_ptr<PhotonSecondary> source_;
};

// The first diffuse hit of a camera ray: emission seen directly, or the environment on a miss.
// Returns false on a miss (with *background set), true with *hit filled otherwise; fills AOVs.
bool first_diffuse_hit(const Ray& ray, const Scene& scene, RayCounters& rays, SurfaceHit* hit,
                       Rgb* background, FirstHit* first_hit);

// A first hit ready to shade: the hit, the direction back to the camera, the shading and
// geometric normals turned towards it, and the albedo there.
struct ShadingContext {
  SurfaceHit hit;
  Vec3f wo, n, ng;
  Rgb albedo;
};

// first_diffuse_hit, then the ShadingContext. False on a miss, with *background set.
bool shade_first_hit(const Ray& ray, const Scene& scene, RayCounters& rays, ShadingContext* shading,
                     Rgb* background, FirstHit* first_hit);

// The part of L that every final gather shares: emission towards the camera plus exact direct
// light, the mean of `light_samples` samples of sample_direct_light_for_gather (gather rays never
// count emitters). `skip_environment` as in sample_direct_light.
Rgb emitted_and_direct(const Scene& scene, const ShadingContext& shading, Sampler& sampler,
                       RayCounters& rays, int light_samples, bool skip_environment);

}  // namespace nearfar
