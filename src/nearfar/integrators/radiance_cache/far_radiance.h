// The far-field radiance at a shading point towards one direction: what the near field removes
// where its pieces hide the far field (method.md 3.5, directional combination).
//
// Order-2 SH (9 coefficients) blur the far field's value towards one direction, with ringing: a
// window or a sunlit patch is smeared over ~90 degrees. Where the near field covers much of the
// hemisphere (large alpha) that error is what the image shows; the SH's irradiance is off too
// where the shading normal tilts from the record's (far_irradiance.h). Each record therefore
// keeps a coarse directional map of the radiance its rays saw (`far_directions = map` and
// `far_irradiance = map`, the defaults): an equal-area octahedral grid over the sphere (math/equal_area.h,
// world space), each cell the mean of its rays; a cell no ray reached (below the record's
// horizon, or along it, where cosine-distributed rays are rare) takes the mean of all the
// record's rays. (The SH value at the cell's centre, blended in as a prior of one ray, biased the
// cells along the horizon by up to half their value, where the SH of a hemisphere's step reads
// half of it: 2.3% too little irradiance on a plane under a constant sky once the irradiance came
// from the map, far_irradiance.h; the SH there alone, 0.5% too little.) With far_map_blend = cells
// a record also keeps, per cell, how many of its rays saw the far field there, and the look-up
// blends each cell over the records that saw it (far_field_index.h): a shading point on a curved
// surface, tilted from its records, otherwise took their means below their horizons.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "nearfar/math/equal_area.h"
#include "nearfar/math/sh.h"

namespace nearfar {

// The cell of the unit direction w in a resolution x resolution equal-area map.
inline size_t equal_area_cell(Vec3f w, int resolution) {
  const Vec2f uv = equal_area_sphere_to_square(w);
  const int i = std::min(resolution - 1, int(uv.x * float(resolution)));
  const int j = std::min(resolution - 1, int(uv.y * float(resolution)));
  return size_t(j) * size_t(resolution) + size_t(i);
}

// Sums of one record's rays per map cell, turned into the map by finish().
class DirectionalMapBuilder {
 public:
  explicit DirectionalMapBuilder(int resolution)
      : n_(resolution), sum_(size_t(resolution) * resolution), count_(sum_.size(), 0), seen_(sum_.size(), 0) {}
  // `seen`: the ray saw the far field there itself (false for a ray whose near hit was filled).
  void add(Vec3f w, Rgb radiance, bool seen = true) {
    const size_t c = equal_area_cell(w, n_);
    sum_[c] += radiance;
    ++count_[c];
    seen_[c] += seen ? 1 : 0;
  }
  // What the record knows of each cell: the rays that saw the far field there.
  std::vector<float> coverage() const {
    std::vector<float> out(seen_.size());
    for (size_t c = 0; c < out.size(); ++c) out[c] = float(seen_[c]);
    return out;
  }
  // The map: each cell's mean radiance, or `empty` (the record's mean) where no ray reached it.
  std::vector<Rgb> finish(Rgb empty) const {
    std::vector<Rgb> map(sum_.size());
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i) {
        const size_t c = size_t(j) * n_ + i;
        map[c] = count_[c] > 0 ? sum_[c] / float(count_[c]) : empty;
      }
    return map;
  }

 private:
  int n_;
  std::vector<Rgb> sum_;
  std::vector<int> count_;
  std::vector<int> seen_;
};

// The far field at one shading point: its SH, and the interpolated directional map when the
// records carry one.
struct FarRadiance {
  const ShRgb* sh = nullptr;
  const Rgb* map = nullptr;  // resolution^2 cells, or null
  int resolution = 0;
  // With a map: each cell's clamped-cosine weight in the far irradiance at this shading point
  // (far_irradiance.h), what the near pieces may hide of the cell (near_cell_budget.h); or null.
  const float* budget = nullptr;

  // Radiance towards the unit direction w (may be negative for SH: callers clamp).
  Rgb towards(Vec3f w) const {
    if (!map) return sh->radiance(w);
    return map[equal_area_cell(w, resolution)];
  }
};

}  // namespace nearfar
