// Analytic scenes that every integrator must reproduce (style.md, habit 7): a furnace, a plane
// under a directional light, a plane under a constant environment, a plane under a point light.
// New integrators join by adding a row to kIntegratorsUnderTest.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::channel_stats;
using testing::render_scene;
using testing::scene_from_json;

struct IntegratorCase {
  std::string label;       // test name suffix
  std::string name;        // registry name
  Json params;
  double bias_budget = 0;  // relative bias allowed on top of the noise (cached GI solutions)
};

// Test names and failure messages show the label, not the struct's bytes.
void PrintTo(const IntegratorCase& c, std::ostream* out) { *out << c.label; }

std::vector<IntegratorCase> integrators_under_test() {
  return {
      {"path", "path", Json{{"max_depth", 1000}}},
      {"gather_path", "gather", Json{{"rays", 16}, {"secondary", "path"}, {"max_depth", 1000}}},
      // The photon map is biased (density estimation, worst at the box's edges and corners,
      // where the k-NN disc reaches past the surface): 2% in the furnace.
      // The sky read by the gather rays (the default, as the caches).
      {"gather_photon", "gather", Json{{"rays", 16}, {"photons", 50000}}, 0.02},
      // The sky sampled as direct light instead.
      {"gather_sky_direct", "gather", Json{{"rays", 16}, {"photons", 50000}, {"environment", "direct"}}, 0.02},
      // The radiance cache reads the same photon map; its own bias (SH fit, interpolation,
      // near-field heuristics) gets 3% on top.
      {"radiance_cache", "radiance_cache", Json{{"rays_per_record", 256}, {"photons", 50000}}, 0.05},
      {"radiance_cache_sky_direct", "radiance_cache",
       Json{{"rays_per_record", 256}, {"photons", 50000}, {"environment", "direct"}}, 0.05},
      // The irradiance cache interpolates records gathered from the same sources; the records'
      // noise is shared by many pixels, so the pixel spread understates it: 2% on top.
      {"irradiance_cache_path", "irradiance_cache", Json{{"rays", 64}, {"secondary", "path"}, {"max_depth", 1000}}, 0.02},
      {"irradiance_cache_photon", "irradiance_cache", Json{{"rays", 64}, {"photons", 50000}}, 0.04},
  };
}

class AnalyticScenes : public ::testing::TestWithParam<IntegratorCase> {};

// A closed enclosure with albedo a and emission Le on its inside: every ray sees L = Le / (1 - a),
// whatever its shape. A box, flat-shaded: interpolated normals on a coarse sphere would lose the
// cosine lobe's part below the geometric surface (about 1% here), which is not what this tests.
TEST_P(AnalyticScenes, Furnace) {
  const float albedo = 0.8f, Le = 0.5f;
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 0], "target": [0, 0, -1], "fov": 90, "resolution": [16, 16]},
    "shapes": [{"type": "box", "inward": true, "material": {"albedo": 0.8}, "emission": 0.5}]})");
  const auto result = render_scene(*scene, GetParam().name, GetParam().params, 64);
  const double expected = Le / (1 - albedo);
  for (int c = 0; c < 3; ++c) {
    const auto s = channel_stats(result.image, c);
    EXPECT_NEAR(s.mean, expected, 4 * s.standard_error + (1e-3 + GetParam().bias_budget) * expected) << "channel " << c;
  }
}

// A plane of albedo rho under a delta directional light at angle theta: L = rho E cos(theta) / pi,
// exactly (no noise: the light is a delta and nothing else is visible).
TEST_P(AnalyticScenes, PlaneUnderDirectionalLight) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 20, "resolution": [12, 12]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 10}, "material": {"albedo": [0.5, 0.25, 0.8]}}],
    "lights": [{"type": "directional", "direction": [0.6, 0, -0.8], "irradiance": [2, 3, 4]}]})");
  const auto result = render_scene(*scene, GetParam().name, GetParam().params, 4);
  const Rgb rho{0.5f, 0.25f, 0.8f}, E{2, 3, 4};
  for (int c = 0; c < 3; ++c) {
    const double expected = rho[c] * E[c] * 0.8 / kPi;
    const auto s = channel_stats(result.image, c);
    EXPECT_NEAR(s.min, expected, 1e-4 * expected);
    EXPECT_NEAR(s.max, expected, 1e-4 * expected);
  }
}

