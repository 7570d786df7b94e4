#include "nearfar/integrators/radiance_cache/far_gradient.h"

#include "nearfar/math/ridge_least_squares.h"

namespace nearfar {

ShRgb extrapolate(const ShRgb& base, const ShGradient& gradient, Vec3f offset) {
  ShRgb out = base;
  for (int k = 0; k < kShCoefficients; ++k)
    out.c[k] += gradient.d[0].c[k] * offset.x + gradient.d[1].c[k] * offset.y + gradient.d[2].c[k] * offset.z;
  return out;
}

ShGradient ShGradientFit::solve(const ShRgb& base, float cluster_radius) const {
  ShGradient g;
  if (!(cluster_radius > 0) || samples_.size() < 2) return g;
  constexpr int kUnknowns = 3 * kShCoefficients;  // index 3 k + a
  RidgeLeastSquares<kUnknowns> fit;
  const float inv_r = 1.0f / cluster_radius;
  std::array<float, kUnknowns> row;
  for (const Sample& s : samples_) {
    const ShBasis y = sh_basis(s.w);
    const Vec3f u = s.offset * inv_r;
    for (int k = 0; k < kShCoefficients; ++k) {
      row[size_t(3 * k + 0)] = y[k] * u.x;
      row[size_t(3 * k + 1)] = y[k] * u.y;
      row[size_t(3 * k + 2)] = y[k] * u.z;
    }
    fit.add(row, s.radiance - base.radiance(s.w));
  }
  const std::array<Rgb, kUnknowns> x = fit.solve(kGradientRidge);
  for (int k = 0; k < kShCoefficients; ++k)
    for (int a = 0; a < 3; ++a) g.d[size_t(a)].c[size_t(k)] = x[size_t(3 * k + a)] * inv_r;
  return g;
}

}  // namespace nearfar
