#include "nearfar/integrators/photon_view.h"

#include "nearfar/integrators/first_hit_shading.h"
#include "nearfar/util/stats.h"

namespace nearfar {

PhotonViewIntegrator::PhotonViewIntegrator(SecondarySettings settings)
    : settings_(std::move(settings)),
      source_(std::make_unique<PhotonSecondary>(settings_.photon, settings_.direct != "photon")) {}

Json PhotonViewIntegrator::settings() const { return secondary_settings_json(settings_); }

void PhotonViewIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  ScopedTimer timer(context.stats, "gi_solution");
  source_->prepare(scene, context);
}

Rgb PhotonViewIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                   FirstHit* first_hit) const {
  SurfaceHit hit;
  Rgb background;
  if (!first_diffuse_hit(ray, scene, rays, &hit, &background, first_hit)) return background;
  hit.t = 0;  // not a gather ray's hit: the map's own estimate, without Jensen's continuation
  return source_->outgoing(hit, -normalize(ray.direction), scene, sampler, rays, /*include_emission=*/true);
}

void PhotonViewIntegrator::report(Stats& stats) const { source_->report(stats); }

}  // namespace nearfar