// A sun disk at normal incidence: integral over the cone of L cos = E exactly, so L = rho E / pi.
TEST_P(AnalyticScenes, PlaneUnderSunDisk) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "fov": 20, "resolution": [12, 12]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 10}, "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "irradiance": 2, "angular_diameter": 10}]})");
  const auto result = render_scene(*scene, GetParam().name, GetParam().params, 16);
  const double expected = 0.5 * 2 / kPi;
  const auto s = channel_stats(result.image, 0);
  EXPECT_NEAR(s.mean, expected, 4 * s.standard_error + 2e-3 * expected);
}

// A plane under a constant environment L sees L over its whole upper hemisphere: Lo = rho L.
TEST_P(AnalyticScenes, PlaneUnderConstantEnvironment) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "fov": 20, "resolution": [16, 16]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 10}, "material": {"albedo": 0.5}}],
    "environment": {"radiance": [1, 2, 0.5]}})");
  const auto result = render_scene(*scene, GetParam().name, GetParam().params, 64);
  const Rgb L{1, 2, 0.5f};
  for (int c = 0; c < 3; ++c) {
    const double expected = 0.5 * L[c];
    const auto s = channel_stats(result.image, c);
    EXPECT_NEAR(s.mean, expected, 4 * s.standard_error + 1e-3 * expected) << "channel " << c;
  }
}

// A point light of intensity I at height h above the plane's centre: E = I cos / r^2 = I h / r^3.
// With a tiny pixel filter every sample sees the pixel centre, so each pixel is exact.
TEST_P(AnalyticScenes, PlaneUnderPointLight) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 4], "target": [0, 0, 0], "fov": 40, "resolution": [9, 9]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 10}, "material": {"albedo": 0.5}}],
    "lights": [{"type": "point", "position": [0, 0, 1], "intensity": 3}]})");
  auto integrator = make_integrator(GetParam().name, GetParam().params, "<test>");
  RenderSettings settings;
  settings.spp = 2;
  settings.filter_radius = 1e-3f;
  const auto result = render(*scene, *integrator, settings, RenderControl{});
  const Camera& camera = scene->camera();
  for (int y = 0; y < 9; ++y) {
    for (int x = 0; x < 9; ++x) {
      const Ray ray = camera.generate_ray({x + 0.5f, y + 0.5f});
      const float t = -ray.origin.z / ray.direction.z;
      const Vec3f p = ray.origin + ray.direction * t;
      const float r = length(Vec3f(0, 0, 1) - p);
      const double expected = 0.5 / kPi * 3 * 1 / (r * r * r);
      EXPECT_NEAR(result.image.at(x, y, 0), expected, 2e-3 * expected) << x << "," << y;
    }
  }
}

// The same seed gives a bit-identical image at 1 and 2 threads.
TEST_P(AnalyticScenes, SameSeedSameImageAtAnyThreadCount) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 1, 0.95], "target": [0, 1, 0], "fov": 70, "resolution": [40, 30]},
    "shapes": [
      {"type": "box", "inward": true, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
      {"type": "sphere", "radius": 0.4, "center": [0.2, 0.4, 0], "material": {"albedo": [0.8, 0.2, 0.2]}},
      {"type": "rectangle", "emission": 8, "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]}]})");
  const auto one = render_scene(*scene, GetParam().name, GetParam().params, 4, 1, 11);
  const auto two = render_scene(*scene, GetParam().name, GetParam().params, 4, 2, 11);
  ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
  EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(), one.image.pixels.size() * sizeof(float)));
  const auto other_seed = render_scene(*scene, GetParam().name, GetParam().params, 4, 2, 12);
  EXPECT_NE(0, std::memcmp(one.image.pixels.data(), other_seed.image.pixels.data(), one.image.pixels.size() * sizeof(float)));
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, AnalyticScenes, ::testing::ValuesIn(integrators_under_test()),
                         [](const auto& test_info) { return test_info.param.label; });

}  // namespace
}  // namespace nearfar
