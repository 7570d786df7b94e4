// Irradiance caching: the octree, the gradients against gathers at displaced points, analytic
// scenes, the error against the brute-force gather on the same GI solution, determinism, the
// records view. The bench of settings against a converged gather is bench/irradiance_cache.cpp.
#include "nearfar/integrators/irradiance_cache/integrator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "nearfar/integrators/irradiance_cache/gradient_gather.h"
#include "nearfar/integrators/irradiance_cache/record_octree.h"
#include "nearfar/math/rng.h"
#include "nearfar/scene/scene.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::channel_stats;
using testing::quiet_logger;
using testing::render_scene;
using testing::relative_mse;
using testing::scene_from_json;

// The Cornell-like box of the gather tests (tests/render_helpers.h).
const std::string kCornell = testing::cornell_box_json(48, 36);

double counter(const RenderResult& r, const std::string& name) {
  const Json& c = r.stats["counters"];
  return c.contains(name) ? c[name].get<double>() : 0.0;
}

double phase(const RenderResult& r, const std::string& name) {
  const Json& p = r.stats["phases"];
  return p.contains(name) ? p[name].get<double>() : 0.0;
}

// Time without the shared GI solution (the photon map is the same for both integrators).
double render_seconds(const RenderResult& r) { return phase(r, "total") - phase(r, "gi_solution"); }

// ---- The octree -------------------------------------------------------------------------------

TEST(IrradianceCacheOctree, QueriesFindEveryRecordWhoseReachOverlaps) {
  Bounds3f bounds;
  bounds.extend({-1, -1, -1});
  bounds.extend({1, 1, 1});
  RecordOctree tree(bounds);
  Pcg32 rng(3);
  std::vector<Vec3f> centres;
  std::vector<float> reaches;
  for (uint32_t i = 0; i < 3000; ++i) {
    const Vec3f p{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 1};
    const float reach = 0.001f + 0.3f * std::pow(rng.next_float(), 4.0f);
    tree.insert(i, p, reach);
    centres.push_back(p);
    reaches.push_back(reach);
  }
  EXPECT_GT(tree.node_count(), 50u);
  for (int q = 0; q < 300; ++q) {
    const Vec3f x{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 1};
    const float margin = q % 2 ? 0.0f : 0.05f;
    std::vector<uint8_t> seen(centres.size(), 0);
    size_t visits = 0;
    tree.query(x - Vec3f(margin), x + Vec3f(margin), [&](uint32_t id) {
      ++seen[id];
      ++visits;
    });
    for (size_t i = 0; i < centres.size(); ++i) {
      ASSERT_LE(seen[i], 1) << "record visited twice";
      if (length(centres[i] - x) < reaches[i] + margin) {
        EXPECT_EQ(seen[i], 1) << "missed record " << i;
      }
    }
    EXPECT_LT(visits, centres.size() / 4);  // a query must not degenerate into a scan
  }
}

TEST(IrradianceCacheStrata, RayBudgetsGiveExactCellCountsNearPiRatio) {
  EXPECT_EQ(choose_strata(64).m, 4);
  EXPECT_EQ(choose_strata(256).m, 8);
  EXPECT_EQ(choose_strata(512).m, 16);
  EXPECT_EQ(choose_strata(1024).m, 16);
  for (int rays : {64, 100, 256, 512, 1000, 1024, 4096}) EXPECT_EQ(choose_strata(rays).cells(), rays) << rays;
  EXPECT_EQ(choose_strata(1).cells(), 1);
  const HemisphereStrata prime = choose_strata(127);  // no useful divisor: rounded
  EXPECT_GT(prime.m, 3);
  EXPECT_NEAR(prime.cells(), 127, 10);
}

// ---- Gradients --------------------------------------------------------------------------------

// A test GI solution: the wall x = -1 leaves radiance (1, 2, 3) everywhere, all else is black.
class WallSource final : public SecondaryRadiance {
 public:
  std::string name() const override { return "wall"; }
  Rgb outgoing(const SurfaceHit& hit, Vec3f, const Scene&, Sampler&, RayCounters&, bool) const override {
    return hit.p.x < -0.999f ? Rgb{1, 2, 3} : Rgb(0.0f);
  }
};

