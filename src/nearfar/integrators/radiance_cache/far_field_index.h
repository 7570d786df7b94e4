// The far field's look-up (method.md 3.3): a spatial index over the records' influence spheres
// and the Gaussian-weighted interpolation of their SH, by default made locally linear
// (far_interpolation.h).
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_field.h"
#include "nearfar/integrators/radiance_cache/settings.h"

namespace nearfar {

// Spatial index over record influence spheres: a hash grid (cell size near the median radius)
// plus a list of records too large to insert cell by cell. Immutable and thread-safe.
class FarFieldIndex {
 public:
  // cell_prior (> 0): rays; read only when the records carry coverage. normal_power: a record's
  // Gaussian narrows to R cos^normal_power for a shading normal at that cosine to its own
  // (record_normal_power, settings.h). range_sigma > 0: the covering records' weights pass
  // through the range kernel (far_range_weights.h) before the linear correction; 0: not.
  FarFieldIndex(const std::vector<FarFieldRecord>& records, FarInterpolation interpolation, float cell_prior = 1,
                float normal_power = 1, float range_sigma = 0);
  // The far-field radiance at x for normal n (method.md 3.3): the records' SH coefficients
  // interpolated with their Gaussian weights (kLinear: corrected to a local linear fit in x's
  // tangent plane, far_interpolation.h; with range_sigma, first cut by the range kernel,
  // far_range_weights.h); each is evaluated later with the shading point's own
  // normal, so no rotational gradient is needed. Falls back to the nearest record when no
  // influence sphere covers x (*fallback set true).
  // With `directions`, the records' directional maps are interpolated the same way into it (left
  // empty when the records have none). Records with coverage (far_map_blend = cells) are blended
  // cell by cell: record i's cell c weighs w_i (rays_ic + cell_prior), rays_ic the rays that saw
  // the far field there, so that a direction below one record's horizon, or one where its rays
  // hit near geometry and were filled, comes from the neighbours that saw it; a cell no covering
  // record saw takes their plain blend (the fills: each record's mean).
  ShRgb radiance(Vec3f x, Vec3f n, bool* fallback, std::vector<Rgb>* directions = nullptr) const;

 private:
  struct Cell { int64_t x, y, z; };
  uint64_t key(int64_t x, int64_t y, int64_t z) const;
  template <typename Visit>
  void for_each_covering(Vec3f x, Vec3f n, Visit&& visit) const;
  size_t nearest(Vec3f x) const;

  const std::vector<FarFieldRecord>& records_;
  FarInterpolation interpolation_;
  float normal_power_ = 1;
  float range_sigma_ = 0;
  std::vector<float> cell_blend_;  // coverage: (k L, k) per record and map cell, k = coverage + prior
  float cell_ = 1;
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid_;
  std::vector<uint32_t> large_;
};

}  // namespace nearfar
