// The direct light every final gather shares: delta lights once each, exactly, and the light
// samples for the other lights (emitted_and_direct, exact_delta_lights).
#include "nearfar/integrators/first_hit_shading.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nearfar/gi/direct_light.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::scene_from_json;

// A floor of albedo 0.5 at y = 0 (normal +y), a point light of intensity 5 at (0, 2, 0) and,
// with `environment`, a constant sky of radiance 0.2.
std::unique_ptr<Scene> floor_scene(bool environment, int point_lights = 1) {
  std::string lights;
  for (int i = 0; i < point_lights; ++i)
    lights += std::string(i ? ", " : "") + R"({"type": "point", "position": [0, 2, 0], "intensity": 5})";
  return scene_from_json(std::string(R"({
    "camera": {"origin": [0, 5, 5], "target": [0, 0, 0], "resolution": [4, 4]},
    "shapes": [{"type": "triangles", "positions": [-10,0,-10, 10,0,-10, 10,0,10, -10,0,10],
                "indices": [0, 3, 2, 0, 2, 1], "material": {"albedo": 0.5}}],
    "lights": [)") + lights + "]" + (environment ? R"(, "environment": {"radiance": 0.2})" : "") + "}");
}

// The floor point (0, 0, 1), ready to shade from above.
ShadingContext floor_point(const Scene& scene) {
  ShadingContext s;
  s.hit = scene.surface_point(0, 0.05f, 0.5f);
  s.wo = Vec3f(0, 1, 0);
  s.n = s.ng = Vec3f(0, 1, 0);
  s.albedo = Rgb(0.5f);
  return s;
}

// 0.5 / pi * 5 / d^2 * cos for d^2 = 5, cos = 2 / sqrt(5).
const float kPointDirect = 0.5f / kPi * 5.0f / 5.0f * 2.0f / std::sqrt(5.0f);

TEST(EmittedAndDirect, ADeltaLightIsExactWithOneShadowRay) {
  const auto scene = floor_scene(false);
  ASSERT_TRUE(exact_delta_lights(*scene, 8));
  EXPECT_FALSE(scene->has_light_to_sample(false, true));
  const ShadingContext s = floor_point(*scene);
  for (uint32_t i = 0; i < 4; ++i) {
    Sampler sampler(1, i, 0, 0);
    RayCounters rays;
    const Rgb L = emitted_and_direct(*scene, s, sampler, rays, 8, false);
    EXPECT_NEAR(L.x, kPointDirect, 1e-6f * kPointDirect);
    EXPECT_EQ(rays.shadow, 1u);  // not light_samples of them
  }
}

TEST(EmittedAndDirect, TheSamplesGoToTheOtherLights) {
  // Point light exact, sky by light and BSDF samples (MIS): albedo * 0.2 on the open floor.
  const auto scene = floor_scene(true);
  for (int skip_environment = 0; skip_environment < 2; ++skip_environment) {
    float pmf = 0;
    for (float u : {0.0f, 0.3f, 0.7f, 0.999f}) {
      EXPECT_EQ(scene->sample_light(u, &pmf, skip_environment, true), skip_environment ? -1 : 1);
    }
  }
  EXPECT_FLOAT_EQ(scene->light_pmf(1, false, true), 1.0f);
  EXPECT_FLOAT_EQ(scene->light_pmf(0, false, true), 0.0f);
  const ShadingContext s = floor_point(*scene);
  const int n = 4096;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    Sampler sampler(2, uint32_t(i), 0, 0);
    RayCounters rays;
    const double x = emitted_and_direct(*scene, s, sampler, rays, 8, false).x;
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  const double expected = kPointDirect + 0.5 * 0.2;
  EXPECT_NEAR(mean, expected, 4 * sd / std::sqrt(double(n)) + 1e-6);
  EXPECT_GE(mean - 4 * sd, kPointDirect - 1e-6);  // the point light's part has no noise
  // Without the sky (the gathers read it): the point light alone, exactly.
  Sampler sampler(3, 0, 0, 0);
  RayCounters rays;
  EXPECT_NEAR(emitted_and_direct(*scene, s, sampler, rays, 8, true).x, kPointDirect, 1e-6f);
}

