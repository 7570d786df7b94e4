// Integrator `irradiance_cache`: the baseline the method is measured against (method.md,
// section 4), gathering from the same GI solution as `gather`.
//
// At the first diffuse hit of a camera ray it returns what `gather` returns (emission + exact
// direct light from `light_samples` samples, the same ones + rho/pi * E_indirect), with E_indirect
// interpolated from cached records instead of gathered. The records are placed before the image
// pass by a priming pass over the image (pbrt-v2; Tabellion & Lamorlette 2004), which makes the
// result independent of thread scheduling:
//   1. The shading point of every pixel of the (cropped) image: the camera ray of its sample 0,
//      exactly as the image loop will trace it, with the world size of one pixel there
//      (sqrt |dp/dx x dp/dy|, pbrt-v2's pixelSpacing; capped at 4x the unforeshortened size).
//   2. Passes over these points at decreasing spacing: the pixels on a grid of `prime_stride`
//      pixels, then the centres of that grid's squares, then the grid of half the stride, ...,
//      down to every pixel. In each pass, in parallel, the points whose coverage by the records of
//      earlier passes is below `prime_weight` get a new record (its gather seeded by
//      hash(seed, pixel)); the new records are added in pixel order after the pass, so records of
//      one pass never see each other (some redundancy, no dependence on scheduling).
//   3. The image pass only reads the cache. A look-up that no record covers (a jittered sample
//      off every record's reach, e.g. across a silhouette) gets a fresh gather of `rays` rays
//      that is NOT stored, counted as an uncovered look-up.
//
// Parameters (defaults; tuned on the Cornell box of the tests and data/default/scene.json):
//   accuracy = 0.2       a: the record reach is a * R (both weights; record.h)
//   weight = maxnorm     maxnorm (Tabellion & Lamorlette 2004, pbrt-v2) | ward (Ward 1988)
//   max_angle = 10       degrees; the largest normal difference a maxnorm record accepts
//   min_spacing = 1      pixels; the smallest record reach a * R, in pixel footprints
//   max_spacing = 30     pixels; the largest record reach
//   rays = 512           gather rays per record (M x N stratified cells, gradient_gather.h);
//                        also the rays of an uncovered look-up's fresh gather
//   light_samples = 0    light samples for the direct light at the shading point (as gather;
//                        0: 32 a pixel over its samples, 8 up to 4 spp)
//   environment = gather the sky is read by the records' gather rays and cached (as Radiance
//                        does for its sky), or `direct`: sampled at every camera sample
//                        (EnvironmentLighting in final_gather.h)
//   prime_weight = 0.7   coverage below which the priming pass makes a record (pbrt-v2 primes
//                        at 1.5 x its minweight 0.5 = 0.75)
//   prime_stride = 32    pixels between the points of the first priming pass (a power of 2)
//   gradients = both     both | rotation | translation | none: gradients used to extrapolate
//   gradient_limit = true    R <= E / |grad_t E| (luminance; Tabellion & Lamorlette 2004), and
//                        where the pixel limits raise R above that (corners, creases) the
//                        gradient is scaled to |grad_t E_c| <= E_c / R per channel instead, so
//                        no extrapolation changes E by more than a fraction a within the reach
//                        (without it, records 1 pixel from a corner extrapolate to 5x the truth)
//   neighbour_clamp = true   R_i <= R_j + |P_i - P_j| (Krivanek et al. 2006)
//   secondary, direct, photons, photon_k, ...   the GI solution, as for `gather`
//
// Counters (report): irradiance_cache.records, .gather_rays (records x cells), .lookups,
// .uncovered_lookups, .lookups_per_record, .records_per_lookup (records blended per look-up),
// .clamped_min / .clamped_max (radii raised / lowered by the pixel limits), .neighbour_clamps,
// .gradient_limited, .prime_rays; phase irradiance_cache.prime; and
// "irradiance_cache.records_sample": the first 2000 records {p, n, R, radius (= reach a R), e}.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/final_gather.h"
#include "nearfar/integrators/first_hit_shading.h"
#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/irradiance_cache/cache.h"
#include "nearfar/integrators/irradiance_cache/gradient_gather.h"

namespace nearfar {

class Params;

struct IrradianceCacheSettings {
  float accuracy = 0.2f;
  std::string weight = "maxnorm";
  float max_angle_degrees = 10.0f;
  float min_spacing = 1.0f, max_spacing = 30.0f;
  int rays = 512;
  int light_samples = 0;  // direct light at the shading point, as for `gather` (0: per pixel)
  EnvironmentLighting environment = EnvironmentLighting::kGather;
  float prime_weight = 0.7f;
  int prime_stride = 32;
  std::string gradients = "both";
  bool gradient_limit = true;
  bool neighbour_clamp = true;
  SecondarySettings secondary;
};

IrradianceCacheSettings read_irradiance_cache_settings(Params& params);
Json irradiance_cache_settings_json(const IrradianceCacheSettings& settings);
CacheOptions cache_options(const IrradianceCacheSettings& settings);

class IrradianceCacheIntegrator final : public Integrator {
 public:
  explicit IrradianceCacheIntegrator(IrradianceCacheSettings settings);
  std::string name() const override { return "irradiance_cache"; }
  Json settings() const override {
    Json j = irradiance_cache_settings_json(settings_);
    if (settings_.light_samples == 0) j["light_samples_resolved"] = light_samples_;
    return j;
  }
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override;