// A floor z = 0 next to a finite wall (x = -1, y in [-1, 1], z in [0, 1]) that glows: the floor's
// irradiance falls off away from the wall and towards the wall's ends, and changes with the
// normal's tilt. A record's extrapolation must beat its constant value at displaced points.
TEST(IrradianceCacheGradients, ExtrapolationBeatsZeroGradientNextToAWall) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [
      {"type": "rectangle", "transform": {"scale": 4}},
      {"type": "triangles", "positions": [-1, -1, 0,  -1, 1, 0,  -1, 1, 1,  -1, -1, 1], "indices": [0, 1, 2, 0, 2, 3]}]})");
  const WallSource source;
  RayCounters rays;
  const Vec3f P{-0.5f, 0.3f, 0}, N{0, 0, 1};
  const GradientGather g = gather_with_gradients(*scene, source, P, N, N, {24, 75}, 11, EnvironmentLighting::kDirect, rays);
  auto reference = [&](Vec3f x, Vec3f n) {
    return gather_with_gradients(*scene, source, x, n, Vec3f{0, 0, 1}, {96, 300}, 12, EnvironmentLighting::kDirect, rays).e;
  };
  EXPECT_NEAR(g.harmonic_distance, 2.0f, 1.9f);  // finite: the wall was hit
  // The irradiance ratio between channels is the wall's colour, and so are the gradients'.
  EXPECT_NEAR(g.e.y / g.e.x, 2.0f, 1e-4f);
  IrradianceRecord r;
  r.p = P;
  r.n = N;
  r.e = g.e;
  for (int c = 0; c < 3; ++c) {
    r.grad_r[c] = g.grad_r[c];
    r.grad_t[c] = g.grad_t[c];
  }
  // Towards and away from the wall, along it (towards its end), and a diagonal step.
  for (Vec3f step : {Vec3f{-0.1f, 0, 0}, Vec3f{0.1f, 0, 0}, Vec3f{0, 0.15f, 0}, Vec3f{0.08f, -0.1f, 0}}) {
    const Vec3f x = P + step;
    const float truth = reference(x, N).x;
    const float with = extrapolate(r, x, N, true, true).x, without = r.e.x;
    std::printf("translation (%+.2f, %+.2f): gather %.4f, extrapolated %.4f, zero-gradient %.4f\n", step.x,
                step.y, truth, with, without);
    EXPECT_LT(std::abs(with - truth), 0.4f * std::abs(without - truth));
  }
  // The normal tilted by 10 degrees towards and away from the wall, and sideways.
  const float s = std::sin(10 * kPi / 180), c = std::cos(10 * kPi / 180);
  for (Vec3f n : {Vec3f{-s, 0, c}, Vec3f{s, 0, c}, Vec3f{0, s, c}}) {
    const float truth = reference(P, n).x;
    const float with = extrapolate(r, P, n, true, true).x, without = r.e.x;
    std::printf("rotation (%+.2f, %+.2f): gather %.4f, extrapolated %.4f, zero-gradient %.4f\n", n.x, n.y, truth,
                with, without);
    EXPECT_LT(std::abs(with - truth), 0.4f * std::abs(without - truth));
  }
}

// ---- Analytic scenes --------------------------------------------------------------------------

// Nothing but the plane and the sky: every gather ray escapes, so E_indirect = 0, R is infinite
// and every record takes the largest spacing. Lo = rho L from the direct light alone.
TEST(IrradianceCache, PlaneUnderConstantEnvironmentIsExactWithFewRecords) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "fov": 20, "resolution": [48, 48]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 10}, "material": {"albedo": 0.5}}],
    "environment": {"radiance": [1, 2, 0.5]}})");
  const auto result = render_scene(*scene, "irradiance_cache", Json{{"rays", 64}, {"photons", 20000}}, 16);
  const Rgb L{1, 2, 0.5f};
  for (int c = 0; c < 3; ++c) {
    const auto s = channel_stats(result.image, c);
    EXPECT_NEAR(s.mean, 0.5 * L[c], 4 * s.standard_error + 1e-3 * L[c]) << "channel " << c;
  }
  const double records = counter(result, "irradiance_cache.records");
  std::printf("plane under environment: %.0f records for 48x48 pixels, %.0f uncovered look-ups\n", records,
              counter(result, "irradiance_cache.uncovered_lookups"));
  EXPECT_GE(records, 1);
  EXPECT_LE(records, 16);
  EXPECT_EQ(counter(result, "irradiance_cache.clamped_max"), records);
}

TEST(IrradianceCache, PlaneUnderDirectionalLightIsExactWithFewRecords) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 20, "resolution": [32, 32]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 10}, "material": {"albedo": [0.5, 0.25, 0.8]}}],
    "lights": [{"type": "directional", "direction": [0.6, 0, -0.8], "irradiance": [2, 3, 4]}]})");
  const auto result = render_scene(*scene, "irradiance_cache", Json{{"rays", 64}, {"photons", 20000}}, 4);
  const Rgb rho{0.5f, 0.25f, 0.8f}, E{2, 3, 4};
  for (int c = 0; c < 3; ++c) {
    const double expected = rho[c] * E[c] * 0.8 / kPi;
    const auto s = channel_stats(result.image, c);
    EXPECT_NEAR(s.min, expected, 1e-4 * expected);
    EXPECT_NEAR(s.max, expected, 1e-4 * expected);
  }
  EXPECT_LE(counter(result, "irradiance_cache.records"), 10);
  EXPECT_EQ(counter(result, "irradiance_cache.uncovered_lookups"), 0);
}

