// What the near pieces may hide of the far field, cell by cell of the far field's map
// (`near_cell_budget`, issue 14).
//
// With assumed visibility (Pixie) every near piece counts its whole form factor, also behind a
// nearer one: at a moulding, a capital or a picture frame the pieces stacked in one direction
// sum to more than the solid angle there, and the directional combination then removes more far
// field in that direction than the far field put there. Sponza's capitals came out with dark
// speckles: a receiver with sum F = 0.17 removing 0.031 of a far-field irradiance of 0.026, all of
// its pieces in one bright cell (docs/integrators.md, "What a cell of the map can hide").
//
// The far field's irradiance at the shading point is sum_c L_c W_c over the map's cells
// (far_irradiance.h: W_c the cell's clamped-cosine weight there). So the near pieces, read at the
// same resolution, can hide at most L_c W_c of cell c: their pi F summed per cell (h_c, by each
// piece's direction, or its parts' for a split piece) is clamped to W_c. The near light a cell
// gets is scaled by the same min(1, W_c / h_c): stacked pieces share the cell's solid angle, in
// proportion to their form factors, rather than all of them filling it. A coverage buffer at the
// map's resolution, without an order: where pieces do not overlap the sums stay below W_c and
// nothing changes.
//
// One per query, on one thread; reset() before each.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_radiance.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class NearCellBudget {
 public:
  // budget: the far irradiance's weight W_c of each of the resolution^2 cells at this receiver
  // (0 below its horizon).
  void reset(const float* budget, int resolution) {
    for (uint32_t c : touched_) {
      pi_f_[c] = 0;
      light_[c] = Rgb(0.0f);
    }
    touched_.clear();
    budget_ = budget;
    resolution_ = resolution;
    const size_t cells = size_t(resolution) * size_t(resolution);
    if (pi_f_.size() < cells) {
      pi_f_.resize(cells, 0.0f);
      light_.resize(cells, Rgb(0.0f));
    }
  }
  // A piece (or a part of one) towards the unit direction w: pi F and its near light pi L F.
  void add(Vec3f w, float pi_f, Rgb light) {
    if (!(pi_f > 0)) return;
    const uint32_t c = uint32_t(equal_area_cell(w, resolution_));
    if (pi_f_[c] == 0) touched_.push_back(c);
    pi_f_[c] += pi_f;
    light_[c] += light;
  }
  // The clamped sums: the far field hidden (sum_c L_c min(h_c, W_c), with L_c from `far`, >= 0),
  // the near light, and sum F, each cell's scaled by min(1, W_c / h_c). In the order the cells
  // were first touched, so that the sums are deterministic.
  struct Sums {
    Rgb hidden{0.0f};
    Rgb light{0.0f};
    float sum_f = 0;
  };
  Sums finish(const FarRadiance& far) const {
    Sums out;
    for (uint32_t c : touched_) {
      const float h = pi_f_[c];
      if (!(h > 0)) continue;
      const float scale = std::min(1.0f, budget_[c] / h);
      out.hidden += max(Rgb(0.0f), far.map[c]) * (h * scale);
      out.light += light_[c] * scale;
      out.sum_f += h * scale * kInvPi;
    }
    return out;
  }

 private:
  const float* budget_ = nullptr;
  int resolution_ = 0;
  std::vector<float> pi_f_;
  std::vector<Rgb> light_;
  std::vector<uint32_t> touched_;
};

}  // namespace nearfar