  // After prepare(): the records, and the angle (radians) between neighbouring pixels' rays at
  // the image centre.
  const IrradianceCache* cache() const { return cache_.get(); }
  float pixel_angle() const { return pixel_angle_; }

  // prepare() in its phases, for a render that spreads each priming pass over processes
  // (phases.h). prepare() is: prepare_gi_solution; begin_priming; find_prime_points over every
  // row; prime_candidates; per pass: uncovered, make_records, add_pass_records (in pixel order);
  // set_prime_counters. `rows` [y0, y1) are window rows; point arrays hold (y1 - y0) x width
  // entries, row-major, and candidates index them.
  struct PrimePoint {
    Vec3f p, n, ng;
    float footprint = 0;
    uint32_t x = 0, y = 0;  // image pixel
  };
  void prepare_gi_solution(const Scene& scene, PrepareContext& context);
  void begin_priming(const Scene& scene);
  void find_prime_points(const Scene& scene, const ImageSampling& image, int y0, int y1, PrimePoint* points,
                         uint8_t* valid, const std::atomic<bool>* cancel, RayCounters* rays) const;
  // Per pass, the valid points of rows [y0, y1) that it considers, in pixel order.
  std::vector<std::vector<uint32_t>> prime_candidates(const ImageSampling& image, int y0, int y1,
                                                      const uint8_t* valid) const;
  // The candidates whose coverage by the records added so far is below prime_weight.
  std::vector<uint32_t> uncovered(const PrimePoint* points, const std::vector<uint32_t>& candidates) const;
  // The records of `fresh` (in its order), their gathers seeded by (seed, pixel); stops early
  // when cancelled (the result is then incomplete).
  std::vector<IrradianceRecord> make_records(const Scene& scene, const PrimePoint* points,
                                             const std::vector<uint32_t>& fresh, uint64_t seed, int pass,
                                             const std::atomic<bool>* cancel, RayCounters* rays) const;
  // Adds one pass's records (neighbour clamping in their order) and counts them.
  void add_pass_records(const std::vector<IrradianceRecord>& made);
  void set_prime_counters(size_t prime_points, uint64_t closest, uint64_t shadow);
  const IrradianceCacheSettings& config() const { return settings_; }

 private:
  struct LookupCounts {
    uint64_t lookups = 0, uncovered = 0, used = 0;
  };
  IrradianceRecord make_record(const Scene& scene, const PrimePoint& point, uint64_t seed, int pass,
                               RayCounters& rays) const;

  IrradianceCacheSettings settings_;
  int light_samples_ = kDefaultLightSamples;  // per camera sample, resolved by prepare_gi_solution
  HemisphereStrata strata_;
  std::unique_ptr<SecondaryRadiance> source_;
  std::unique_ptr<IrradianceCache> cache_;
  float pixel_angle_ = 0;
  // Priming statistics.
  std::vector<size_t> records_per_pass_;
  size_t prime_points_ = 0, clamped_min_ = 0, clamped_max_ = 0, gradient_limited_ = 0;
  uint64_t prime_closest_ = 0, prime_shadow_ = 0;
  mutable tbb::enumerable_thread_specific<LookupCounts> counts_;
};

// Integrator `irradiance_cache_records`: where the records went. The first-hit albedo, dimmed
// and shaded by the viewing angle, with each record's centre as a red dot (1.5 pixels wide) and the
// boundary of its reach as a thin yellow ring: a visible point x is on the ring of record i when
// | |x - P_i| - a R_i | < half the pixel footprint at x (a ring one pixel wide) and the record's
// normal would accept x's (so rings show where each record is usable). The pixel footprint at x
// is t * (angle between neighbouring pixels' rays) / max(|cos|, 0.25). Same parameters as
// `irradiance_cache`; its counters and records_sample too.
class IrradianceCacheRecordsIntegrator final : public Integrator {
 public:
  explicit IrradianceCacheRecordsIntegrator(IrradianceCacheSettings settings) : cache_(std::move(settings)) {}
  std::string name() const override { return "irradiance_cache_records"; }
  Json settings() const override { return cache_.settings(); }
  void prepare(const Scene& scene, PrepareContext& context) override { cache_.prepare(scene, context); }
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override { cache_.report(stats); }

 private:
  IrradianceCacheIntegrator cache_;
};

}  // namespace nearfar
