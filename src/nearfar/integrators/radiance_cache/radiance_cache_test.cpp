// The radiance cache in its limits, against the brute-force gather with the same GI solution.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "nearfar/integrators/radiance_cache/integrator.h"
#include "nearfar/integrators/radiance_cache/near_field_only.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::render_scene;
using testing::mean_of;
using testing::relative_mse;
using testing::scene_from_json;


// An open ground plane under a sun, with a sunlit wall 4 units away: with alpha = 0.5 nothing is
// near any visible point, so the image is direct light + the far field alone, and must match the
// gather up to SH and interpolation error.
constexpr const char* kOpenPlane = R"({
  "camera": {"origin": [0, 3, 6], "target": [0, 0, -1], "fov": 40, "resolution": [40, 30]},
  "shapes": [
    {"type": "rectangle", "transform": [{"scale": 3}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.6}},
    {"type": "rectangle", "transform": [{"scale": [4, 2, 1]}, {"translate": [0, 2, -7]}], "material": {"albedo": 0.8}}],
  "lights": [{"type": "directional", "direction": [0, -0.5, -0.8], "irradiance": 3}],
  "environment": {"radiance": [0.1, 0.15, 0.2]}})";

TEST(RadianceCache, WithoutNearGeometryEqualsGather) {
  auto scene = scene_from_json(kOpenPlane);
  const Json common{{"secondary", "path"}};
  const auto gather = render_scene(*scene, "gather", Json{{"secondary", "path"}, {"rays", 256}}, 4);
  const auto cache = render_scene(*scene, "radiance_cache", Json{{"secondary", "path"}, {"alpha", 0.5}}, 4);
  const double err = relative_mse(cache.image, gather.image);
  std::printf("open plane: relMSE radiance_cache vs gather %.5f, records %g\n", err,
              cache.stats["counters"]["radiance_cache.records"].get<double>());
  EXPECT_LT(err, 2e-3);
  EXPECT_NEAR(mean_of(cache.image), mean_of(gather.image), 0.01 * mean_of(gather.image));
  // Only the ground's own pieces are found, and culled as coplanar: no near-field term.
  EXPECT_EQ(cache.stats["counters"]["radiance_cache.near_contributing_max"].get<double>(), 0.0);
}

// A floor meeting a sunlit wall: near the corner the wall is within alpha of the floor, so the
// near field does the work there. Budget: 1% relative MSE and 3% in the image mean.
constexpr const char* kCorner = R"({
  "camera": {"origin": [1.5, 1.2, 2.5], "target": [0, 0.2, 0], "fov": 45, "resolution": [40, 30]},
  "shapes": [
    {"type": "rectangle", "transform": [{"scale": 2}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}},
    {"type": "rectangle", "transform": [{"scale": 2}, {"rotate": [90, 0, 1, 0]}, {"translate": [-1, 2, 0]}], "material": {"albedo": [0.9, 0.3, 0.2]}}],
  "lights": [{"type": "directional", "direction": [-0.8, -0.3, -0.2], "irradiance": 4}]})";

TEST(RadianceCache, NearFieldCornerMatchesGatherWithinBudget) {
  auto scene = scene_from_json(kCorner);
  const auto gather = render_scene(*scene, "gather", Json{{"secondary", "path"}, {"rays", 256}}, 4);
  const auto cache = render_scene(*scene, "radiance_cache", Json{{"secondary", "path"}, {"alpha", 0.4}}, 4);
  const double err = relative_mse(cache.image, gather.image);
  std::printf("corner: relMSE radiance_cache vs gather %.5f, mean %.4f vs %.4f, near tris mean %g\n", err,
              mean_of(cache.image), mean_of(gather.image),
              cache.stats["counters"]["radiance_cache.near_triangles_mean"].get<double>());
  EXPECT_GT(cache.stats["counters"]["radiance_cache.near_contributing_max"].get<double>(), 0.0);
  EXPECT_LT(err, 0.01);
  EXPECT_NEAR(mean_of(cache.image), mean_of(gather.image), 0.03 * mean_of(gather.image));
}

TEST(RadianceCache, SameSeedSameImageAtAnyThreadCount) {
  auto scene = scene_from_json(kCorner);
  // Also with the visibility buffer, the piece hierarchy and the directional maps, whose
  // per-thread buffers and lazily filled node radiance must not depend on scheduling.
  for (const Json& params : {Json{{"secondary", "path"}, {"alpha", 0.4}, {"rays_per_record", 64}},
                             Json{{"secondary", "path"}, {"alpha", 0.4}, {"rays_per_record", 64},
                                  {"near_visibility", "raster"}, {"near_solid_angle", 0.1},
                                  {"far_directions", "map"}}}) {
    const auto one = render_scene(*scene, "radiance_cache", params, 2, 1, 3);
    const auto two = render_scene(*scene, "radiance_cache", params, 2, 2, 3);
    EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(), one.image.pixels.size() * sizeof(float)))
        << params.dump();
  }
}

TEST(RadianceCache, ViewsAndParametersAreChecked) {
  auto scene = scene_from_json(kCorner);
  for (const char* view : {"far", "near", "sum_f", "records"}) {
    const auto r = render_scene(*scene, "radiance_cache", Json{{"secondary", "path"}, {"alpha", 0.4}, {"view", view}, {"rays_per_record", 16}}, 1);
    EXPECT_GT(mean_of(r.image), 0.0) << view;
  }
  EXPECT_THROW(make_integrator("radiance_cache", Json{{"combine", "average"}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("radiance_cache", Json{{"alpah", 1}}, "<test>"), Error);
}

TEST(NearFieldOnly, ContactOcclusionDarkensTheCorner) {
  // Under a constant sky, a floor point at the foot of a wall sees the wall cover a quarter of its
  // hemisphere's cosine weight... far from the wall it sees the whole sky: rho * L.
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 4, 0.001], "target": [0, 0, 0], "up": [0, 0, -1], "fov": 60, "resolution": [32, 32]},
    "shapes": [
      {"type": "rectangle", "transform": [{"scale": 3}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}},
      {"type": "rectangle", "transform": [{"scale": [3, 1, 1]}, {"rotate": [90, 0, 1, 0]}, {"translate": [-0.5, 1, 0]}], "material": {"albedo": 0.5}}],
    "environment": {"radiance": 1}})");
  const auto r = render_scene(*scene, "near_field_only", Json{{"alpha", 0.3}}, 1);
  // Far from the wall (right edge of the image): no near triangles, exactly rho * L = 0.5.
  EXPECT_NEAR(r.image.at(30, 16, 0), 0.5, 1e-4);
  // Next to the wall the floor is darker (contact occlusion), but lit by the wall's ambient light
  // only through the near term, which is direct-only (zero here): below 0.5.
  EXPECT_LT(r.image.at(12, 16, 0), 0.45);
}

}  // namespace
}  // namespace nearfar
