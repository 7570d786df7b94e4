// The guards between integrators and the film: a non-finite sample and a sample that needed a
// refused (non-finite) ray are left out of their pixel and counted; the pixel stays finite and is
// the mean of the other samples; Embree never sees the bad ray (the process would abort).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/registry.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/stats.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Radiance 1 everywhere, except along camera rays through pixel `target_direction_` (the samples
// of one pixel): NaN (`mode` 0), or a finite value computed from a ray with a NaN direction
// (`mode` 1) or an origin at 1e30 (`mode` 2), both of which the scene refuses.
class InjectingIntegrator final : public Integrator {
 public:
  explicit InjectingIntegrator(int mode) : mode_(mode) {}
  std::string name() const override { return "injecting"; }
  Json settings() const override { return Json::object(); }
  Rgb radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays, FirstHit* first) const override {
    (void)sampler;
    if (first) *first = FirstHit{true, Rgb(0.5f), Vec3f(0, 0, 1), 1.0f};
    // Neighbouring pixels' rays differ by ~0.2 here; one pixel's samples by ~2e-5.
    const bool target = std::fabs(ray.direction.x - target_direction_.x) < 1e-3f &&
                        std::fabs(ray.direction.y - target_direction_.y) < 1e-3f;
    if (!target) return Rgb(1.0f);
    if (mode_ == 0) return Rgb(kNaN);
    Ray bad = ray;
    if (mode_ == 1) bad.direction = Vec3f(kNaN, 0, 1);
    else bad.origin = Vec3f(1e30f, 0, 0);
    SurfaceHit hit;
    scene.intersect(bad, &hit, rays);
    scene.occluded(bad, rays);
    return Rgb(1.0f);  // finite, but computed from refused rays
  }
  Vec3f target_direction_;

 private:
  int mode_;
};

// An integrator does not know the pixel, so the test marks pixel (1, 2) by its camera ray: with a
// box filter of radius 1e-4 every sample of a pixel has (almost) its centre ray.
TEST(RenderGuard, DropsInjectedSamplesAndCountsThem) {
  const auto scene = testing::scene_from_json(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [4, 4]},
    "shapes": [{"type": "rectangle"}], "lights": [{"type": "point", "position": [0, 0, 3]}]})");
  for (int mode : {0, 1, 2}) {
    InjectingIntegrator integrator(mode);
    integrator.target_direction_ = scene->camera().generate_ray({1.5f, 2.5f}).direction;
    RenderSettings settings;
    settings.spp = 4;
    settings.filter_radius = 1e-4f;
    settings.threads = 2;
    const RenderResult r = render(*scene, integrator, settings, RenderControl{});
    const Json& c = r.stats["counters"];
    EXPECT_EQ(c["samples.dropped"].get<double>(), 4) << mode;
    EXPECT_EQ(c["rays.refused"].get<double>(), mode == 0 ? 0 : 8) << mode;  // intersect + occluded per sample
    EXPECT_TRUE(r.stats.contains("warnings")) << mode;
    // All samples of the pixel dropped: it is 0, finite; every other pixel is exactly 1.
    EXPECT_EQ(r.image.at(1, 2, 0), 0.0f) << mode;
    EXPECT_EQ(r.image.at(2, 2, 0), 1.0f) << mode;
    for (float v : r.image.pixels) EXPECT_TRUE(std::isfinite(v));
  }
}

// One bad sample among several: the pixel is the mean of the others (weight left out too).
class OneBadSample final : public Integrator {
 public:
  std::string name() const override { return "one_bad_sample"; }
  Json settings() const override { return Json::object(); }
  Rgb radiance(const Ray&, const Scene&, Sampler& sampler, RayCounters&, FirstHit*) const override {
    // The sampler's next value is a function of (seed, pixel, sample): values below 0.3 are NaN.
    const float u = sampler.get_1d();
    return u < 0.3f ? Rgb(kNaN) : Rgb(2.0f);
  }
};

