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

// A shading normal tilted from the surface's (interpolated normals): directions below the
// geometric surface see nothing, as the gather's rays do. A constant map then gives the clamped
// cosine over the surface's hemisphere, pi (1 + cos t) / 2 (the isotropic sky on a tilted
// plane), and the weights of a map against a fine quadrature of max(0, n . w) [ng . w > 0].
TEST(MapIrradiance, DirectionsBelowTheGeometricSurfaceWeighNothing) {
  constexpr int kResolution = 8;
  const MapIrradiance irradiance(kResolution);
  const std::vector<Rgb> constant(size_t(kResolution) * kResolution, Rgb(1.0f));
  Pcg32 rng(13);
  for (float degrees : {0.0f, 0.05f, 5.0f, 30.0f, 60.0f, 89.0f}) {
    for (int k = 0; k < 20; ++k) {
      const Vec3f ng = random_direction(rng);
      Vec3f side = cross(ng, random_direction(rng));
      side = side / length(side);
      const float t = degrees * kPi / 180.0f;
      const Vec3f n = normalize(std::cos(t) * ng + std::sin(t) * side);
      const double exact = 0.5 * kPi * (1.0 + std::cos(double(t)));
      if (k == 0) {  // the closed form the weights are scaled to, against a quadrature
        EXPECT_NEAR(sphere_integral(512, [&](Vec3f w) { return dot(ng, w) > 0 ? std::max(0.0f, dot(n, w)) : 0.0f; }),
                    exact, 2e-3 * kPi) << degrees;
      }
      EXPECT_NEAR(irradiance.irradiance(constant.data(), n, ng).x, exact, 1e-5 * kPi) << degrees;
      // The weights it writes out (the near pieces' cell budget) are the ones it summed: they
      // add up to the same irradiance, and none is negative.
      std::vector<float> weights(constant.size(), -1.0f);
      const float e = irradiance.irradiance(constant.data(), n, ng, weights.data()).x;
      double weight_sum = 0;
      for (float x : weights) {
        EXPECT_GE(x, 0.0f);
        weight_sum += x;
      }
      EXPECT_NEAR(weight_sum, e, 1e-5 * kPi) << degrees;
      // A map of one bright cell per row: the weighted sum against a fine quadrature of the
      // masked cosine over those cells (what the scaling of crossed cells leaves as error).
      std::vector<Rgb> stripes(constant.size(), Rgb(0.0f));
      for (int j = 0; j < kResolution; ++j) stripes[size_t(j) * kResolution + size_t((j * 3) % kResolution)] = Rgb(1.0f);
      const double fine = sphere_integral(384, [&](Vec3f w) {
        const Vec2f u = equal_area_sphere_to_square(w);
        const int i = std::min(kResolution - 1, int(u.x * kResolution)), j = std::min(kResolution - 1, int(u.y * kResolution));
        return stripes[size_t(j) * kResolution + size_t(i)].x * (dot(ng, w) > 0 ? std::max(0.0f, dot(n, w)) : 0.0f);
      });
      EXPECT_NEAR(irradiance.irradiance(stripes.data(), n, ng).x, fine, 0.01 * kPi) << degrees;
    }
  }
  // n = ng: the unmasked weights exactly.
  const Vec3f up(0, 0, 1);
  EXPECT_EQ(irradiance.irradiance(constant.data(), up, up).x, irradiance.irradiance(constant.data(), up).x);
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
