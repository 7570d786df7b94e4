// The far-field radiance at a shading point towards one direction: what the near field removes
// where its pieces hide the far field (method.md 3.5, directional combination).
//
// Order-2 SH (9 coefficients) make the far-field irradiance accurate, but their value towards
// one direction is a blur with ringing: a window or a sunlit patch is smeared over ~90 degrees.
// Where the near field covers much of the hemisphere (large alpha) that error is what the image
// shows. Each record may therefore also keep a coarse directional map of the radiance its rays
// saw (`far_directions = map`): an equal-area octahedral grid over the sphere (math/equal_area.h,
// world space), each cell the mean of its rays, blended with the SH value at the cell's centre
// as a prior of one ray (so that cells few rays reach stay close to the SH).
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
  explicit DirectionalMapBuilder(int resolution) : n_(resolution), sum_(size_t(resolution) * resolution), count_(sum_.size(), 0) {}
  void add(Vec3f w, Rgb radiance) {
    const size_t c = equal_area_cell(w, n_);
    sum_[c] += radiance;
    ++count_[c];
  }
  // The map: each cell's mean radiance with the SH value at its centre counted as one more ray.
  std::vector<Rgb> finish(const ShRgb& sh) const {
    std::vector<Rgb> map(sum_.size());
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i) {
        const size_t c = size_t(j) * n_ + i;
        const Vec3f centre = equal_area_square_to_sphere({(i + 0.5f) / n_, (j + 0.5f) / n_});
        map[c] = (sum_[c] + max(Rgb(0.0f), sh.radiance(centre))) / float(count_[c] + 1);
      }
    return map;
  }

 private:
  int n_;
  std::vector<Rgb> sum_;
  std::vector<int> count_;
};

// The far field at one shading point: its SH, and the interpolated directional map when the
// records carry one.
struct FarRadiance {
  const ShRgb* sh = nullptr;
  const Rgb* map = nullptr;  // resolution^2 cells, or null
  int resolution = 0;

  // Radiance towards the unit direction w (may be negative for SH: callers clamp).
  Rgb towards(Vec3f w) const {
    if (!map) return sh->radiance(w);
    return map[equal_area_cell(w, resolution)];
  }
};

}  // namespace nearfar
