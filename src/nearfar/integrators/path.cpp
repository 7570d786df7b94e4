#include "nearfar/integrators/path.h"

namespace nearfar {

Rgb PathIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                             FirstHit* first_hit) const {
  return trace_path(scene, ray, sampler, rays, settings_, 0, 0.0f, Vec3f(0.0f), first_hit);
}

}  // namespace nearfar
