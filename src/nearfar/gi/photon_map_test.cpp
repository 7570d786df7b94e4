// The photon map and the brute-force gather against analytic answers and the path tracer.
#include "nearfar/gi/photon_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/stats.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::block_average;
using testing::channel_stats;
using testing::render_scene;
using testing::mean_of;
using testing::relative_mse;
using testing::scene_from_json;

// A plane under a directional light at 60 degrees from the normal: E = E_perp cos(60) = E/2.
// With direct light stored, the map's irradiance must match away from the plane's edges.
TEST(PhotonMap, PlaneUnderDirectionalLightHasAnalyticIrradiance) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 4}, "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0, 0.8660254, -0.5], "irradiance": [2, 4, 6]}]})");
  PhotonMapSettings settings;
  settings.photons = 200000;
  settings.k = 100;
  settings.store_direct = true;
  const PhotonMap map(*scene, settings, nullptr);
  ASSERT_GT(map.photon_count(), 0u);
  // Every photon that hits stores once (no second bounce: nothing else in the scene).
  double sum = 0, sum2 = 0;
  int n = 0;
  for (float x = -2.5f; x <= 2.5f; x += 0.5f) {
    for (float y = -2.5f; y <= 2.5f; y += 0.5f) {
      const Rgb e = map.irradiance({x, y, 0}, {0, 0, 1});
      EXPECT_NEAR(e.y / e.x, 2.0, 1e-3);  // colour is carried exactly
      EXPECT_NEAR(e.x, 1.0, 0.25) << x << "," << y;  // one k-NN estimate: ~1/sqrt(k) noise
      sum += e.x;
      sum2 += e.x * e.x;
      ++n;
    }
  }
  // The mean over many estimates is much tighter: within 3% of E cos(theta) = 1.
  EXPECT_NEAR(sum / n, 1.0, 0.03);
  // The back side of the plane received nothing.
  EXPECT_EQ(map.irradiance({0, 0, 0}, {0, 0, -1}).x, 0.0f);
}

// The covered share's factor: 1 where the count's noise could explain the shortfall, the share
// itself well below, linear (and continuous) in between, and never below one point's worth.
TEST(PhotonMap, CoveredShareFactorIsBoundedByOnePointsWorth) {
  for (const float m : {1.0f, 4.0f, 19.0f, 128.0f, 1000.0f}) {
    const float sd = 1.0f / std::sqrt(m), lo = 1 - 4 * sd, hi = 1 - sd;
    float previous = covered_share_factor(0, m);
    for (float c = 0; c <= 1.5f; c += 1e-4f) {
      const float g = covered_share_factor(c, m);
      ASSERT_GE(g, 1.0f / m - 1e-7f) << m << " " << c;
      ASSERT_LE(g, 1.0f) << m << " " << c;
      ASSERT_GE(g, previous - 1e-6f) << m << " " << c;  // monotone, so continuous up to its steps
      ASSERT_LE(g - previous, 2e-3f) << m << " " << c;  // no jump
      if (c >= hi) {
        ASSERT_EQ(g, 1.0f);
      } else if (c <= lo && c >= 1.0f / m) {
        ASSERT_FLOAT_EQ(g, c);
      }
      previous = g;
    }
  }
  // The outlier that asked for the floor: 0.02% of a 19-point disc reads one point, 1/19.
  EXPECT_FLOAT_EQ(covered_share_factor(0.00018f, 19.16f), 1.0f / 19.16f);
}

// The same plane at its edge. Jensen's estimate divides by pi r^2, but half of the disc around
// a point on the edge holds no surface: it reads 0.57 there. Divided by the surface the disc
// covers (the default) it reads the interior's value; and the k-th photon, on the disc's edge,
// at half weight takes the k-NN estimate's bright bias (about 0.6/k here) away in the interior.
TEST(PhotonMap, EstimatesAtAnEdgeDivideByTheSurfaceTheyCover) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "rectangle", "transform": {"scale": 4}, "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0, 0.8660254, -0.5], "irradiance": [2, 4, 6]}]})");
  auto means = [&](bool surface_area, float last_weight) {
    PhotonMapSettings settings;
    settings.photons = 100000;
    settings.store_direct = true;
    settings.surface_area = surface_area;
    settings.last_weight = last_weight;
    const PhotonMap map(*scene, settings, nullptr);
    double interior = 0, edge = 0;
    int ni = 0, ne = 0;
    for (float x = -2.5f; x <= 2.5f; x += 0.05f) {
      for (float y = -2.5f; y <= 2.5f; y += 0.05f, ++ni) interior += map.irradiance({x, y, 0}, {0, 0, 1}).x;
    }
    for (float x = -3.5f; x <= 3.5f; x += 0.05f, ++ne) edge += map.irradiance({x, 3.99f, 0}, {0, 0, 1}).x;
    return std::pair{interior / ni, edge / ne};
  };
  const auto [disc_interior, disc_edge] = means(false, 1.0f);
  const auto [interior, edge] = means(true, 0.5f);
  std::printf("plane, k = 50: pi r^2 and full k-th photon: interior %.4f edge %.4f; defaults: %.4f, %.4f\n",
              disc_interior, disc_edge, interior, edge);
  // Measured: 1.0121, 0.5727; 1.0020, 1.0069.
  EXPECT_NEAR(disc_edge, 0.57, 0.05);
  EXPECT_GT(disc_interior, 1.006);
  EXPECT_NEAR(interior, 1.0, 0.005);
  EXPECT_NEAR(edge, 1.0, 0.02);
}

