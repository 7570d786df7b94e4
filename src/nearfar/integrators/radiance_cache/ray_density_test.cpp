// The mixture density of a record's ray directions (ray_density.h).
#include "nearfar/integrators/radiance_cache/ray_density.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/radiance_cache/far_field.h"
#include "nearfar/math/equal_area.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

// Points on a spherical cap of half-angle `spread_degrees` about +y: normals from up to tilted.
std::vector<ShadingPoint> cap(float spread_degrees, int rings, Vec3f centre) {
  std::vector<ShadingPoint> points;
  const float spread = spread_degrees * kPi / 180.0f;
  for (int r = 0; r <= rings; ++r) {
    const float theta = spread * float(r) / float(rings);
    const int count = r == 0 ? 1 : 6 * r;
    for (int k = 0; k < count; ++k) {
      const float phi = 2 * kPi * float(k) / float(count);
      const Vec3f n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      points.push_back({centre + n * 0.1f, n, n});
    }
  }
  return points;
}

std::vector<uint32_t> all_ids(size_t n) {
  std::vector<uint32_t> ids(n);
  for (uint32_t i = 0; i < n; ++i) ids[i] = i;
  return ids;
}

// A density integrates to one over the sphere, and equals (1/m) sum_i p_i on a cluster small
// enough to use every normal, inside and outside the cone where it is linear.
TEST(RecordRayDensity, IsTheMixtureOfThePointsDensities) {
  const auto points = cap(50, 4, Vec3f(0.0f));  // 61 points
  const auto ids = all_ids(points.size());
  const Cluster cluster = describe_cluster(points, ids);
  for (bool cosine : {true, false}) {
    const RecordRayDensity density(points, ids, cluster, cosine);
    double integral = 0;
    const int n = 512;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3f w = equal_area_square_to_sphere({(i + 0.5f) / n, (j + 0.5f) / n});
        const float p = density.pdf(w);
        integral += double(p) * 4 * kPi / (double(n) * n);
        double mixture = 0;
        for (const auto& sp : points) {
          const float c = dot(sp.n, w);
          if (c > 0) mixture += cosine ? c / kPi : 0.5 / kPi;
        }
        mixture /= double(points.size());
        ASSERT_NEAR(p, mixture, 1e-5 + 1e-4 * mixture) << cosine << " " << i << " " << j;
      }
    EXPECT_NEAR(integral, 1.0, 2e-3) << cosine;
  }
}

// Under a constant sky of radiance L, every point of a convex cap sees L over its whole
// hemisphere, so the record's irradiance at each point's normal is pi L: the order-2 SH of the
// sky over the union of the hemispheres (a 140-degree cap) gives 0.991, 0.998 and 1.004 pi L at
// 0, 25 and 50 degrees (numerical projection); budget 2% with the rays' noise. Dividing each ray
// by its own origin's density instead estimates the sky times the share of points that see it:
// 0.889, 0.852 and 0.750 pi L.
constexpr const char* kSkyOnly = R"({
  "camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [8, 8]},
  "shapes": [{"type": "rectangle", "transform": [{"scale": 0.01}, {"translate": [0, -1000, 0]}], "material": {"albedo": 0.5}}],
  "environment": {"radiance": 0.7}})";

TEST(RecordRayDensity, ACurvedClusterUnderAConstantSkyGetsItsIrradiance) {
  auto scene = testing::scene_from_json(kSkyOnly);
  SecondarySettings secondary;
  secondary.source = "path";
  auto source = make_secondary(secondary);
  const auto points = cap(50, 4, Vec3f(0, 10, 0));
  RadianceCacheSettings settings;
  settings.rays_per_record = 1 << 15;
  settings.max_normal_spread_degrees = 90;  // one record for the whole cap
  const auto records = build_far_field(*scene, *source, points, settings, 1.0f, 5, nullptr, nullptr);
  ASSERT_EQ(records.size(), 1u);
  for (const auto& sp : points) EXPECT_NEAR(records[0].radiance.irradiance(sp.n).x, kPi * 0.7f, 0.02f * kPi * 0.7f);
}

}  // namespace
}  // namespace nearfar
