// The photon atlas: its barycentric texel grid, and its look-ups against PhotonMap::lookup.
#include "nearfar/gi/photon_atlas.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <random>
#include <set>

#include "nearfar/gi/direct_light.h"
#include "nearfar/math/sampler.h"
#include "nearfar/scene/scene.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::render_scene;
using testing::scene_from_json;

bool same(const PhotonEstimate& a, const PhotonEstimate& b) {
  return a.irradiance.x == b.irradiance.x && a.irradiance.y == b.irradiance.y &&
         a.irradiance.z == b.irradiance.z && a.radius == b.radius;
}

TEST(PhotonAtlas, TexelIndexAndCentreAreInverseAndCoverTheTriangle) {
  for (int n : {1, 2, 3, 7, 64, 2048}) {
    const uint32_t texels = uint32_t(n) * uint32_t(n);
    const uint32_t step = n > 64 ? 997 : 1;
    for (uint32_t i = 0; i < texels; i += step) {
      const Vec2f c = PhotonAtlas::texel_centre(n, i);
      ASSERT_GT(c.x, 0.0f);
      ASSERT_GT(c.y, 0.0f);
      ASSERT_LT(c.x + c.y, 1.0f);
      ASSERT_EQ(PhotonAtlas::texel_index(n, c.x, c.y), i) << "n " << n;
    }
    // Every point of the triangle falls in a texel whose centre is within a sub-triangle's
    // centroid-to-corner distance (sqrt(5)/3 / n in barycentric units), and every texel is hit.
    std::mt19937 rng{static_cast<uint32_t>(n)};
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::set<uint32_t> seen;
    const int samples = n <= 7 ? 20000 : 2000;
    for (int s = 0; s < samples; ++s) {
      float b1 = u(rng), b2 = u(rng);
      if (b1 + b2 > 1.0f) {
        b1 = 1.0f - b1;
        b2 = 1.0f - b2;
      }
      const uint32_t i = PhotonAtlas::texel_index(n, b1, b2);
      ASSERT_LT(i, texels);
      const Vec2f c = PhotonAtlas::texel_centre(n, i);
      ASSERT_LE(std::hypot(b1 - c.x, b2 - c.y), std::sqrt(5.0f) / 3.0f / float(n) + 1e-5f);
      seen.insert(i);
    }
    if (n <= 7) {
      EXPECT_EQ(seen.size(), size_t(texels)) << "n " << n;
    }
    // The corners and edges, and values just outside (rounding), stay inside the grid.
    for (auto [b1, b2] : {std::pair{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {0.5f, 0.5f}, {1.0f, 1e-7f},
                          {-1e-7f, 0.3f}, {0.6f, 0.400001f}, {NAN, 0.2f}})
      EXPECT_LT(PhotonAtlas::texel_index(n, b1, b2), texels);
  }
}

// A closed box with a small light under its ceiling, and a tessellated block on its floor: big
// triangles (many texels each) and small ones (one texel).
constexpr const char* kBox = R"({
  "camera": {"origin": [0, 1, 0.9], "target": [0, 1, 0], "fov": 70, "resolution": [16, 12]},
  "shapes": [{"type": "box", "inward": true, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
             {"type": "sphere", "radius": 0.3, "subdivisions": 4, "transform": {"translate": [0.2, 0.35, -0.1]}, "material": {"albedo": 0.6}},
             {"type": "rectangle", "emission": 8, "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]}]})";

struct BoxFixture {
  std::unique_ptr<Scene> scene = scene_from_json(kBox);
  PhotonMap map{*scene, [] {
                  PhotonMapSettings s;
                  s.photons = 40000;
                  return s;
                }(), nullptr};
};

// Random surface points the way rays make them (Scene::surface_point), with their facing normals.
std::vector<std::pair<SurfaceHit, Vec3f>> random_points(const Scene& scene, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::uniform_int_distribution<uint32_t> tri(0, uint32_t(scene.triangle_count() - 1));
  std::vector<std::pair<SurfaceHit, Vec3f>> points;
  for (int i = 0; i < count; ++i) {
    float b1 = u(rng), b2 = u(rng);
    if (b1 + b2 > 1.0f) {
      b1 = 1.0f - b1;
      b2 = 1.0f - b2;
    }
    const SurfaceHit hit = scene.surface_point(tri(rng), b1, b2);
    // The side the photons reach: towards the box's centre for the walls.
    const Vec3f ng = dot(hit.ng, Vec3f(0, 1, 0) - hit.p) >= 0 ? hit.ng : -hit.ng;
    points.push_back({hit, ng});
  }
  return points;
}

TEST(PhotonAtlas, TexelsHoldTheMapsAnswerAtTheirCentreAndAgreeWithItOnAverage) {
  BoxFixture f;
  ASSERT_GT(f.map.estimate_count(), 0u);
  const PhotonAtlas atlas(*f.scene, f.map, 0.25f);
  EXPECT_GT(atlas.texel_count(), f.scene->triangle_count());  // the walls have many texels
  EXPECT_EQ(atlas.triangles_in_atlas(), f.scene->triangle_count());
  double sum_atlas = 0, sum_map = 0;
  int identical = 0, on_walls = 0;
  const auto points = random_points(*f.scene, 20000, 7);
  for (const auto& [hit, ng] : points) {
    const PhotonEstimate a = atlas.lookup(hit, ng);
    const PhotonEstimate m = f.map.lookup(hit.p, ng);
    sum_atlas += a.irradiance.x;
    sum_map += m.irradiance.x;
    // On the box's walls (its 12 triangles come first) the map answers with the nearest
    // estimate; on the sphere most answers come from the photons around the point itself (no
    // estimate lies in its tangent plane), which vary continuously and are never identical.
    if (hit.triangle < 12) {
      ++on_walls;
      identical += same(a, m) ? 1 : 0;
    }
    // Asked again (now from memory), the same answer.
    ASSERT_TRUE(same(atlas.lookup(hit, ng), a));
  }
  // Texels are a quarter of the estimates' radius: most points on the walls read the estimate
  // nearest to them, and the mean irradiance is the map's.
  EXPECT_GT(identical, int(0.7 * double(on_walls))) << identical << " of " << on_walls;
  EXPECT_NEAR(sum_atlas / sum_map, 1.0, 0.01);
  EXPECT_GT(atlas.filled_texels(), 0u);
  EXPECT_LE(atlas.filled_texels(), atlas.texel_count());
}

TEST(PhotonAtlas, AnswersDoNotDependOnTheOrderOrThreadsOfLookUps) {
  BoxFixture f;
  const auto points = random_points(*f.scene, 20000, 11);
  const PhotonAtlas forward(*f.scene, f.map, 0.25f), parallel(*f.scene, f.map, 0.25f);
  std::vector<PhotonEstimate> a(points.size()), b(points.size());
  for (size_t i = 0; i < points.size(); ++i) a[i] = forward.lookup(points[i].first, points[i].second);
  // The other atlas fills its texels in parallel, in another order, each point asked from
  // both sides first (a texel caches whichever side comes first).
  tbb::parallel_for(size_t(0), points.size(), [&](size_t j) {
    const size_t i = points.size() - 1 - j;
    parallel.lookup(points[i].first, -points[i].second);
    b[i] = parallel.lookup(points[i].first, points[i].second);
  });
  for (size_t i = 0; i < points.size(); ++i) ASSERT_TRUE(same(a[i], b[i])) << i;
}

TEST(PhotonAtlas, BothSidesOfATexelAreCached) {
  BoxFixture f;
  const auto points = random_points(*f.scene, 4000, 13);
  const PhotonAtlas atlas(*f.scene, f.map, 0.25f), back_only(*f.scene, f.map, 0.25f);
  const size_t up_front = atlas.memory_bytes();
  std::vector<PhotonEstimate> front(points.size()), back(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    front[i] = atlas.lookup(points[i].first, points[i].second);
    back[i] = atlas.lookup(points[i].first, -points[i].second);  // the texel's second side
  }
  const size_t filled = atlas.filled_texels();
  EXPECT_GT(atlas.second_side_blocks(), 0u);
  EXPECT_EQ(atlas.memory_bytes(),
            up_front + atlas.second_side_blocks() * PhotonAtlas::kSecondSideBlock * 32);
  // Asked again, both sides come from memory: the same answers, nothing more filled.
  for (size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(same(atlas.lookup(points[i].first, points[i].second), front[i])) << i;
    ASSERT_TRUE(same(atlas.lookup(points[i].first, -points[i].second), back[i])) << i;
  }
  EXPECT_EQ(atlas.filled_texels(), filled);
  // A second side holds what a first slot would: an atlas asked for the back alone agrees.
  for (size_t i = 0; i < points.size(); ++i)
    ASSERT_TRUE(same(back_only.lookup(points[i].first, -points[i].second), back[i])) << i;
  EXPECT_GT(filled, back_only.filled_texels());
}

TEST(PhotonAtlas, HitsNotMadeByTheSceneGoToTheMap) {
  BoxFixture f;
  const PhotonAtlas atlas(*f.scene, f.map, 0.25f);
  SurfaceHit hand;  // barycentric left negative: `triangle` means nothing
  hand.p = Vec3f(0.3f, 0.0f, 0.2f);
  hand.ng = Vec3f(0, 1, 0);
  EXPECT_TRUE(same(atlas.lookup(hand, hand.ng), f.map.lookup(hand.p, hand.ng)));
}

// A sliver's strip grid: index and centre are inverse, every point lies within half a cell of its
// texel's centre along the longest edge, and across it within half a row plus what the
// triangle's sides rise over half a cell, and every cell is hit.
TEST(PhotonAtlas, StripTexelIndexAndCentreAreInverseAndCoverTheSliver) {
  struct Case {
    Vec3f p0, p1, p2;
    int n, rows;
  };
  // A needle, an obtuse sliver with its apex near one end, and one whose longest edge is p2-p0.
  for (const Case& k : {Case{{0, 0, 0}, {2, 0, 0}, {1, 0.001f, 0}, 40, 1},
                        Case{{0, 0, 0}, {1, 0.05f, 0.02f}, {0.05f, 0.1f, 0}, 10, 3},
                        Case{{3, 0, 1}, {1.5f, 0.3f, 1}, {0, 0, 1}, 12, 2}}) {
    const PhotonAtlas::Strips strips = PhotonAtlas::strips_of(k.p0, k.p1, k.p2);
    const Vec3f p[3] = {k.p0, k.p1, k.p2};
    const float along = length(p[strips.b] - p[strips.a]);
    ASSERT_GE(along, length(p[strips.c] - p[strips.a]));
    ASSERT_GE(along, length(p[strips.c] - p[strips.b]));
    const float height = length(cross(k.p1 - k.p0, k.p2 - k.p0)) / along;
    auto at = [&](Vec2f b) { return (1.0f - b.x - b.y) * k.p0 + b.x * k.p1 + b.y * k.p2; };
    const uint32_t texels = uint32_t(k.n * k.rows);
    float area_sum = 0;
    for (uint32_t i = 0; i < texels; ++i) {
      const Vec2f c = PhotonAtlas::texel_strip_centre(strips, k.n, k.rows, i);
      ASSERT_GT(c.x, 0.0f);
      ASSERT_GT(c.y, 0.0f);
      ASSERT_LT(c.x + c.y, 1.0f);
      ASSERT_EQ(PhotonAtlas::texel_strip_index(strips, k.n, k.rows, c.x, c.y), i);
    }
    for (int cell = 0; cell < k.n; ++cell)
      area_sum += PhotonAtlas::strip_area_fraction(strips, float(cell) / float(k.n), float(cell + 1) / float(k.n));
    EXPECT_NEAR(area_sum, 1.0f, 1e-5f);
    std::mt19937 rng{uint32_t(k.n)};
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::set<uint32_t> seen;
    std::vector<int> per_cell(k.n, 0);
    constexpr int kSamples = 20000;
    for (int s = 0; s < kSamples; ++s) {
      float b1 = u(rng), b2 = u(rng);
      if (b1 + b2 > 1.0f) {
        b1 = 1.0f - b1;
        b2 = 1.0f - b2;
      }
      const uint32_t i = PhotonAtlas::texel_strip_index(strips, k.n, k.rows, b1, b2);
      ASSERT_LT(i, texels);
      const Vec3f d = at({b1, b2}) - at(PhotonAtlas::texel_strip_centre(strips, k.n, k.rows, i));
      const Vec3f u_ab = (p[strips.b] - p[strips.a]) / along;
      ASSERT_LE(std::abs(dot(d, u_ab)), 0.5f * along / float(k.n) * 1.0001f + 1e-6f);
      const float rise = 0.5f / float(k.n) / std::min(strips.tc, 1.0f - strips.tc);
      ASSERT_LE(length(d - dot(d, u_ab) * u_ab), height * (0.5f / float(k.rows) + rise) * 1.0001f + 1e-6f);
      seen.insert(i);
      ++per_cell[i / k.rows];
    }
    EXPECT_EQ(seen.size(), size_t(texels));
    // The cells' area fractions are what uniform points find in them.
    for (int cell = 0; cell < k.n; ++cell) {
      const float f = PhotonAtlas::strip_area_fraction(strips, float(cell) / float(k.n), float(cell + 1) / float(k.n));
      EXPECT_NEAR(double(per_cell[cell]) / kSamples, f, 4.0 * std::sqrt(f / kSamples) + 1e-4);
    }
    // Corners, edges and values just outside stay inside the grid.
    for (auto [b1, b2] : {std::pair{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {0.5f, 0.5f}, {1.0f, 1e-7f},
                          {-1e-7f, 0.3f}, {0.6f, 0.400001f}, {NAN, 0.2f}})
      EXPECT_LT(PhotonAtlas::texel_strip_index(strips, k.n, k.rows, b1, b2), texels);
  }
}

// A 2 m x 1 mm sliver on the floor of a lit box gets strips: its hits read the map's answer at
// their texel's centre, which is within h of them, not a search at the hit.
TEST(PhotonAtlas, SliversGetStripTexels) {
  auto sliver = scene_from_json(R"({
    "camera": {"origin": [0, 1, 0.9], "target": [0, 1, 0], "resolution": [4, 4]},
    "shapes": [{"type": "box", "inward": true, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
               {"type": "triangles", "positions": [-1, 0.01, 0, 1, 0.01, 0, 1, 0.01, -0.001], "indices": [0, 1, 2]},
               {"type": "rectangle", "emission": 8, "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]}]})");
  PhotonMapSettings s;
  s.photons = 20000;
  const PhotonMap map(*sliver, s, nullptr);
  const PhotonAtlas sliver_atlas(*sliver, map, 0.25f, /*direct_samples=*/4, /*seed=*/3);
  EXPECT_EQ(sliver_atlas.triangles_in_atlas(), sliver->triangle_count());
  uint32_t sliver_triangle = 0;
  for (uint32_t t = 0; t < sliver->triangle_count(); ++t)
    if (std::abs(sliver->surface_point(t, 0.3f, 0.3f).p.y - 0.01f) < 1e-4f) sliver_triangle = t;
  ASSERT_TRUE(sliver_atlas.has_strips(sliver_triangle));
  const float h = 0.25f * map.median_estimate_radius();
  EXPECT_EQ(sliver_atlas.texels_on(sliver_triangle), uint32_t(std::ceil(std::hypot(2.0f, 0.001f) / h)));
  RayCounters rays;
  for (float b1 : {0.05f, 0.2f, 0.5f, 0.9f}) {
    const SurfaceHit hit = sliver->surface_point(sliver_triangle, b1, 0.05f);
    const Vec3f up = hit.ng.y > 0 ? hit.ng : -hit.ng;
    const Vec2f c = sliver_atlas.texel_centre_at(sliver_triangle, hit.barycentric);
    const Vec3f centre = sliver->surface_point(sliver_triangle, c.x, c.y).p;
    EXPECT_LE(length(centre - hit.p), h);
    const AtlasAnswer a = sliver_atlas.lookup(hit, up, rays);
    EXPECT_TRUE(same(a.estimate, map.lookup(centre, up)));
    EXPECT_TRUE(a.has_direct);
    EXPECT_GT(a.direct.x, 0.0f);
  }
  // The other triangles keep square grids.
  EXPECT_FALSE(sliver_atlas.has_strips(0));
}

// Direct light per texel (direct=texel): a texel holds the direct light at its centre from up
// to `direct_samples` light samples (fewer for small texels), the same within their noise as a
// converged estimate there (4096 samples, other streams). The points include the floor's texels
// in the sphere's shadow.
TEST(PhotonAtlas, TexelsHoldTheDirectLightAtTheirCentre) {
  BoxFixture f;
  const PhotonAtlas atlas(*f.scene, f.map, 0.25f, /*direct_samples=*/64, /*seed=*/5);
  const PhotonAtlas plain(*f.scene, f.map, 0.25f);
  ASSERT_EQ(atlas.texel_count(), plain.texel_count());  // the same grid
  EXPECT_EQ(atlas.memory_bytes(), plain.memory_bytes());  // one 32-byte slot per texel either way
  RayCounters rays, converged_rays;
  double sum_texel = 0, sum_converged = 0, worst = 0;
  int shadowed = 0;
  for (const auto& [hit, ng] : random_points(*f.scene, 300, 3)) {
    const AtlasAnswer a = atlas.lookup(hit, ng, rays);
    ASSERT_TRUE(a.has_direct);
    EXPECT_TRUE(same(a.estimate, plain.lookup(hit, ng)));  // the estimate is unchanged
    EXPECT_FALSE(plain.lookup(hit, ng, rays).has_direct);
    ASSERT_EQ(atlas.lookup(hit, ng, rays).direct.x, a.direct.x);  // from memory now
    ASSERT_GE(atlas.texels_on(hit.triangle), 1u);
    const Vec2f c = atlas.texel_centre_at(hit.triangle, hit.barycentric);
    const SurfaceHit centre = f.scene->surface_point(hit.triangle, c.x, c.y);
    const auto [ns, ngs] = centre.facing(ng);
    double converged = 0;
    constexpr int kConverged = 4096;
    for (int s = 0; s < kConverged; ++s) {
      Sampler sampler(77, hit.triangle, 1, uint32_t(s));
      converged += sample_direct_light(*f.scene, centre, ns, ngs, Rgb(1.0f), sampler, converged_rays, false).x;
    }
    converged /= kConverged;
    sum_texel += a.direct.x;
    sum_converged += converged;
    shadowed += converged == 0.0 ? 1 : 0;
    EXPECT_EQ(a.direct.x == 0.0f, converged == 0.0) << "texel " << a.direct.x << " converged " << converged;
    worst = std::max(worst, std::abs(a.direct.x - converged) / std::max(converged, 1e-3));
  }
  std::printf("texel direct: %d of 300 shadowed, sum ratio %.4f, worst %.3f\n", shadowed, sum_texel / sum_converged, worst);
  EXPECT_GT(shadowed, 0);  // backs of the sphere, its shadow
  EXPECT_NEAR(sum_texel / sum_converged, 1.0, 0.02);
  EXPECT_LT(worst, 0.25);
  EXPECT_GT(rays.shadow, 0u);
}

// A texel's direct light from a sun disk and a sky: each of its samples is a light sample plus a
// cosine ray towards the sky MIS-combined with it (sample_direct_light_for_gather), not a light
// sample alone. Light samples are shared out by power, so under a bright sun few of them go to
// the sky, and a texel froze that noise into every gather ray that read it. A floor beside a
// wall: with up to 8 samples per texel (fewer for a texel below full size) the texels agree with
// a converged estimate at their centres (4096 light samples, other streams) on average, and
// scatter less about it than 16 light samples alone (the estimator and count texels had before,
// at about the same shadow rays).
TEST(PhotonAtlas, TexelsReadTheSkyWithLightAndCosineSamples) {
  const auto scene = scene_from_json(R"({
    "camera": {"origin": [0, 5, 5], "target": [0, 0, 0], "resolution": [4, 4]},
    "shapes": [{"type": "triangles", "positions": [-2,0,-2, 2,0,-2, 2,0,2, -2,0,2, 2,2,-2, 2,2,2],
                "indices": [0, 3, 2, 0, 2, 1, 1, 2, 5, 1, 5, 4], "material": {"albedo": 0.5}}],
    "lights": [{"type": "directional", "direction": [0.6, -1, 0.2], "irradiance": 3, "angular_diameter": 0.53}],
    "environment": {"radiance": 0.2}})");
  PhotonMapSettings settings;
  settings.photons = 4000;
  const PhotonMap map(*scene, settings, nullptr);
  constexpr int kSamples = 8;
  const PhotonAtlas atlas(*scene, map, 0.25f, kSamples, /*seed=*/9);
  RayCounters rays;
  double mis_error2 = 0, light_error2 = 0, mis_sum = 0, converged_sum = 0;
  int texels = 0;
  for (const auto& [hit, unused] : random_points(*scene, 300, 4)) {
    if (hit.triangle >= 2) continue;  // the floor's
    const Vec3f ng(0, 1, 0);
    const AtlasAnswer a = atlas.lookup(hit, ng, rays);
    ASSERT_TRUE(a.has_direct);
    const Vec2f c = atlas.texel_centre_at(hit.triangle, hit.barycentric);
    const SurfaceHit centre = scene->surface_point(hit.triangle, c.x, c.y);
    const auto [ns, ngs] = centre.facing(ng);
    auto light_samples = [&](int count, uint32_t stream) {
      double sum = 0;
      for (int s = 0; s < count; ++s) {
        Sampler sampler(stream, uint32_t(texels), 3, uint32_t(s));
        sum += sample_direct_light(*scene, centre, ns, ngs, Rgb(1.0f), sampler, rays, false).x;
      }
      return sum / count;
    };
    const double converged = light_samples(4096, 77), light = light_samples(2 * kSamples, 78);
    mis_error2 += (a.direct.x - converged) * (a.direct.x - converged);
    light_error2 += (light - converged) * (light - converged);
    mis_sum += a.direct.x;
    converged_sum += converged;
    ++texels;
  }
  ASSERT_GT(texels, 100);
  const double mean = converged_sum / texels;
  const double mis_rms = std::sqrt(mis_error2 / texels) / mean, light_rms = std::sqrt(light_error2 / texels) / mean;
  std::printf("sun and sky per texel (mean %.4f): MIS rms %.4f, 16 light samples alone %.4f, mean ratio %.4f\n",
              mean, mis_rms, light_rms, mis_sum / converged_sum);
  EXPECT_NEAR(mis_sum / converged_sum, 1.0, 0.03);  // ~150 texels of ~11% rms each
  EXPECT_LT(mis_rms * 1.2, light_rms);
}

// With direct light too, the answers do not depend on the order or threads of look-ups.
TEST(PhotonAtlas, CachedDirectLightDoesNotDependOnTheOrderOrThreads) {
  BoxFixture f;
  const auto points = random_points(*f.scene, 5000, 13);
  const PhotonAtlas forward(*f.scene, f.map, 0.25f, 4, 9), parallel(*f.scene, f.map, 0.25f, 4, 9);
  std::vector<AtlasAnswer> a(points.size()), b(points.size());
  RayCounters rays;
  for (size_t i = 0; i < points.size(); ++i) a[i] = forward.lookup(points[i].first, points[i].second, rays);
  tbb::parallel_for(size_t(0), points.size(), [&](size_t j) {
    const size_t i = points.size() - 1 - j;
    RayCounters local;
    parallel.lookup(points[i].first, -points[i].second, local);
    b[i] = parallel.lookup(points[i].first, points[i].second, local);
  });
  for (size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(same(a[i].estimate, b[i].estimate)) << i;
    ASSERT_EQ(a[i].direct.x, b[i].direct.x) << i;
    ASSERT_EQ(a[i].direct.z, b[i].direct.z) << i;
  }
}

// Whole images: a gather through the atlas against the same gather searching the tree at each
// hit; the same map, so any difference is the atlas's resampling of the estimates.
TEST(PhotonAtlas, GatherImageMatchesTheNearestEstimateLookUp) {
  auto scene = scene_from_json(kBox);
  const Json params{{"photons", 40000}, {"rays", 64}, {"photon_continue", 0}};
  Json nearest = params;
  nearest["photon_lookup"] = "nearest";
  const auto a = render_scene(*scene, "gather", params, 2, 1, 3);
  const auto b = render_scene(*scene, "gather", nearest, 2, 1, 3);
  EXPECT_LT(testing::relative_mse(a.image, b.image), 2e-3);
  EXPECT_NEAR(testing::mean_of(a.image) / testing::mean_of(b.image), 1.0, 0.01);
}

// direct=texel against direct=exact in whole images, on 3x3 block averages (the gathers' own
// noise drops ninefold; what stays is the texels' bias: shadow edges moved by up to a texel at
// hits farther than the estimate's radius).
TEST(PhotonAtlas, GatherWithTexelDirectLightMatchesExactDirectLight) {
  auto scene = scene_from_json(kBox);
  const Json params{{"photons", 40000}, {"rays", 256}};
  Json texel = params;
  texel["direct"] = "texel";
  const auto a = render_scene(*scene, "gather", params, 2, 1, 3);
  const auto b = render_scene(*scene, "gather", texel, 2, 1, 3);
  const double err = testing::relative_mse(testing::block_average(b.image), testing::block_average(a.image));
  std::printf("direct=texel vs exact, 3x3 blocks: relMSE %.3g, mean ratio %.4f\n", err,
              testing::mean_of(b.image) / testing::mean_of(a.image));
  EXPECT_LT(err, 2e-3);
  EXPECT_NEAR(testing::mean_of(b.image) / testing::mean_of(a.image), 1.0, 0.01);
}

}  // namespace
}  // namespace nearfar
