#include "nearfar/integrators/radiance_cache/far_range_weights.h"

#include <algorithm>
#include <cmath>

namespace nearfar {
namespace {
float irradiance_luminance(const FarFieldRecord& r, Vec3f n) { return std::max(0.0f, luminance(r.radiance.irradiance(n))); }
}  // namespace

void apply_range_weights(CoveringRecords* covering, Vec3f n, float sigma) {
  if (!(sigma > 0) || covering->size() < 2) return;
  float w_max = 0;
  for (const auto& c : *covering) w_max = std::max(w_max, c.second);
  if (!(w_max > 0)) return;
  // Each record's irradiance, read once (per-thread scratch), and the reference: their mean
  // weighted by (w / w_max)^kReferenceSharpness.
  thread_local std::vector<float> e;
  e.resize(covering->size());
  double sum = 0, sum_weights = 0, error_sum = 0;
  for (size_t i = 0; i < covering->size(); ++i) {
    const FarFieldRecord& r = *(*covering)[i].first;
    e[i] = irradiance_luminance(r, n);
    const double q = std::pow(double((*covering)[i].second / w_max), double(kReferenceSharpness));
    sum += q * e[i];
    error_sum += q * double(r.relative_error) * r.relative_error;
    sum_weights += q;
  }
  const float e_ref = float(sum / sum_weights);  // sum_weights >= 1: the largest weight's q is 1
  const float ref_error2 = float(error_sum / sum_weights);
  for (size_t i = 0; i < covering->size(); ++i) {
    const float re = (*covering)[i].first->relative_error;
    const float width = std::sqrt(sigma * sigma + kNoiseWidth * kNoiseWidth * (re * re + ref_error2));
    const float scale = width * 0.5f * (e[i] + e_ref);
    if (!(scale > 0)) continue;  // both dark: they agree
    const float d = (e[i] - e_ref) / scale;
    (*covering)[i].second *= std::exp(-0.5f * d * d);
  }
}

}  // namespace nearfar
