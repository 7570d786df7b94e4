// Integrator `path`: unbiased path tracing, the ground truth every other integrator is measured
// against.
//
// Parameters (defaults):
//   max_depth = 64   maximum number of bounces (scattering events) of a path
//   rr_depth  = 3    bounces before Russian roulette (survival = min(0.95, max throughput))
// Follows pbrt-v4's PathIntegrator (Pharr, Jakob, Humphreys 2023), restricted to diffuse BSDFs,
// with MIS (Veach 1997, power heuristic) between light and BSDF sampling.
#pragma once

#include "nearfar/gi/path_tracer.h"
#include "nearfar/integrators/integrator.h"

namespace nearfar {

class PathIntegrator final : public Integrator {
 public:
  explicit PathIntegrator(const PathSettings& settings) : settings_(settings) {}
  std::string name() const override { return "path"; }
  Json settings() const override { return path_settings_json(settings_); }
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
               FirstHit* first_hit) const override;

 private:
  PathSettings settings_;
};

}  // namespace nearfar
