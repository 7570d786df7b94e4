// The far field's irradiance from each record's directional map (far_radiance.h) instead of its
// order-2 SH (`far_irradiance = map`, issue 14).
//
// Why: the records' rays see radiance over their points' upper hemispheres only, so the SH
// projection fits the radiance times a step at the horizon. Order 2 turns the clamped cosine into
// sum_{l<=2} A_l (2l+1)/(4 pi) P_l(cos t): 6% too much weight at the zenith, 9% of the zenith's
// weight at the horizon (where it is 0), and it then rings below the horizon. A sunlit patch the
// far field sees therefore lights a receiver by how its direction falls against that kernel, and
// on a surface full of detail the shading normals tilt by tens of degrees from the records':
// slopes came out 5-15% too bright or too dark in patches the size of the bumps (the displaced
// floor, docs/integrators.md, "The far field's irradiance from the map"). Higher SH orders
// converge slowly on the cosine's kink (order 4 still puts 6% at the horizon).
//
// What this computes, for the map's R x R equal-area cells (math/equal_area.h; each of solid
// angle 4 pi / R^2) holding radiances L_c: E(n) = sum_c L_c integral over cell c of
// max(0, n . w) dw. A cell wholly above n's horizon contributes L_c n . m_c, m_c = integral of w
// over the cell (its first moment, exact), one wholly below nothing, and one the horizon crosses
// the midpoint rule on its 6 x 6 sub-cells, scaled so that all weights sum to pi. So the clamped
// cosine is exact but for that quadrature along the horizon, where it is near 0: each cell's
// weight is within 0.2% of its solid angle, and a constant map gives pi for every normal
// (far_irradiance_test.cpp). What is left is the map's own resolution: radiance is constant over
// a cell (~25 degrees at R = 8).
//
// Immutable and thread-safe once built (one per integrator, for its map resolution).
#pragma once

#include <cstdint>
#include <vector>

#include "nearfar/math/vec.h"

namespace nearfar {

class MapIrradiance {
 public:
  // Sub-cells per side of a cell the horizon crosses: 6, more for coarse maps (each at most
  // ~1/48 of the square's side). 4 moved the displaced floor's FLIP by +0.0004.
  static int subdivision(int resolution) { return resolution >= 8 ? 6 : (48 + resolution - 1) / resolution; }

  explicit MapIrradiance(int resolution);

  // The cells not wholly below n's horizon nor below the surface, each with its clamped-cosine
  // weight over the surface's side (the integral over the cell of max(0, n . w) [ng . w > 0]
  // dw; >= 0): n the shading normal, ng the geometric one on its side. Directions below the
  // geometric surface see nothing, as in the gather and the path tracer (final_gather.cpp);
  // with interpolated normals that tilt from the faces, the clamped cosine at n alone reached
  // below it (smooth-shaded Sponza: +1.7% against the path reference). The weights of the cells
  // a horizon crosses are scaled so that all sum to the exact pi (1 + n . ng) / 2. Cleared first.
  struct Weight {
    uint32_t cell;
    float weight;
  };
  void weights(Vec3f n, Vec3f ng, std::vector<Weight>* out) const;
  void weights(Vec3f n, std::vector<Weight>* out) const { weights(n, n, out); }
  // E(n) for the map `cells` (resolution^2 radiances, row by row in v as equal_area_cell numbers
  // them): the sum of weights(n) times the cells' radiances (per-thread scratch, no allocation
  // after the first call). With `cell_weights` (resolution^2 floats), each cell's weight is
  // written there too, 0 for the cells left out (the near pieces' budget, near_cell_budget.h).
  Rgb irradiance(const Rgb* cells, Vec3f n, Vec3f ng, float* cell_weights = nullptr) const;
  Rgb irradiance(const Rgb* cells, Vec3f n) const { return irradiance(cells, n, n); }
  // One cell's weight for n (0 when wholly below), without that scaling.
  float weight(uint32_t c, Vec3f n) const;

  int resolution() const { return resolution_; }

  // A cell: every direction of it lies within asin(sin_reach) of `axis` (its first moment
  // normalised; sin_reach > 1 for a cell reaching 90 degrees or more).
  struct Region {
    Vec3f moment;          // integral of w over the cell
    Vec3f axis;
    float sin_reach = 0;
  };

 private:
  int resolution_;
  int subdivision_;
  float sub_solid_angle_;
  std::vector<Region> cells_;
  // The weight of cell c when the horizon of n crosses it (before weights()' scaling); kMasked:
  // with the sub-cells below ng's horizon left out too.
  template <bool kMasked>
  float crossed_weight(uint32_t c, Vec3f n, Vec3f ng) const;
  // subdivision_^2 sub-cell centres per cell, cell by cell, as three arrays (x, y, z) padded
  // to a multiple of kLanes per cell, so that the crossed cells' sums vectorise.
  static constexpr int kLanes = 8;
  size_t sub_stride_ = 0;
  std::vector<float> sub_x_, sub_y_, sub_z_;
};

}  // namespace nearfar