TEST(RenderGuard, APixelIsTheMeanOfItsFiniteSamples) {
  const auto scene = testing::scene_from_json(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "rectangle"}]})");
  OneBadSample integrator;
  RenderSettings settings;
  settings.spp = 16;
  const RenderResult r = render(*scene, integrator, settings, RenderControl{});
  const double dropped = r.stats["counters"]["samples.dropped"].get<double>();
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, 64 * 16);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const float v = r.image.at(x, y, 0);
      EXPECT_TRUE(v == 2.0f || v == 0.0f) << x << "," << y << ": " << v;  // 0 only when all 16 were NaN
    }
}

TEST(RenderGuard, ValidRaysAreTracedAndCountNothing) {
  const auto scene = testing::scene_from_json(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [8, 8]},
    "shapes": [{"type": "rectangle"}], "lights": [{"type": "point", "position": [0, 0, 3]}]})");
  const RenderResult r = testing::render_scene(*scene, "path", Json::object(), 4);
  EXPECT_EQ(r.stats["counters"]["rays.refused"].get<double>(), 0);
  EXPECT_EQ(r.stats["counters"]["samples.dropped"].get<double>(), 0);
  EXPECT_FALSE(r.stats.contains("warnings"));
  // Embree's own bound is what the guard says: a ray just inside it is traced (Embree would abort
  // the process otherwise), one just outside is refused.
  RayCounters counters;
  SurfaceHit hit;
  Ray inside{{1.8e18f, 0, 5}, {-1, 0, 0}};
  scene->intersect(inside, &hit, counters);
  scene->occluded(inside, counters);
  inside = Ray{{0, 0, 5}, {0, 1.8e18f, -1.8e18f}};
  scene->intersect(inside, &hit, counters);
  EXPECT_EQ(counters.refused, 0u);
  EXPECT_EQ(counters.closest, 2u);
  Ray outside{{1.9e18f, 0, 5}, {-1, 0, 0}};
  EXPECT_FALSE(scene->intersect(outside, &hit, counters));
  EXPECT_TRUE(scene->occluded(outside, counters));
  EXPECT_EQ(counters.refused, 2u);
  EXPECT_EQ(scene->refused_rays(), 2u);
  // The guard's predicate itself.
  Ray ray{{0, 0, 0}, {0, 0, 1}};
  EXPECT_TRUE(ray_is_traceable(ray));
  ray.origin.x = 1.8e18f;
  EXPECT_TRUE(ray_is_traceable(ray));
  ray.origin.x = 1.9e18f;
  EXPECT_FALSE(ray_is_traceable(ray));
  ray.origin.x = 0;
  ray.tfar = kNaN;
  EXPECT_FALSE(ray_is_traceable(ray));
}

}  // namespace
}  // namespace nearfar

namespace nearfar {
namespace {

// A 16384 x 16384 image with AOVs needs 10.7 GB for the film alone (40 bytes a pixel), plus 81
// bytes a pixel for the radiance cache's shading points: refused before prepare() allocates.
TEST(RenderMemory, AHugeFilmIsRefusedBeforeAllocating) {
  const auto scene = testing::scene_from_json(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [16384, 16384]},
    "shapes": [{"type": "rectangle"}], "lights": [{"type": "point", "position": [0, 0, 3]}]})");
  setenv("NEARFAR_MAX_MEMORY_GB", "8", 1);
  auto integrator = make_integrator("radiance_cache", Json::object(), "<test>");
  RenderSettings settings;
  settings.spp = 1024;
  try {
    render(*scene, *integrator, settings, RenderControl{});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "rendering 16384x16384 pixels with radiance_cache and the albedo, normal and depth AOVs would "
                           "need 32.5 GB, more than the memory limit of 8.0 GB (set by --max-memory or NEARFAR_MAX_MEMORY_GB); raise it "
                           "with --max-memory GB or NEARFAR_MAX_MEMORY_GB=GB");
  }
  // Without AOVs, with the path tracer and a crop, the same scene fits.
  settings.aovs = false;
  settings.spp = 1;
  settings.crop = std::array<int, 4>{0, 0, 4, 4};
  auto path = make_integrator("path", Json::object(), "<test>");
  EXPECT_NO_THROW(render(*scene, *path, settings, RenderControl{}));
  unsetenv("NEARFAR_MAX_MEMORY_GB");
}

}  // namespace
}  // namespace nearfar
