// Integrator `radiance_cache`: the irradiance decomposition final gather of Arikan, Forsyth and
// O'Brien ("Fast and Detailed Approximate Global Illumination by Irradiance Decomposition",
// SIGGRAPH 2005; Pixie's CRadianceCache), as specified in method.md section 3.
//
//   L = Le + direct (exact, NEE) + rho/pi * E_indirect,
//   E_indirect = far field (SH records, interpolated)  combined with  near field (form factors).
//
// Build pass (prepare): collect one shading point per pixel, cluster them into far-field records
// and trace their rays (parallel, deterministic), build the near-field piece mesh. The image pass
// only reads. Parameters: settings.h. The steps, one file each: record_placement (shading points,
// clustering), far_field (record rays and SH fit), far_field_index (look-up), near_field (pieces,
// query, form factors) with near_visibility (coverage buffer), combine (far + near), debug_views.
#pragma once

#include <memory>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/radiance_cache/far_field.h"
#include "nearfar/integrators/radiance_cache/far_field_index.h"
#include "nearfar/integrators/radiance_cache/far_irradiance.h"
#include "nearfar/integrators/radiance_cache/near_field.h"
#include "nearfar/integrators/radiance_cache/settings.h"

namespace nearfar {

class RadianceCacheIntegrator final : public Integrator {
 public:
  explicit RadianceCacheIntegrator(RadianceCacheSettings settings);
  ~RadianceCacheIntegrator() override;
  std::string name() const override { return "radiance_cache"; }
  Json settings() const override;
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;
  void report(Stats& stats) const override;

  // prepare() in its phases, for a render that builds the far field elsewhere (phases.h): the
  // resolved alpha and the GI solution; the records (with the counters of their build and the
  // shading points they came from); then the near-field piece mesh, which reads the GI solution.
  void prepare_gi_solution(const Scene& scene, PrepareContext& context);
  void set_far_field(std::vector<FarFieldRecord> records, const FarFieldStats& far_stats, size_t shading_points,
                     double pixel_footprint, float pixel_angle);
  void prepare_near_field(const Scene& scene, PrepareContext& context);
  const RadianceCacheSettings& config() const { return settings_; }
  const SecondaryRadiance& source() const { return *source_; }
  float alpha() const { return alpha_; }
  const std::vector<FarFieldRecord>& records() const { return records_; }

 private:
  RadianceCacheSettings settings_;
  std::unique_ptr<SecondaryRadiance> source_;
  std::vector<FarFieldRecord> records_;
  std::unique_ptr<FarFieldIndex> index_;
  std::unique_ptr<MapIrradiance> map_irradiance_;  // far_irradiance = map
  std::unique_ptr<NearField> near_;
  float alpha_ = 0;
  FarFieldStats far_stats_;
  size_t shading_points_ = 0;
  double pixel_footprint_ = 0;  // world-space size of a pixel at the median shading depth
  float pixel_angle_ = 0;       // radians between neighbouring pixel centres (image centre)
  float pixel_extent_ = 1;      // the pixel filter's support in pixels (pixel_reuse.h)
  int light_samples_ = kDefaultLightSamples;  // per camera sample, resolved by prepare_gi_solution
  Rgb indirect_irradiance(const SurfaceHit& hit, Vec3f n, RayCounters& rays) const;
  mutable std::atomic<uint64_t> reused_{0};
  mutable std::atomic<uint64_t> lookups_{0}, fallbacks_{0}, near_triangles_{0}, near_max_{0}, near_contributing_{0},
      near_contributing_max_{0};
  // Sums over look-ups of sum F v (what the near pieces cover) and of sum F (what assumed
  // visibility would count), in millionths (atomic integers keep the sums order-free).
  mutable std::atomic<uint64_t> near_sum_f_micro_{0}, near_unoccluded_f_micro_{0};
  mutable std::atomic<uint64_t> near_nodes_{0};  // hierarchy nodes drawn as disks
};

}  // namespace nearfar