// ---- Against the brute-force gather -----------------------------------------------------------

Json with(Json base, const Json& extra) {
  base.update(extra);
  return base;
}

// The cache against the brute-force gather on the same GI solution. The reference is the gather
// with 4x the rays at the same seed and spp, so its direct-light samples are the very same and
// its indirect noise is half the equal-rays gather's; the gather at equal rays is the baseline
// the cache must stay close to. Prints what it measured.
struct Comparison {
  double gather_error = 0, gather_seconds = 0;
  struct Row {
    std::string label;
    double error = 0, records = 0, uncovered = 0, seconds = 0;
  };
  std::vector<Row> rows;
};

RenderResult render_crop(const Scene& scene, const std::string& integrator, const Json& params, int spp,
                         std::array<int, 4> crop) {
  auto in = make_integrator(integrator, params, "<test>");
  RenderSettings settings;
  settings.spp = spp;
  settings.seed = 7;
  settings.crop = crop;
  return render(scene, *in, settings, RenderControl{});
}

// Renders a crop window of a full-size image: the record density is the full image's.
Comparison compare_with_gather(const Scene& scene, const Json& source, int spp, std::array<int, 4> crop,
                               const std::vector<std::pair<std::string, Json>>& variants, const char* title) {
  const int rays = source["rays"].get<int>();
  const auto reference = render_crop(scene, "gather", with(source, {{"rays", 4 * rays}}), spp, crop);
  const auto gather = render_crop(scene, "gather", source, spp, crop);
  Comparison c;
  c.gather_error = relative_mse(gather.image, reference.image);
  c.gather_seconds = render_seconds(gather);
  std::printf("%s, %d spp, %d rays; reference: gather with %d rays\n", title, spp, rays, 4 * rays);
  std::printf("  %-22s relMSE %.6f  %.2f s\n", "gather (equal rays)", c.gather_error, c.gather_seconds);
  for (const auto& [label, extra] : variants) {
    const auto r = render_crop(scene, "irradiance_cache", with(source, extra), spp, crop);
    Comparison::Row row{label, relative_mse(r.image, reference.image), counter(r, "irradiance_cache.records"),
                        counter(r, "irradiance_cache.uncovered_lookups") / counter(r, "irradiance_cache.lookups"),
                        render_seconds(r)};
    std::printf("  %-22s relMSE %.6f  %.2f s (%.1fx faster)  records %.0f  uncovered %.4f\n", label.c_str(), row.error,
                row.seconds, c.gather_seconds / row.seconds, row.records, row.uncovered);
    c.rows.push_back(row);
  }
  std::fflush(stdout);
  return c;
}

// The Cornell box at 128x96, a 40x30 window over the sphere, the floor and the back wall: at the
// default accuracy the cache stays within 1.5x the equal-rays gather's error (the bench measured
// 0.8-1.3x over whole images), and a coarse accuracy does clearly worse.
TEST(IrradianceCache, CornellBoxMatchesGatherWithinBudget) {
  Json j = parse_json(kCornell, "<test>");
  j["camera"]["resolution"] = Json::array({128, 96});
  auto scene = Scene::build(parse_json_scene(j, "<test>", "."), quiet_logger());
  const Json source{{"photons", 50000}, {"rays", 192}, {"direct", "photon"}};
  const Comparison c = compare_with_gather(*scene, source, 1, {60, 46, 100, 76},
                                           {{"default", Json::object()}, {"accuracy=0.5", {{"accuracy", 0.5}}}},
                                           "cornell 128x96, window 40x30");
  const auto& def = c.rows[0];
  const auto& coarse = c.rows[1];
  EXPECT_LT(def.error, 1.5 * c.gather_error);
  EXPECT_LT(def.error, 2e-4);
  EXPECT_LT(def.error, coarse.error);
  EXPECT_GT(def.records, coarse.records);
  EXPECT_LT(def.uncovered, 0.01);
}

