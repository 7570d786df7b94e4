// Integrator `photon_view`: a debug view of the GI solution the gathers read: the photon map's
// outgoing radiance at the first hit (emission included). Same photon parameters as `gather`
// (secondary=photon only).
#pragma once

#include <memory>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/integrator.h"

namespace nearfar {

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

}  // namespace nearfar