TEST(PhotonMap, IsTheSameAtAnyThreadCount) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 1, 0.9], "target": [0, 1, 0], "fov": 70, "resolution": [16, 12]},
    "shapes": [{"type": "box", "inward": true, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
               {"type": "rectangle", "emission": 8, "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]}]})");
  const Json params{{"photons", 20000}, {"rays", 8}};
  const auto one = render_scene(*scene, "gather", params, 2, 1, 5);
  const auto two = render_scene(*scene, "gather", params, 2, 2, 5);
  EXPECT_EQ(0, std::memcmp(one.image.pixels.data(), two.image.pixels.data(), one.image.pixels.size() * sizeof(float)));
}

// The precompute's searches (photons in leaf order, each search bounded by its neighbour's
// radius) give exactly what the plain k-NN search gives at the same photon, bit for bit.
TEST(PhotonMap, PrecomputedEstimatesAreTheDirectOnes) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 1, 0.9], "target": [0, 1, 0], "fov": 70, "resolution": [16, 12]},
    "shapes": [{"type": "box", "inward": true, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
               {"type": "sphere", "transform": [{"scale": 0.3}, {"translate": [0.2, 0.3, -0.1]}], "material": {"albedo": 0.5}},
               {"type": "rectangle", "emission": 8, "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]}]})");
  for (const int k : {1, 16, 50}) {
    PhotonMapSettings settings;
    settings.photons = 30000;
    settings.k = k;
    settings.precompute_fraction = 1;
    const PhotonMap map(*scene, settings, nullptr);
    ASSERT_EQ(map.estimate_count(), map.photon_count());
    for (size_t e = 0; e < map.estimate_count(); ++e) {
      const PhotonEstimate direct =
          map.precompute_estimate_at(map.estimate_position(e), map.estimate_normal(e));
      const PhotonEstimate stored = map.precomputed_estimate(e);
      ASSERT_EQ(direct.radius, stored.radius) << "k " << k << " estimate " << e;
      ASSERT_EQ(direct.irradiance.x, stored.irradiance.x) << "k " << k << " estimate " << e;
      ASSERT_EQ(direct.irradiance.z, stored.irradiance.z) << "k " << k << " estimate " << e;
    }
  }
}

// A look-up with no compatible estimate near computes one from the photons, its first search
// bounded by what the estimates it saw imply (photon_bound2): exactly the unbounded answer.
TEST(PhotonMap, LookUpsWithoutACompatibleEstimateAreTheDirectOnes) {
  auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 1, 0.9], "target": [0, 1, 0], "fov": 70, "resolution": [16, 12]},
    "shapes": [{"type": "box", "inward": true, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
               {"type": "sphere", "radius": 0.3, "subdivisions": 4, "transform": {"translate": [0.2, 0.35, -0.1]}, "material": {"albedo": 0.5}},
               {"type": "rectangle", "emission": 8, "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]}]})");
  PhotonMapSettings settings;
  settings.photons = 30000;
  const PhotonMap map(*scene, settings, nullptr);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::uniform_int_distribution<uint32_t> tri(0, uint32_t(scene->triangle_count() - 1));
  int direct = 0;
  for (int i = 0; i < 4000; ++i) {
    float b1 = u(rng), b2 = u(rng);
    if (b1 + b2 > 1.0f) {
      b1 = 1.0f - b1;
      b2 = 1.0f - b2;
    }
    const SurfaceHit hit = scene->surface_point(tri(rng), b1, b2);
    const Vec3f n = dot(hit.ng, Vec3f(0, 1, 0) - hit.p) >= 0 ? hit.ng : -hit.ng;  // the lit side
    const PhotonEstimate looked_up = map.lookup(hit.p, n);
    bool stored = false;
    for (size_t e = 0; e < map.estimate_count() && !stored; ++e) {
      const PhotonEstimate s = map.precomputed_estimate(e);
      stored = s.radius == looked_up.radius && s.irradiance.x == looked_up.irradiance.x;
    }
    if (stored) continue;
    ++direct;
    const PhotonEstimate fresh = map.estimate_from_photons(hit.p, n);
    ASSERT_EQ(fresh.radius, looked_up.radius) << i;
    ASSERT_EQ(fresh.irradiance.x, looked_up.irradiance.x) << i;
    ASSERT_EQ(fresh.irradiance.z, looked_up.irradiance.z) << i;
  }
  EXPECT_GT(direct, 100);  // the sphere's points, mostly
}

const std::string kCornell = testing::cornell_box_json(24, 18);


// gather with secondary=path estimates the same integral as path: image means agree within noise.
TEST(Gather, WithPathSecondaryMatchesPathTracing) {
  auto scene = scene_from_json(kCornell);
  const auto path = render_scene(*scene, "path", Json::object(), 256);
  const auto gather = render_scene(*scene, "gather", Json{{"rays", 32}, {"secondary", "path"}}, 8);
  for (int c = 0; c < 3; ++c) {
    const auto p = channel_stats(path.image, c), g = channel_stats(gather.image, c);
    const double se = std::sqrt(p.standard_error * p.standard_error + g.standard_error * g.standard_error);
    // The pixel spread is mostly the image's own structure, so 4 standard errors is generous
    // for noise and tight for any systematic difference (a double-counted emitter is ~30%).
    EXPECT_NEAR(g.mean, p.mean, 4 * se + 0.005 * p.mean) << "channel " << c;
  }
  EXPECT_LT(relative_mse(gather.image, path.image), 0.01);
}

// gather with secondary=photon is biased by density estimation. Budget vs a converged path
// image, on 3x3 block averages (so that the gather's own noise does not hide the bias): 0.2%
// relative MSE with 100k stored photons, and the error shrinks as photons grow. The map's own
// bias: Jensen's continuation of near hits off (photon_continue=0).
TEST(Gather, PhotonSecondaryBiasShrinksWithPhotonCount) {
  auto scene = scene_from_json(kCornell);
  const auto reference = render_scene(*scene, "path", Json::object(), 4096);
  const Json few{{"rays", 64}, {"photons", 1000}, {"photon_k", 50}, {"photon_continue", 0}};
  const Json many{{"rays", 64}, {"photons", 100000}, {"photon_k", 50}, {"photon_continue", 0}};
  const auto coarse = render_scene(*scene, "gather", few, 16);
  const auto fine = render_scene(*scene, "gather", many, 16);
  const Image ref = block_average(reference.image);
  const double err_coarse = relative_mse(block_average(coarse.image), ref);
  const double err_fine = relative_mse(block_average(fine.image), ref);
  std::printf("photon gather relMSE (3x3 blocks): 1k photons %.5f, 100k photons %.5f\n", err_coarse, err_fine);
  EXPECT_LT(err_fine, 0.002);
  EXPECT_LT(err_fine, err_coarse);
  EXPECT_NEAR(mean_of(fine.image), mean_of(reference.image), 0.02 * mean_of(reference.image));
}

// Jensen's rule continues gather hits nearer than photon_continue x the estimate's radius as a
// path (exact direct light + one cosine bounce reading the source again). With every hit
// continued (a huge factor) for up to 12 bounces, the photon source is a path tracer that reads
// the map only after the 12th bounce (0.8^12 = 7% of the light there at most): a 300-photon map,
// far too coarse on its own, then gives the path image on 3x3 block averages, for both direct
// modes. The default (factor 1, one bounce) must not be worse than the map alone.
TEST(Gather, PhotonContinuationOfNearHitsRemovesTheMapsBias) {
  auto scene = scene_from_json(kCornell);
  const auto reference = render_scene(*scene, "path", Json::object(), 4096);
  const Image ref = block_average(reference.image);
  auto error = [&](Json params) {
    params["rays"] = 32;
    params["photons"] = 300;
    const auto r = render_scene(*scene, "gather", params, 8);
    return relative_mse(block_average(r.image), ref);
  };
  const double map_only = error(Json{{"photon_continue", 0}});
  const double map_only_disc = error(Json{{"photon_continue", 0}, {"photon_area", "disc"}, {"photon_last_weight", 1}});
  const double continued = error(Json{{"photon_continue", 1e6}, {"photon_continue_bounces", 12}});
  const double continued_photon_direct =
      error(Json{{"photon_continue", 1e6}, {"photon_continue_bounces", 12}, {"direct", "photon"}});
  const double by_default = error(Json::object());
  const double path_source = error(Json{{"secondary", "path"}});
  std::printf("300-photon gather relMSE (3x3 blocks): map %.5f (pi r^2 estimates %.5f), default continuation "
              "%.5f, all hits continued %.5f (direct=photon %.5f), secondary=path %.5f\n",
              map_only, map_only_disc, by_default, continued, continued_photon_direct, path_source);
  // Measured: map 0.00042 (estimates over pi r^2: 0.00148), default 0.00027, all continued
  // 0.00005 (both modes), path 0.00006. The coarse map's radius is a large part of the box, and
  // dividing by the surface each estimate covers takes 72% of its error away (photon_map.h).
  EXPECT_GT(map_only_disc, 0.0008);  // the coarse map alone is visibly wrong
  EXPECT_LT(map_only, 0.5 * map_only_disc);
  EXPECT_GT(map_only, 0.0002);
  EXPECT_LT(continued, 0.25 * map_only);
  EXPECT_LT(continued_photon_direct, 0.25 * map_only);
  EXPECT_LT(continued, 2.0 * path_source + 0.0001);
  EXPECT_LT(by_default, map_only);
}

// hit.t = 0 is no gather ray (Scene::surface_point, photon_view): the source reads the map and
// traces no continuation ray, whatever photon_continue says; a hit 1 mm from its gather point in
// the same set-up is continued (a closest-hit ray more).
TEST(Gather, PhotonSourceContinuesOnlyGatherHitsNearerThanTheRadius) {
  auto scene = scene_from_json(kCornell);
  const ImageSampling sampling(scene->camera(), 7, std::nullopt, FilterType::kBox, 0.5f);
  Stats stats;
  PrepareContext context{sampling, nullptr, stats};
  PhotonMapSettings photons;
  photons.photons = 20000;
  PhotonSecondary continuing(photons, /*exact_direct=*/true, /*continue_factor=*/1e6f, 1);
  PhotonSecondary map_only(photons, /*exact_direct=*/true, /*continue_factor=*/0, 1);
  continuing.prepare(*scene, context);
  map_only.prepare(*scene, context);
  SurfaceHit hit = scene->surface_point(0, 0.3f, 0.3f);  // the floor, t = 0
  const Vec3f wo = hit.ng;
  RayCounters a, b;
  Sampler sa(1, 2, 3, 4), sb(1, 2, 3, 4);
  const Rgb la = continuing.outgoing(hit, wo, *scene, sa, a, false);
  const Rgb lb = map_only.outgoing(hit, wo, *scene, sb, b, false);
  EXPECT_EQ(a.closest, 0u);
  EXPECT_EQ(std::memcmp(&la, &lb, sizeof la), 0);
  hit.t = 1e-3f;
  RayCounters c;
  Sampler sc(1, 2, 3, 4);
  (void)continuing.outgoing(hit, wo, *scene, sc, c, false);
  EXPECT_EQ(c.closest, 1u);
  // The map's estimates carry their radius: positive where photons are.
  EXPECT_GT(map_only.map()->lookup(hit.p, hit.ng).radius, 0.0f);
}

TEST(PhotonView, ShowsEmittersAndLitSurfaces) {
  auto scene = scene_from_json(kCornell);
  const auto view = render_scene(*scene, "photon_view", Json{{"photons", 50000}}, 1);
  const auto reference = render_scene(*scene, "path", Json::object(), 256);
  // The map's radiance is the same quantity as the path tracer's, up to density-estimation
  // bias: the image means agree within 5%.
  EXPECT_NEAR(mean_of(view.image), mean_of(reference.image), 0.05 * mean_of(reference.image));
}

TEST(Gather, UnknownParametersAndBadCombinationsAreErrors) {
  EXPECT_THROW(make_integrator("gather", Json{{"secondary", "radiosity"}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("gather", Json{{"secondary", "path"}, {"direct", "photon"}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("gather", Json{{"secondary", "path"}, {"direct", "texel"}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("gather", Json{{"direct", "texel"}, {"photon_lookup", "nearest"}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("gather", Json{{"direct", "texel"}, {"direct_texel_samples", 0}}, "<test>"), Error);
  // Without the atlas, the default direct light (texel) falls back to exact.
  EXPECT_NO_THROW(make_integrator("gather", Json{{"photon_lookup", "nearest"}}, "<test>"));
  EXPECT_THROW(make_integrator("gather", Json{{"rayz", 3}}, "<test>"), Error);
  EXPECT_THROW(make_integrator("photon_view", Json{{"secondary", "path"}}, "<test>"), Error);
}

}  // namespace
}  // namespace nearfar