TEST(EmittedAndDirect, SunDiskAndSkyMatchPlainLightSampling) {
  // A sun with a disk (light samples only) and a sky (light and BSDF samples, MIS) on the open
  // floor: the same expectation as light sampling alone, sample_direct_light without MIS.
  const auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 5, 5], "target": [0, 0, 0], "resolution": [4, 4]},
    "shapes": [{"type": "triangles", "positions": [-10,0,-10, 10,0,-10, 10,0,10, -10,0,10],
                "indices": [0, 3, 2, 0, 2, 1], "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": 3, "angular_diameter": 5}],
    "environment": {"radiance": 0.2}})");
  ASSERT_FALSE(exact_delta_lights(*scene, 8));
  const ShadingContext s = floor_point(*scene);
  const int n = 8192;
  double gather = 0, plain = 0, gather2 = 0, plain2 = 0;
  for (int i = 0; i < n; ++i) {
    Sampler a(5, uint32_t(i), 0, 0), b(6, uint32_t(i), 0, 0);
    RayCounters rays;
    const double x = sample_direct_light_for_gather(*scene, s.hit, s.n, s.ng, s.albedo, a, rays, false).x;
    const double y = sample_direct_light(*scene, s.hit, s.n, s.ng, s.albedo, b, rays, /*use_mis=*/false).x;
    gather += x;
    gather2 += x * x;
    plain += y;
    plain2 += y * y;
  }
  gather /= n;
  plain /= n;
  const double se = std::sqrt((gather2 / n - gather * gather + plain2 / n - plain * plain) / n);
  EXPECT_NEAR(gather, plain, 4 * se + 1e-6) << "se " << se;
  EXPECT_GT(gather, 0.5 * 0.2);  // the sky alone gives albedo * 0.2; the sun adds
}

TEST(EmittedAndDirect, MoreDeltaLightsThanSamplesAreSampled) {
  const auto scene = floor_scene(false, 3);
  EXPECT_TRUE(exact_delta_lights(*scene, 3));
  EXPECT_FALSE(exact_delta_lights(*scene, 2));
  // Three coincident point lights, two samples: each sample picks one at pmf 1/3, so every
  // estimate is 3 x one light's light, exactly as the three evaluated once each.
  const ShadingContext s = floor_point(*scene);
  Sampler sampler(4, 0, 0, 0);
  RayCounters rays;
  EXPECT_NEAR(emitted_and_direct(*scene, s, sampler, rays, 2, false).x, 3 * kPointDirect, 1e-5f);
  EXPECT_EQ(rays.shadow, 2u);
}

TEST(LightSamples, ABudgetPerPixelSplitOverItsSamples) {
  // 8 per camera sample up to 4 spp (spp 0: not known), then 32 per pixel, at least 1 each.
  for (int spp : {0, 1, 2, 4}) EXPECT_EQ(resolve_light_samples(0, spp), 8) << spp;
  EXPECT_EQ(resolve_light_samples(0, 5), 7);  // ceil(32 / 5): never fewer than 32 a pixel
  EXPECT_EQ(resolve_light_samples(0, 8), 4);
  EXPECT_EQ(resolve_light_samples(0, 16), 2);
  EXPECT_EQ(resolve_light_samples(0, 32), 1);
  EXPECT_EQ(resolve_light_samples(0, 1024), 1);
  // A count asked for is kept at any spp.
  EXPECT_EQ(resolve_light_samples(8, 64), 8);
  EXPECT_EQ(resolve_light_samples(3, 1), 3);
}

}  // namespace
}  // namespace nearfar
