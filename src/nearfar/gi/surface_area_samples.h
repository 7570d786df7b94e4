// Points spread evenly over a scene's surfaces, so that a photon-map estimate can divide its
// photons' power by the area they could have landed on instead of by pi r^2.
//
// Why: a k-nearest-photon estimate E = sum P / (pi r^2) assumes that the whole disc of radius r
// around the query lies on the query's surface. Near an edge (a column's corner, a step, a wall
// meeting the floor) part of the disc holds no surface facing the query's way, or none at all,
// and the estimate is dark by that part: on Sponza's shaded arcades, whose features are as small
// as the estimates' radius at 200,000 photons, a 64-ray gather read 3.4% dark against the path
// reference, and -0.9% with 5x the photons (docs/integrators.md, "Photon estimates over the
// surface they cover"). The area the photons could have reached, the surface within r facing
// the query's way, is what they should be divided by.
//
// The points: each triangle gets its area's worth within one, counted by systematic sampling
// along the mesh's triangle order (so that runs of small neighbouring triangles get their area's
// worth too), placed in it by the R2 low-discrepancy sequence from a hashed start (Roberts 2018),
// so that a disc over a large triangle holds close to its area's worth. Each point keeps its
// triangle's geometric normal (unoriented: photons land on either side of a surface). Coarser
// levels at 1/8, 1/64 and 1/512 of the density serve large radii. Pure function of the scene
// and the density: the same points at any thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "nearfar/math/vec.h"

namespace nearfar {

class Scene;

// What compatible_area found: the area, and the points an open disc of that radius holds at
// the level it read (the count's relative noise is at most 1/sqrt of it).
struct CoveredArea {
  float area = 0;
  float open_disc_points = 0;
};

class SurfaceAreaSamples {
 public:
  // Points at `density` per unit area (the finest level) and at 1/8, 1/64, ... of it (coarser
  // levels, for large radii), fewer if all would exceed `max_points` (the density is lowered
  // to fit; density() says what was used).
  SurfaceAreaSamples(const Scene& scene, float density, size_t max_points);
  ~SurfaceAreaSamples();

  // The area (scene units^2) of the surfaces within sqrt(r2) of p whose normal lies within 60
  // degrees of n on either side (|dot(ng, n)| > 0.5, the photon estimate's own test): the points'
  // count over the density. `edge` > 0 softens the ball's edge (weights falling linearly from 1
  // at r (1 - edge) to 0 at r (1 + edge), normalised so that a plane through p gives pi r^2),
  // which takes most of the count's noise away: on a plane at 128 points per disc, a hard edge
  // leaves 1.7% (sd), edge 0.2 0.6% (surface_area_samples_test.cpp).
  // It reads the coarsest level whose open disc holds at least `min_points` points.
  CoveredArea compatible_area(Vec3f p, Vec3f n, float r2, float edge, float min_points) const;

  float density() const { return density_; }
  size_t point_count() const;  // all levels
  float total_area() const { return total_area_; }
  size_t memory_bytes() const;

  struct Point {
    Vec3f position;
    Vec3f normal;
  };

 private:
  static constexpr int kLevels = 4;
  struct Level;
  std::vector<std::unique_ptr<Level>> levels_;  // finest first
  float density_ = 0, total_area_ = 0;
};

}  // namespace nearfar
