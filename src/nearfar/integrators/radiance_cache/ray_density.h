// The density of a far-field record's ray directions (issue 14: no dark curved surfaces).
//
// A record's rays leave from shading points chosen uniformly among the cluster's m points, each
// about its own normal n_i (cosine-weighted or uniform over its hemisphere). So a direction w is
// drawn with the mixture density
//
//   p(w) = (1/m) sum_i p_i(w),   p_i(w) = max(0, n_i . w) / pi  (cosine) or [n_i . w > 0] / (2 pi),
//
// and the projection c_k = (1/n) sum_j L_j Y_k(w_j) / p(w_j) estimates the SH of the radiance
// over the union of the points' hemispheres. Dividing by the origin's own p_i instead (as
// before) estimates the radiance times the fraction of points that see w: on a curved cluster
// every direction near some point's horizon is dimmed, and each point, whose own hemisphere
// reaches beyond its neighbours', is darkened (a 50-degree cap under a constant sky: 11% at its
// top to 25% at its rim, ray_density_test.cpp; the bunny in the default scene: -1.4% at
// alpha_fraction 0.03). For a flat cluster both are the same.
//
// Evaluation is cheap where w lies above every point's horizon (inside the cluster's normal cone,
// shrunk by its spread): there the cosine mixture is linear, mean(n_i) . w / pi. Elsewhere the
// sum runs over up to kMaxNormals of the points' normals, evenly spaced in the cluster.
#pragma once

#include <cstdint>
#include <vector>

#include "nearfar/integrators/radiance_cache/record_placement.h"

namespace nearfar {

class RecordRayDensity {
 public:
  static constexpr size_t kMaxNormals = 256;

  RecordRayDensity(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids, const Cluster& cluster,
                   bool cosine);
  // p(w) for a unit direction w; > 0 wherever some point's hemisphere contains w.
  float pdf(Vec3f w) const;

 private:
  bool cosine_;
  Vec3f axis_;             // the cluster's mean normal (unit)
  float above_all_ = 0;    // w . axis > this: w lies above every point's horizon
  Vec3f mean_normal_;      // (1/m) sum n_i
  std::vector<Vec3f> normals_;
};

}  // namespace nearfar
