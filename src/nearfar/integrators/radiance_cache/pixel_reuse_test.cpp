// The footprint test of the per-pixel reuse (pixel_reuse.h).
#include "nearfar/integrators/radiance_cache/pixel_reuse.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nearfar {
namespace {

// A floor z = 0 (normal +z) seen from distance t = 10 with one pixel spacing 0.01 rad: span 0.1.
constexpr float kT = 10.0f, kAngle = 0.01f, kSpan = kT * kAngle;
const Vec3f kUp{0.0f, 0.0f, 1.0f};

bool reuses(Vec3f view, Vec3f offset, Vec3f later_normal = kUp, float extent = 1.0f) {
  return in_one_pixel_footprint({{0, 0, 0}, kUp}, {offset, later_normal}, normalize(view), kUp, kT, kAngle, extent);
}

TEST(PixelReuse, FacingSurfaceReachesThePixelDiagonal) {
  const Vec3f down{0.0f, 0.0f, -1.0f};
  // Two samples at opposite corners of the pixel are sqrt(2) spans apart: the same pixel.
  EXPECT_TRUE(reuses(down, {0.99f * kSpan, 0.99f * kSpan, 0.0f}));
  EXPECT_FALSE(reuses(down, {1.01f * kSpan, 1.01f * kSpan, 0.0f}));
  EXPECT_FALSE(reuses(down, {1.42f * kSpan, 0.0f, 0.0f}));
  // A filter twice as wide spreads the samples twice as far.
  EXPECT_TRUE(reuses(down, {1.9f * kSpan, 1.9f * kSpan, 0.0f}, kUp, 2.0f));
}

TEST(PixelReuse, SlantedSurfaceStretchesAlongTheSlopeOnly) {
  // Seen at 60 degrees from the normal (cos 0.5), leaning along +x: the footprint is 2 spans long
  // in x and 1 across, in y.
  const Vec3f view{std::sin(kPi / 3), 0.0f, -std::cos(kPi / 3)};
  EXPECT_TRUE(reuses(view, {2.0f * 0.99f * kSpan, 0.99f * kSpan, 0.0f}));
  EXPECT_FALSE(reuses(view, {2.0f * 1.01f * kSpan, 1.01f * kSpan, 0.0f}));
  EXPECT_TRUE(reuses(view, {2.8f * kSpan, 0.0f, 0.0f}));
  EXPECT_FALSE(reuses(view, {0.0f, 1.5f * kSpan, 0.0f}));
  // Beyond the clamp (cos 0.25) a grazing view stretches no further: at most 4 x sqrt(2) spans.
  const Vec3f grazing{std::cos(0.02f), 0.0f, -std::sin(0.02f)};
  EXPECT_TRUE(reuses(grazing, {5.6f * kSpan, 0.0f, 0.0f}));
  EXPECT_FALSE(reuses(grazing, {5.7f * kSpan, 0.0f, 0.0f}));
}

TEST(PixelReuse, AParallelSurfaceBehindOrATurnedNormalIsAnotherSurface) {
  const Vec3f view{std::sin(kPi / 3), 0.0f, -std::cos(kPi / 3)};
  EXPECT_TRUE(reuses(view, {0.5f * kSpan, 0.0f, -0.9f * kSpan}));
  EXPECT_FALSE(reuses(view, {0.5f * kSpan, 0.0f, -1.1f * kSpan}));  // a step more than a span down
  const Vec3f tilted = normalize(Vec3f{0.4f, 0.0f, 1.0f});           // 22 degrees off
  EXPECT_FALSE(reuses(view, {0.0f, 0.0f, 0.0f}, tilted));
  // Either side of the surface: the geometric normal's sign does not matter.
  EXPECT_TRUE(in_one_pixel_footprint({{0, 0, 0}, kUp}, {{2.8f * kSpan, 0, 0}, kUp}, normalize(view), -kUp, kT,
                                     kAngle, 1.0f));
}

}  // namespace
}  // namespace nearfar
