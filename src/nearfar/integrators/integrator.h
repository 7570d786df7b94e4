// The integrator interface.
//
// An Integrator answers "what radiance arrives along this camera ray" for one sample; the image
// loop (render/render_loop.h) owns pixels, tiles, threads and cancellation. Integrators with a
// build pass (photon maps, caches) do it in prepare(), which runs once before the image loop and
// may use every thread (gi/prepare_context.h). Once prepared, radiance() must be safe to call
// from many threads. The final gathers read a gi/secondary_radiance.h source at their gather hits.
#pragma once

#include <string>

#include "nearfar/accel/ray.h"
#include "nearfar/gi/first_hit.h"
#include "nearfar/gi/prepare_context.h"
#include "nearfar/math/sampler.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Scene;
class Stats;

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // Every parameter with its current value (defaults included), for printing and reports.
  virtual Json settings() const = 0;
  virtual void prepare(const Scene& scene, PrepareContext& context) {}
  // Radiance along `ray` (unit direction) for one sample; fills `first_hit` when non-null.
  virtual Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                       FirstHit* first_hit) const = 0;
  // Adds the integrator's own counters once the image is done.
  virtual void report(Stats& stats) const {}
};

}  // namespace nearfar
