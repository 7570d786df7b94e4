// The map's irradiance against the clamped-cosine integral it stands for, and against the order-2
// SH's convolution on a compact source (why far_irradiance = map).
#include "nearfar/integrators/radiance_cache/far_irradiance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_radiance.h"
#include "nearfar/math/equal_area.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sh.h"

namespace nearfar {
namespace {

Vec3f random_direction(Pcg32& rng) {
  const float z = 2.0f * rng.next_float() - 1.0f;
  const float phi = 2.0f * kPi * rng.next_float();
  const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// Midpoint quadrature over the whole sphere on an m x m equal-area grid: sum f(w) dw.
template <typename F>
double sphere_integral(int m, F f) {
  double sum = 0;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) sum += f(equal_area_square_to_sphere({(i + 0.5f) / m, (j + 0.5f) / m}));
  return sum * 4.0 * kPi / (double(m) * m);
}

TEST(MapIrradiance, AConstantMapGivesPiForEveryNormal) {
  Pcg32 rng(7);
  for (int resolution : {1, 2, 4, 8, 16}) {
    const MapIrradiance irradiance(resolution);
    const std::vector<Rgb> cells(size_t(resolution) * resolution, Rgb(1.0f));
    for (int k = 0; k < 200; ++k) {
      const Vec3f n = random_direction(rng);
      EXPECT_NEAR(irradiance.irradiance(cells.data(), n).x, kPi, 1e-5 * kPi) << "resolution " << resolution;
    }
  }
}

TEST(MapIrradiance, CellWeightsMatchAFineQuadrature) {
  // Each cell's weight against 96 x 96 midpoint samples of max(0, n . w) over that cell, for
  // normals that put the horizon through some cells and leave others wholly on one side.
  constexpr int kResolution = 8, kFine = 96;
  const MapIrradiance irradiance(kResolution);
  const double cell_solid_angle = 4.0 * kPi / (kResolution * kResolution);
  Pcg32 rng(11);
  for (int k = 0; k < 12; ++k) {
    const Vec3f n = random_direction(rng);
    for (int j = 0; j < kResolution; ++j)
      for (int i = 0; i < kResolution; ++i) {
        double sum = 0;
        for (int b = 0; b < kFine; ++b)
          for (int a = 0; a < kFine; ++a) {
            const Vec3f w = equal_area_square_to_sphere(
                {(i + (a + 0.5f) / kFine) / kResolution, (j + (b + 0.5f) / kFine) / kResolution});
            sum += std::max(0.0f, dot(n, w));
          }
        const double expected = sum * cell_solid_angle / (double(kFine) * kFine);
        EXPECT_NEAR(irradiance.weight(uint32_t(j * kResolution + i), n), expected, 2e-3 * cell_solid_angle)
            << "cell " << i << "," << j;
      }
  }
}

TEST(MapIrradiance, ACompactSourceLightsTiltedNormalsByTheirCosine) {
  // A bright cap of 15 degrees (a sunlit patch seen from the floor) in a dark sphere, a map of
  // its cell means at the default resolution, and receivers tilted 0-85 degrees from it. The
  // exact irradiance is the cap's clamped-cosine integral; the order-2 SH of the same radiance
  // convolved with the cosine (Ramamoorthi-Hanrahan) is what far_irradiance = sh gives.
  constexpr int kResolution = 8, kFine = 64;
  const Vec3f source = normalize(Vec3f(0.3f, 0.2f, 0.9f));
  const float cap_cos = std::cos(15.0f * kPi / 180.0f);
  auto radiance = [&](Vec3f w) { return dot(w, source) >= cap_cos ? 1.0f : 0.0f; };
  std::vector<Rgb> cells(kResolution * kResolution, Rgb(0.0f));
  for (int j = 0; j < kResolution; ++j)
    for (int i = 0; i < kResolution; ++i) {
      double sum = 0;
      for (int b = 0; b < kFine; ++b)
        for (int a = 0; a < kFine; ++a)
          sum += radiance(equal_area_square_to_sphere(
              {(i + (a + 0.5f) / kFine) / kResolution, (j + (b + 0.5f) / kFine) / kResolution}));
      cells[size_t(j) * kResolution + size_t(i)] = Rgb(float(sum / (double(kFine) * kFine)));
    }
  ShRgb sh;
  for (int k = 0; k < kShCoefficients; ++k)
    sh.c[size_t(k)] = Rgb(float(sphere_integral(1024, [&](Vec3f w) { return radiance(w) * sh_basis(w)[size_t(k)]; })));
  const MapIrradiance irradiance(kResolution);
  const Vec3f side = normalize(cross(source, Vec3f(0, 0, 1)));
  const double peak = sphere_integral(1024, [&](Vec3f w) { return radiance(w) * std::max(0.0f, dot(w, source)); });
  double worst_map = 0, worst_sh = 0;
  for (int degrees = 0; degrees <= 85; degrees += 5) {
    const float t = float(degrees) * kPi / 180.0f;
    const Vec3f n = normalize(source * std::cos(t) + side * std::sin(t));
    const double exact = sphere_integral(1024, [&](Vec3f w) { return radiance(w) * std::max(0.0f, dot(w, n)); });
    const double map = irradiance.irradiance(cells.data(), n).x;
    const double order2 = sh.irradiance(n).x;
    worst_map = std::max(worst_map, std::abs(map - exact) / peak);
    worst_sh = std::max(worst_sh, std::abs(order2 - exact) / peak);
  }
  // Measured: the map within 2.1% of the peak irradiance at every tilt, the SH off by 5.6%
  // (the cap's own width blurs the kernel's error for a point, 9% at the horizon).
  EXPECT_LT(worst_map, 0.03);
  EXPECT_GT(worst_sh, 0.05);
  RecordProperty("worst_map", std::to_string(worst_map));
  RecordProperty("worst_sh", std::to_string(worst_sh));
  std::printf("compact source: worst map %.4f, worst order-2 SH %.4f (of the peak)\n", worst_map, worst_sh);
}

}  // namespace
}  // namespace nearfar
