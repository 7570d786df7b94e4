// The source of radiance leaving a surface that a gather ray hit (method.md, section 2): a photon
// map look-up, or a continued path (secondary_sources.h has both). The final gathers of
// integrators/ read it; gi/ implements it.
#pragma once

#include <string>

#include "nearfar/accel/ray.h"
#include "nearfar/gi/prepare_context.h"
#include "nearfar/math/sampler.h"

namespace nearfar {

class Scene;
class Stats;
struct SurfaceHit;

// `wo` points back along the gather ray. Emission of the hit surface is included only when
// `include_emission` is set (a gather that already counts direct light with shadow rays must not
// count emitters twice). `hit.t` is the gather ray's length from its origin to the hit (gather
// rays have unit directions), or 0 when the point is not a gather ray's hit (Scene::surface_point,
// a debug view): the photon source continues hits nearer than its estimate's radius (Jensen's
// rule, secondary_sources.h) and reads the map at t = 0. Once prepared, outgoing() must be safe
// to call from many threads.
class SecondaryRadiance {
 public:
  virtual ~SecondaryRadiance() = default;
  virtual std::string name() const = 0;
  virtual void prepare(const Scene& scene, PrepareContext& context) {}
  virtual Rgb outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
                       RayCounters& rays, bool include_emission) const = 0;
  // Asks for the memory outgoing() will read at this ray hit (a hint; no effect on the value).
  virtual void prefetch(const RayHit& hit) const {}
  // Adds the source's own counters (photon counts, build times) once the image is done.
  virtual void report(Stats& stats) const {}
};

}  // namespace nearfar
