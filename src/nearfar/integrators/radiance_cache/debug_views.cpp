#include "nearfar/integrators/radiance_cache/debug_views.h"

#include <cmath>

namespace nearfar {

Rgb view_irradiance(RadianceCacheView view, Rgb e_far, const NearFieldContribution& near) {
  if (view == RadianceCacheView::kFar) return e_far;
  if (view == RadianceCacheView::kNear) return near.irradiance;
  return Rgb(near.sum_f);
}

Rgb view_radiance(RadianceCacheView view, Rgb albedo, Rgb e) {
  return view == RadianceCacheView::kSumF ? e : albedo * kInvPi * e;
}

Rgb records_view(const std::vector<FarFieldRecord>& records, Vec3f p, Vec3f n, Rgb albedo, double pixel_footprint) {
  Rgb L = albedo * 0.25f;
  const float dot_size = float(0.75 * pixel_footprint + 1e-6);
  for (const auto& r : records) {
    const float d = length(p - r.position);
    if (d < dot_size) return Rgb(1.0f, 0.2f, 0.1f);
    if (std::fabs(d - r.radius) < 0.35f * float(pixel_footprint) && dot(n, r.normal) > 0.5f) L = Rgb(0.1f, 0.6f, 1.0f);
  }
  return L;
}

}  // namespace nearfar
