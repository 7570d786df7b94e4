// A near piece's parts and what it adds: the parts of a split piece cover its form factor, and
// over a uniform far field a piece hides pi F L whether it is split or not.
#include "nearfar/integrators/radiance_cache/near_piece_sum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace nearfar {
namespace {

const Vec3f kX(0, 0, 0), kN(0, 0, 1);

// A square panel of half-width h at height z over the receiver, as the near field clips it.
ClippedPolygon panel(float h, float z, float dx = 0) {
  ClippedPolygon p;
  p.v = {Vec3f(dx - h, -h, z), Vec3f(dx + h, -h, z), Vec3f(dx + h, h, z), Vec3f(dx - h, h, z)};
  p.count = 4;
  return p;
}

TEST(NearPieceSum, PartsOfASplitPieceCoverItsFormFactor) {
  // Overhead, off to one side, and at a grazing angle; large enough to split at 0.02.
  for (const ClippedPolygon& poly : {panel(1.0f, 0.1f), panel(0.5f, 0.3f, 0.8f), panel(1.5f, 0.2f, 1.6f)}) {
    const float f = polygon_form_factor(kX, kN, poly.v.data(), poly.count);
    ASSERT_GT(f, 0.02f);
    PieceParts parts;
    ASSERT_TRUE(hidden_parts(kX, kN, &poly, f, 0.02f, &parts));
    EXPECT_GT(parts.size(), 4u);
    EXPECT_LE(parts.size(), size_t(4 * 64));  // a fan triangle per edge, cut at most three times
    double sum = 0;
    for (const auto& [w, part] : parts) {
      EXPECT_NEAR(length(w), 1.0f, 1e-5f);
      EXPECT_GT(w.z, 0.0f);  // above the receiver's horizon, as the panel is
      EXPECT_GT(part, 0.0f);
      sum += part;
    }
    // The parts tile the panel's projection onto the unit sphere: the same cone.
    EXPECT_NEAR(sum, f, 2e-3 * f) << "f " << f;
  }
}

TEST(NearPieceSum, SmallPiecesAndPointsAreNotSplit) {
  const ClippedPolygon small = panel(0.05f, 1.0f);
  const float f = polygon_form_factor(kX, kN, small.v.data(), small.count);
  ASSERT_LT(f, 0.02f);
  PieceParts parts = {{Vec3f(0, 0, 1), 1.0f}};
  EXPECT_FALSE(hidden_parts(kX, kN, &small, f, 0.02f, &parts));
  EXPECT_TRUE(parts.empty());
  EXPECT_FALSE(hidden_parts(kX, kN, nullptr, 0.5f, 0.02f, &parts));
}

TEST(NearPieceSum, OverAUniformFarFieldAPieceHidesPiFL) {
  // A uniform far map of radiance 0.3: split or not, the hidden irradiance is pi F 0.3, and the
  // light goes to the irradiance unchanged.
  const int resolution = 8;
  const std::vector<Rgb> map(size_t(resolution * resolution), Rgb(0.3f));
  FarRadiance far;
  far.map = map.data();
  far.resolution = resolution;
  const ClippedPolygon poly = panel(1.0f, 0.1f);
  const float f = polygon_form_factor(kX, kN, poly.v.data(), poly.count);
  for (float split : {0.02f, 1.0f}) {
    struct { Rgb irradiance{0.0f}, hidden{0.0f}; } out;
    PieceParts parts;
    add_piece(&far, kX, kN, &poly, f, Vec3f(0, 0, 1), Rgb(0.7f), split, &parts, nullptr, &out.irradiance, &out.hidden);
    EXPECT_NEAR(out.hidden.x, kPi * f * 0.3f, 1e-5f) << "split " << split;
    EXPECT_FLOAT_EQ(out.irradiance.y, 0.7f);
  }
  // Without a far field, only the light.
  struct { Rgb irradiance{0.0f}, hidden{0.0f}; } out;
  PieceParts parts;
  add_piece(nullptr, kX, kN, &poly, f, Vec3f(0, 0, 1), Rgb(0.7f), 0.02f, &parts, nullptr, &out.irradiance, &out.hidden);
  EXPECT_EQ(out.hidden.x, 0.0f);
  EXPECT_FLOAT_EQ(out.irradiance.z, 0.7f);
}

TEST(NearPieceSum, AFarFieldThatVariesIsReadTowardsTheParts) {
  // Bright (1) for w.x > 0, dark (0) elsewhere: a panel straddling x = 0 overhead hides about
  // half its pi F, where its centroid (straight up, on the boundary) would read one side only.
  const int resolution = 8;
  std::vector<Rgb> map(size_t(resolution * resolution));
  for (size_t c = 0; c < map.size(); ++c) map[c] = Rgb(0.0f);
  // Mark the cells by sampling directions: a cell is bright when its directions have x > 0.
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const float phi = 2 * kPi * (float(i) + 0.5f) / 200, cos_t = (float(j) + 0.5f) / 200;
      const float sin_t = std::sqrt(1 - cos_t * cos_t);
      const Vec3f w(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
      if (w.x > 0) map[equal_area_cell(w, resolution)] = Rgb(1.0f);
    }
  FarRadiance far;
  far.map = map.data();
  far.resolution = resolution;
  const ClippedPolygon poly = panel(1.0f, 0.1f);
  const float f = polygon_form_factor(kX, kN, poly.v.data(), poly.count);
  struct { Rgb irradiance{0.0f}, hidden{0.0f}; } out;
  PieceParts parts;
  add_piece(&far, kX, kN, &poly, f, Vec3f(0, 0, 1), Rgb(0.0f), 0.02f, &parts, nullptr, &out.irradiance, &out.hidden);
  EXPECT_NEAR(out.hidden.x / (kPi * f), 0.5f, 0.1f);
}

}  // namespace
}  // namespace nearfar