// The default scene (room, bunny, sun through a window) at 160x120, a window over the bunny.
// The bunny's bumps need a record at about 2 of every 3 pixels (max_angle), and record noise
// dominates the error: the cache stays within 1.2x the equal-rays gather's error (measured
// 1.0-1.1x; 0.7x over the whole 160x120 image at 512 rays), accuracies from 0.1 to 0.5 are within
// that noise of each other (6.4e-4, 6.4e-4, 5.9e-4 in a 48x36 window at 192 rays), and a coarse
// accuracy of 1 is clearly worse.
TEST(IrradianceCache, DefaultSceneMatchesGatherWithinBudget) {
  SceneDescription d = load_scene_description(NEARFAR_SOURCE_DIR "/data/default/scene.json");
  d.camera.width = 160;
  d.camera.height = 120;
  auto scene = Scene::build(std::move(d), quiet_logger());
  // environment=direct: the sky stays in the direct light that the cache and the gathers share
  // (same samples), so the comparison measures the cache's interpolation alone. photon_continue=0
  // for the same reason: Jensen's continuation of near hits (issue 11) makes each gather ray
  // noisier on this 50k-photon map, which the cache's sparse records show more than the gather
  // (1.31x the gather's error with it, against the budget's 1.2x calibrated without it).
  const Json source{{"photons", 50000}, {"rays", 128}, {"direct", "photon"}, {"environment", "direct"},
                    {"photon_continue", 0}};
  const Comparison c = compare_with_gather(*scene, source, 1, {60, 45, 100, 75},
                                           {{"default", Json::object()}, {"accuracy=1", {{"accuracy", 1.0}}}},
                                           "default scene 160x120, window 40x30");
  const auto& def = c.rows[0];
  const auto& coarse = c.rows[1];
  EXPECT_LT(def.error, 1.2 * c.gather_error);
  EXPECT_LT(def.error, coarse.error);
  EXPECT_GT(def.records, coarse.records);
}

// ---- Determinism, the records view, parameters ------------------------------------------------

TEST(IrradianceCache, SameSeedSameImageAndRecordsAtOneAndTwoThreads) {
  auto scene = scene_from_json(kCornell);
  const Json params{{"photons", 20000}, {"rays", 64}};
  const auto one = render_scene(*scene, "irradiance_cache", params, 2, 1, 5);
  const auto two = render_scene(*scene, "irradiance_cache", params, 2, 2, 5);
  ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
  EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(), one.image.pixels.size() * sizeof(float)));
  EXPECT_EQ(one.stats["irradiance_cache.records_sample"], two.stats["irradiance_cache.records_sample"]);
  EXPECT_EQ(counter(one, "irradiance_cache.records"), counter(two, "irradiance_cache.records"));
}

TEST(IrradianceCache, RecordsViewDrawsDotsAndRingsAndReportsRecords) {
  auto scene = scene_from_json(kCornell);
  const Json params{{"photons", 20000}, {"rays", 64}, {"accuracy", 0.5}, {"min_spacing", 4}};
  const auto view = render_scene(*scene, "irradiance_cache_records", params, 1);
  int dots = 0, rings = 0;
  for (int y = 0; y < view.image.height; ++y) {
    for (int x = 0; x < view.image.width; ++x) {
      const float r = view.image.at(x, y, 0), g = view.image.at(x, y, 1), b = view.image.at(x, y, 2);
      if (r == 1.0f && g < 0.1f && b < 0.1f) ++dots;
      if (r == 0.9f && g == 0.8f && b == 0.1f) ++rings;
    }
  }
  const double records = counter(view, "irradiance_cache.records");
  std::printf("records view: %.0f records, %d dot pixels, %d ring pixels of %d\n", records, dots, rings,
              view.image.width * view.image.height);
  // At 1 spp every record's own pixel sees its centre (the record came from that very camera ray).
  EXPECT_GE(dots, records);
  EXPECT_LT(dots, 3 * records);
  EXPECT_GT(rings, 0);
  EXPECT_LT(dots + rings, view.image.width * view.image.height);  // the scene shows between them
  const Json& sample = view.stats["irradiance_cache.records_sample"];
  ASSERT_TRUE(sample.is_array());
  EXPECT_EQ(double(sample.size()), std::min(records, 2000.0));
  ASSERT_FALSE(sample.empty());
  for (const char* key : {"p", "n", "R", "radius", "e"}) EXPECT_TRUE(sample[0].contains(key)) << key;
}

TEST(IrradianceCache, UnknownOrInvalidParametersAreErrors) {
  EXPECT_THROW(make_integrator("irradiance_cache", Json{{"acuracy", 0.1}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("irradiance_cache", Json{{"prime_stride", 12}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("irradiance_cache", Json{{"min_spacing", 10}, {"max_spacing", 5}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("irradiance_cache", Json{{"weight", "gauss"}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("irradiance_cache_records", Json{{"secondary", "radiosity"}}, "<test>"), Error);
  auto ic = make_integrator("irradiance_cache", Json{{"secondary", "path"}, {"accuracy", 0.2}}, "<test>");
  const Json s = ic->settings();
  EXPECT_EQ(s["accuracy"].get<float>(), 0.2f);
  EXPECT_EQ(s["secondary"], "path");
  EXPECT_EQ(s["weight"], "maxnorm");
}

}  // namespace
}  // namespace nearfar
