// The far field's translational gradients (far_gradient.h): the fit on synthetic samples of a
// known linear field, and a record's gradient against finite differences of records.
#include "nearfar/integrators/radiance_cache/far_gradient.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/radiance_cache/far_field.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

// Radiance samples of an exactly linear SH field L(w, P + d) = sum_k (c_k + g_k . d) Y_k(w)
// over a cluster of radius 0.2 in the y = 0 plane: the fit returns g's x and z parts and shrinks
// the y part, which the flat cluster does not see, to zero.
TEST(FarGradient, RecoversALinearFieldAndIgnoresUnseenDirections) {
  ShRgb base;
  ShGradient truth;
  Pcg32 rng(7);
  auto uniform = [&] { return rng.next_float(); };
  for (int k = 0; k < kShCoefficients; ++k) {
    base.c[k] = Rgb(uniform() - 0.5f, uniform(), 0.3f);
    truth.d[0].c[k] = Rgb(uniform() - 0.5f, 0.1f, 0.0f);
    truth.d[2].c[k] = Rgb(0.2f, uniform() - 0.5f, -0.4f);
  }
  ShGradientFit fit;
  for (int j = 0; j < 4000; ++j) {
    const Vec3f d(0.4f * (uniform() - 0.5f), 0.0f, 0.4f * (uniform() - 0.5f));
    const Vec3f w = sample_uniform_hemisphere({uniform(), uniform()});
    const Vec3f up(w.x, w.z, w.y);  // about +y
    fit.add(up, d, extrapolate(base, truth, d).radiance(up));
  }
  const ShGradient g = fit.solve(base, 0.2f);
  for (int k = 0; k < kShCoefficients; ++k) {
    for (int c = 0; c < 3; ++c) {
      // Exact data: only the ridge (1e-3 of the mean diagonal) shrinks the answer, by ~1%.
      EXPECT_NEAR(g.d[0].c[k][c], truth.d[0].c[k][c], 0.05f * 0.5f + 0.02f * std::abs(truth.d[0].c[k][c]));
      EXPECT_NEAR(g.d[2].c[k][c], truth.d[2].c[k][c], 0.05f * 0.5f + 0.02f * std::abs(truth.d[2].c[k][c]));
      EXPECT_NEAR(g.d[1].c[k][c], 0.0f, 1e-6f);
    }
  }
  // A single point (radius 0) has no gradient.
  const ShGradient none = fit.solve(base, 0.0f);
  for (int k = 0; k < kShCoefficients; ++k) EXPECT_EQ(none.d[0].c[k].x, 0.0f);
}

// A floor under a constant sky with a tall wall at x = 1: the floor's irradiance falls towards
// the wall, which hides sky (0.7) behind its own darker radiance. A record over a patch at
// distance ~0.5 from the wall must predict the change of irradiance along x that records of the
// patch moved by +-h measure (central finite difference), and none along the wall (z).
constexpr const char* kFloorAndWall = R"({
  "camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [16, 16]},
  "shapes": [
    {"type": "rectangle", "transform": [{"scale": 20}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}},
    {"type": "rectangle", "transform": [{"scale": [20, 2, 1]}, {"rotate": [-90, 0, 1, 0]}, {"translate": [1, 0, 0]}],
     "material": {"albedo": 0.3}}],
  "environment": {"radiance": 0.7}})";

std::vector<ShadingPoint> patch(float x0) {
  std::vector<ShadingPoint> points;
  const Vec3f up(0, 1, 0);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) points.push_back({Vec3f(x0 + 0.05f * (i - 2), 0, 0.05f * (j - 2)), up, up});
  return points;
}

TEST(FarGradient, MatchesFiniteDifferencesOfRecords) {
  auto scene = testing::scene_from_json(kFloorAndWall);
  SecondarySettings secondary;
  secondary.source = "path";
  auto source = make_secondary(secondary);
  RadianceCacheSettings settings;
  settings.rays_per_record = 1 << 16;
  settings.far_gradients = true;
  const float alpha = 1.0f;  // one cluster, one record per patch
  // The wall lies within alpha of the patches: keep its hits (far_fill would replace the nearest
  // of them by the record's mean, and with them the slope under test).
  settings.far_fill = 0;
  auto record_at = [&](float x0) {
    const auto records = build_far_field(*scene, *source, patch(x0), settings, alpha, 3, nullptr, nullptr);
    EXPECT_EQ(records.size(), 1u);
    return records.front();
  };
  const Vec3f up(0, 1, 0);
  const float h = 0.15f;
  const FarFieldRecord centre = record_at(0.5f);
  const float e_plus = record_at(0.5f + h).radiance.irradiance(up).y;
  const float e_minus = record_at(0.5f - h).radiance.irradiance(up).y;
  const float finite_difference = (e_plus - e_minus) / (2 * h);
  auto predicted = [&](int axis) {
    ShRgb d = centre.gradient.d[size_t(axis)];
    return d.irradiance(up).y;
  };
  // Nearer the wall is darker; the slope is ~0.35 per unit here. The records' own noise (65k
  // rays, ~0.2% of E each) makes the finite difference good to ~3%; the fit's noise and the
  // field's curvature over the patch take the budget to 15%.
  ASSERT_LT(finite_difference, -0.1f);
  EXPECT_NEAR(predicted(0), finite_difference, 0.15f * std::abs(finite_difference));
  EXPECT_NEAR(predicted(2), 0.0f, 0.1f * std::abs(finite_difference));
}

}  // namespace
}  // namespace nearfar
