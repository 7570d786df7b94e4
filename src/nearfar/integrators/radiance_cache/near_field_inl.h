// The near-field evaluation (templated on the far-field radiance callback).
#pragma once

#include "nearfar/math/form_factor.h"

namespace nearfar {

template <typename FarRadiance>
NearFieldContribution NearField::evaluate(Vec3f x, Vec3f n, const FarRadiance* far, Rgb* hidden,
                                          std::vector<uint32_t>& scratch, RayCounters& rays) const {
  NearFieldContribution out;
  if (hidden) *hidden = Rgb(0.0f);
  const CullContext cull{this, x, n, 1e-4f * alpha_};
  out.triangles = int(query_->triangles_within(x, alpha_, &scratch, &NearField::passes_culls, &cull));
  for (uint32_t t : scratch) {
    const Vec3f a = positions_[3 * t], b = positions_[3 * t + 1], c = positions_[3 * t + 2];
    const ClippedPolygon poly = clip_to_tangent_plane(a, b, c, x, n);
    const float f = polygon_form_factor(x, n, poly.v.data(), poly.count);
    if (!(f > 0)) continue;
    ++out.contributing;
    out.sum_f += f;
    out.irradiance += piece_radiance(t, rays) * (kPi * f);
    if (far && hidden) {
      Vec3f centroid(0.0f);
      for (int i = 0; i < poly.count; ++i) centroid += poly.v[i];
      const Vec3f w = normalize(centroid / float(poly.count) - x);
      *hidden += max(Rgb(0.0f), (*far)(w)) * (kPi * f);
    }
  }
  return out;
}

}  // namespace nearfar
