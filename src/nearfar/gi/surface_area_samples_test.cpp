// SurfaceAreaSamples against the areas of discs on a plane, at its edge and on two stacked planes.
#include "nearfar/gi/surface_area_samples.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::scene_from_json;

constexpr const char* kPlane = R"({
  "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
  "shapes": [{"type": "rectangle", "transform": {"scale": 4}, "material": {"albedo": 0.5}}],
  "lights": [{"type": "directional", "direction": [0, 0, -1], "irradiance": 1}]})";

TEST(SurfaceAreaSamples, DiscsOnAPlaneHoldTheirArea) {
  auto scene = scene_from_json(kPlane);  // an 8 x 8 square, two triangles
  const float r = 0.1f, disc = kPi * r * r;
  const SurfaceAreaSamples points(*scene, 128 / disc, 100000000);
  EXPECT_NEAR(points.total_area(), 64.0f, 1e-3f);
  // Systematic counts: the area's worth within one point, on each of the four levels (density
  // 1, 1/8, 1/64, 1/512).
  EXPECT_NEAR(double(points.point_count()), 64.0 * points.density() * (1 + 1 / 8.0 + 1 / 64.0 + 1 / 512.0), 4.0);
  for (float edge : {0.0f, 0.2f}) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (float x = -2.5f; x <= 2.5f; x += 0.0123f) {
      for (float y = -2.5f; y <= 2.5f; y += 0.0171f, ++n) {
        const double c = points.compatible_area({x, y, 0}, {0, 0, 1}, r * r, edge, 128).area / disc;
        sum += c;
        sum2 += c * c;
      }
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    std::printf("128 points per disc, edge %.1f: mean %.4f sd %.4f\n", edge, mean, sd);
    // Measured: sd 0.0168 with a hard edge, 0.0064 with edge 0.2 (1/sqrt(128) = 0.088 for
    // independent points).
    EXPECT_NEAR(mean, 1.0, 0.002);
    EXPECT_LT(sd, edge > 0 ? 0.01 : 0.03);
  }
  // Either side of the plane counts (photons land on both); a normal at 90 degrees does not.
  EXPECT_NEAR(points.compatible_area({0, 0, 0}, {0, 0, -1}, r * r, 0.2f, 128).area / disc, 1.0, 0.03);
  EXPECT_EQ(points.compatible_area({0, 0, 0}, {1, 0, 0}, r * r, 0.2f, 128).area, 0.0f);
  // On the plane's edge, half of the disc; at its corner, a quarter; beyond it, nothing.
  EXPECT_NEAR(points.compatible_area({0, 4, 0}, {0, 0, 1}, r * r, 0.2f, 128).area / disc, 0.5, 0.03);
  EXPECT_NEAR(points.compatible_area({4, 4, 0}, {0, 0, 1}, r * r, 0.2f, 128).area / disc, 0.25, 0.03);
  EXPECT_EQ(points.compatible_area({0, 5, 0}, {0, 0, 1}, r * r, 0.2f, 128).area, 0.0f);
}

// Two planes 1 mm apart both lie in the ball: their areas add (the photon estimate caps the
// area at pi r^2, photon_map.cpp). A density above the budget is lowered to fit it.
TEST(SurfaceAreaSamples, StackedPlanesAddAndTheBudgetHolds) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 4}, "material": {"albedo": 0.5}},
               {"type": "rectangle", "transform": {"scale": 4, "translate": [0, 0, -0.001]}, "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "irradiance": 1}]})");
  const float r = 0.1f, disc = kPi * r * r;
  const SurfaceAreaSamples points(*scene, 128 / disc, 100000000);
  EXPECT_NEAR(points.compatible_area({0.3f, 0.2f, 0}, {0, 0, 1}, r * r, 0.2f, 128).area / disc, 2.0, 0.05);
  const SurfaceAreaSamples budget(*scene, 128 / disc, 10000);
  EXPECT_LE(budget.point_count(), 10000u);
  EXPECT_NEAR(budget.density(), 10000 * 7 / 8.0 / 128.0, 1e-2);  // the finest level's share
}

// A unit sphere of 81,920 triangles, each far smaller than the points' spacing: most get no
// point, some one, and the count in a disc is as even as the mesh's triangle order is coherent.
TEST(SurfaceAreaSamples, FineMeshesAndAnyThreadCount) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "sphere", "subdivisions": 6, "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "irradiance": 1}]})");
  const float r = 0.1f, disc = kPi * r * r, density = 128 / disc;
  std::vector<float> one, many;
  auto query = [&](const SurfaceAreaSamples& points, std::vector<float>& out) {
    for (int i = 0; i < 2000; ++i) {
      // Points spread over the sphere (a Fibonacci lattice), the query normal outward.
      const float z = 1 - (2 * i + 1) / 2000.0f, phi = 2.39996323f * float(i), s = std::sqrt(1 - z * z);
      const Vec3f n{s * std::cos(phi), s * std::sin(phi), z};
      out.push_back(points.compatible_area(n, n, r * r, 0.2f, 128).area / disc);
    }
  };
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    const SurfaceAreaSamples points(*scene, density, 100000000);
    query(points, one);
  }
  const SurfaceAreaSamples points(*scene, density, 100000000);
  EXPECT_NEAR(points.total_area(), 4 * kPi, 0.01f * 4 * kPi);
  query(points, many);
  EXPECT_EQ(one, many);
  double sum = 0, sum2 = 0;
  for (float c : many) {
    sum += c;
    sum2 += double(c) * c;
  }
  const double mean = sum / double(many.size()), sd = std::sqrt(sum2 / double(many.size()) - mean * mean);
  std::printf("sphere of 81,920 triangles, 128 points per disc: mean %.4f sd %.4f\n", mean, sd);
  // A ball of radius r around a point of a unit sphere holds exactly pi r^2 of it (Archimedes).
  EXPECT_NEAR(mean, 1.0, 0.01);
  // Three times the radius reads the next level (1/8 the density, 144 points in the disc).
  const CoveredArea wide = points.compatible_area({0, 0, 1}, {0, 0, 1}, 9 * r * r, 0.2f, 128);
  EXPECT_NEAR(wide.open_disc_points, 144.0f, 0.5f);
  EXPECT_NEAR(wide.area / (9 * disc), 1.0, 0.06);
  EXPECT_LT(sd, 0.03);  // measured 0.0166; independent points would give 1/sqrt(128) = 0.088
}

}  // namespace
}  // namespace nearfar
