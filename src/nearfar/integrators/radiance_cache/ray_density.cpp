#include "nearfar/integrators/radiance_cache/ray_density.h"

#include <algorithm>
#include <cmath>

namespace nearfar {

RecordRayDensity::RecordRayDensity(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids,
                                   const Cluster& cluster, bool cosine)
    : cosine_(cosine), axis_(cluster.normal) {
  // Every n_i is within acos(min_cos) of the axis, so n_i . w > 0 for all i when the angle of w
  // to the axis is below 90 degrees minus that: w . axis > sin(spread). A little margin keeps
  // rounding on the safe side.
  const float min_cos = std::clamp(cluster.min_cos, -1.0f, 1.0f);
  above_all_ = std::sqrt(std::max(0.0f, 1.0f - min_cos * min_cos)) + 1e-6f;
  if (min_cos <= 0) above_all_ = 2.0f;  // a spread of 90 degrees or more: no such cone
  Vec3f sum(0.0f);
  for (uint32_t i : ids) sum += points[i].n;
  mean_normal_ = sum / float(ids.size());
  const size_t count = std::min(ids.size(), kMaxNormals);
  normals_.reserve(count);
  for (size_t k = 0; k < count; ++k) normals_.push_back(points[ids[k * ids.size() / count]].n);
}

float RecordRayDensity::pdf(Vec3f w) const {
  if (dot(w, axis_) > above_all_) return cosine_ ? dot(mean_normal_, w) * kInvPi : 0.5f * kInvPi;
  float sum = 0;
  for (const Vec3f& n : normals_) {
    const float c = dot(n, w);
    if (c > 0) sum += cosine_ ? c : 1.0f;
  }
  return sum / float(normals_.size()) * (cosine_ ? kInvPi : 0.5f * kInvPi);
}

}  // namespace nearfar
