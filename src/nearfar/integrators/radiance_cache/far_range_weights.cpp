#include "nearfar/integrators/radiance_cache/far_range_weights.h"

#include <algorithm>
#include <cmath>

namespace nearfar {
namespace {
float irradiance_luminance(const FarFieldRecord& r, Vec3f n) { return std::max(0.0f, luminance(r.radiance.irradiance(n))); }
}  // namespace

void apply_range_weights(CoveringRecords* covering, Vec3f n, float sigma) {
  if (!(sigma > 0) || covering->size() < 2) return;
  const auto nearest = std::max_element(covering->begin(), covering->end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
  const float e_ref = irradiance_luminance(*nearest->first, n);
  for (auto& [record, w] : *covering) {
    const float e = irradiance_luminance(*record, n);
    const float scale = sigma * 0.5f * (e + e_ref);
    if (!(scale > 0)) continue;  // both dark: they agree
    const float d = (e - e_ref) / scale;
    w *= std::exp(-0.5f * d * d);
  }
}

}  // namespace nearfar
