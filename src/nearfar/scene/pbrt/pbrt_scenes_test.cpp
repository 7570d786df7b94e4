// The pbrt-v4 importer on the real scenes of ../shared/scenes (skipped when they are absent):
// the Bitterli Cornell box against Tungsten's reference render of the same camera, and the
// Breakfast Room, Living Room and Veach Ajar loading and rendering.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "nearfar/image/image_io.h"
#include "nearfar/scene/pbrt/pbrt_scene.h"
#include "nearfar/util/timing.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

std::filesystem::path scenes_dir() { return std::filesystem::path(NEARFAR_SOURCE_DIR) / ".." / "shared" / "scenes"; }

bool slow_tests_enabled() {
  const char* v = std::getenv("NEARFAR_SLOW_TESTS");
  return v && std::string(v) == "1";
}

// Box-averages `image` by an integer factor in both directions.
Image downsample(const Image& image, int factor) {
  Image out(image.width / factor, image.height / factor, 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int j = 0; j < factor; ++j)
          for (int i = 0; i < factor; ++i) s += image.at(x * factor + i, y * factor + j, c);
        out.at(x, y, c) = float(s / (factor * factor));
      }
  return out;
}

// The variance of each factor x factor block mean of `image`, from its pixel noise: for
// independent pixels of variance s^2 the mean of (x(i+1, j) - x(i, j))^2 / 2 over horizontal
// neighbours in the block estimates s^2 (image structure adds only where a pair straddles an
// edge), and the block mean has variance s^2 / factor^2.
Image block_mean_variance(const Image& image, int factor) {
  Image out(image.width / factor, image.height / factor, 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int j = 0; j < factor; ++j)
          for (int i = 0; i + 1 < factor; ++i) {
            const double d = image.at(x * factor + i + 1, y * factor + j, c) - image.at(x * factor + i, y * factor + j, c);
            s += 0.5 * d * d;
          }
        out.at(x, y, c) = float(s / (factor * (factor - 1)) / (factor * factor));
      }
  return out;
}

struct Comparison {
  double rel_mse = 0;          // mean over pixels and channels of (a - b)^2 / (b^2 + 0.01)
  double expected_noise = 0;   // the same mean of (var_a + var_b) / (b^2 + 0.01)
  Rgb energy_ratio{0.0f};      // sum(a) / sum(b) per channel
};

Comparison compare(const Image& a, const Image& var_a, const Image& b, const Image& var_b) {
  Comparison r;
  double sa[3] = {0, 0, 0}, sb[3] = {0, 0, 0};
  const size_t n = size_t(a.width) * a.height;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = a.pixels[3 * i + c], y = b.pixels[3 * i + c];
      const double w = 1.0 / (y * y + 1e-2);
      r.rel_mse += (x - y) * (x - y) * w;
      r.expected_noise += (var_a.pixels[3 * i + c] + var_b.pixels[3 * i + c]) * w;
      sa[c] += x;
      sb[c] += y;
    }
  r.rel_mse /= 3.0 * n;
  r.expected_noise /= 3.0 * n;
  for (int c = 0; c < 3; ++c) r.energy_ratio[c] = float(sa[c] / sb[c]);
  return r;
}

// The Bitterli Cornell box (pbrt-v4 file: a Transform camera, an rgb L area light, maxdepth 65)
// against Tungsten's 1024 x 1024 HDR reference of the same camera.
//
// Image formation as the reference's: nearfar renders 1024 x 1024 with a tent pixel filter
// (filter importance sampling, as pbrt-v4), path tracer, max_depth 65; both images are then
// box-averaged 8 x 8 to 128 x 128, which leaves about 64 x spp samples per compared pixel.
// The tent's radius is 1.1 pixels: the file's PixelFilter says "triangle" radius 1, but the
// reference's edge profile across the emitter's two silhouettes (rows 71/72 and 95/96 at full
// resolution, covered 5.3%/70.8% and 86.9%/17.4%) fits a tent of radius 1.10 on both edges.
// The filter matters only there, but the emitter is 100x brighter than its surroundings.
// Measured: at 128 x 128 with a box filter and 256 spp, rel MSE 0.00143 against 0.00069 from
// noise, all of the excess on the emitter's silhouette; at 1024^2 with tent radius 1.0 and 2 x 16
// spp, 0.000115 against 0.00009; with radius 1.1, 0.00009 against 0.00008.
//
// The bound. Two independent passes give our per-pixel variance, (a - b)^2 / 4 for their mean;
// the reference's is estimated from neighbouring-pixel differences. If nearfar and Tungsten
// agree, rel MSE = mean((a - b)^2 / (b^2 + 0.01)) has expectation
// E = mean((var_ours + var_ref) / (ref^2 + 0.01)), the mean of ~49k terms, so it lies within a few
// percent of E. We require rel MSE < 1.25 E: any systematic difference (camera, light units,
// materials, depth) may add at most a quarter of the noise. Energy (the per-channel sum over
// pixels) must agree within 2%.
void cornell_box_check(int spp_per_pass) {
  const auto dir = scenes_dir() / "cornell-box" / "bitterli-pbrt-v4";
  if (!std::filesystem::exists(dir / "scene-v4.pbrt")) GTEST_SKIP() << "scenes not found at " << dir;
  const auto load_start = std::chrono::steady_clock::now();
  SceneDescription d = load_pbrt_scene(dir / "scene-v4.pbrt");
  ASSERT_EQ(d.camera.width, 1024);
  ASSERT_EQ(d.camera.height, 1024);
  ASSERT_EQ(d.render.spp, 64);
  auto scene = Scene::build(std::move(d), testing::quiet_logger());
  const double load_seconds = seconds_since(load_start);

  const Image reference_full = read_image(dir / "TungstenRender.exr");
  ASSERT_EQ(reference_full.width, 1024);
  ASSERT_EQ(reference_full.height, 1024);
  const Image reference = downsample(reference_full, 8), reference_var = block_mean_variance(reference_full, 8);

  const auto start = std::chrono::steady_clock::now();
  Image pass[2];
  for (int k = 0; k < 2; ++k) {
    auto integrator = make_integrator("path", Json{{"max_depth", 65}}, "<test>");
    RenderSettings settings;
    settings.spp = spp_per_pass;
    settings.seed = uint64_t(100 + k);
    settings.filter = FilterType::kTent;
    settings.filter_radius = 1.1f;
    settings.aovs = false;
    pass[k] = render(*scene, *integrator, settings, RenderControl{}).image;
  }
  const double seconds = seconds_since(start);
  Image mean(1024, 1024, 3), var(1024, 1024, 3);
  for (size_t i = 0; i < mean.pixels.size(); ++i) {
    const double a = pass[0].pixels[i], b = pass[1].pixels[i];
    mean.pixels[i] = float(0.5 * (a + b));
    var.pixels[i] = float((a - b) * (a - b) / 4);
  }
  const Image ours = downsample(mean, 8);
  Image ours_var = downsample(var, 8);
  for (float& v : ours_var.pixels) v /= 64;  // the mean of 64 independent pixels
  const Comparison r = compare(ours, ours_var, reference, reference_var);
  const double bound = 1.25 * r.expected_noise;
  std::printf("[ cornell  ] load %.3f s; 1024x1024, 2 x %d spp in %.1f s; at 128x128: rel MSE %.6f, expected "
              "from noise %.6f (ratio %.3f), bound %.6f; energy nearfar / Tungsten: R %.4f G %.4f B %.4f\n",
              load_seconds, spp_per_pass, seconds, r.rel_mse, r.expected_noise, r.rel_mse / r.expected_noise, bound,
              r.energy_ratio.x,
              r.energy_ratio.y, r.energy_ratio.z);
  EXPECT_LT(r.rel_mse, bound);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.energy_ratio[c], 1.0, 0.02) << "channel " << c;
}

TEST(PbrtScenes, CornellBoxMatchesTungstenReference) { cornell_box_check(1); }

// The same at 2 x 16 spp (32 x 64 samples per compared pixel): a 16x tighter bound. ~90 s.
TEST(PbrtSlowScenes, CornellBoxMatchesTungstenReferenceAtHighSpp) {
  if (!slow_tests_enabled()) GTEST_SKIP() << "set NEARFAR_SLOW_TESTS=1 to run";
  cornell_box_check(16);
}

}  // namespace
}  // namespace nearfar


namespace nearfar {
namespace {

struct RealScene {
  const char* folder;
  size_t min_triangles;
  std::vector<std::string> expected_warnings;  // parts of messages that must be reported
};

// The Breakfast Room, Living Room and Veach Ajar: load, list what was approximated, render a
// 32 x 32 crop at the image centre with 4 spp; the pixels must be finite and not all black.
TEST(PbrtScenes, BitterliScenesLoadAndRender) {
  const std::vector<RealScene> scenes = {
      {"breakfast-room", 269000, {"picture3.tga\" not found", "materials rendered as diffuse"}},
      {"living-room", 142000, {"\"textures/Sky 19.pfm\": file not found; using a constant environment",
                               "wood.tga\" not found"}},
      {"veach-ajar", 380000, {"landscape-with-a-lake.tga\" not found", "Good Textures_005844.tga\" not found"}}};
  for (const RealScene& rs : scenes) {
    const auto file = scenes_dir() / rs.folder / "scene-v4.pbrt";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "scenes not found at " << file;
    SCOPED_TRACE(rs.folder);
    const auto start = std::chrono::steady_clock::now();
    SceneDescription d = load_pbrt_scene(file);
    const double parse_seconds = seconds_since(start);
    const std::vector<std::string> warnings = d.warnings;
    auto scene = Scene::build(std::move(d), testing::quiet_logger());
    const double load_seconds = seconds_since(start);
    std::printf("[ %-14s] %zu triangles, %dx%d; parsed in %.3f s, loaded with BVH in %.3f s; %zu warnings:\n", rs.folder,
                scene->triangle_count(), scene->camera().width(), scene->camera().height(), parse_seconds, load_seconds,
                warnings.size());
    for (const auto& w : warnings) std::printf("    %s\n", w.c_str());
    EXPECT_GE(scene->triangle_count(), rs.min_triangles);
    for (const auto& part : rs.expected_warnings) {
      bool found = false;
      for (const auto& w : warnings) found |= w.find(part) != std::string::npos;
      EXPECT_TRUE(found) << "no warning mentions: " << part;
    }
    auto integrator = make_integrator("path", Json{{"max_depth", 8}}, "<test>");
    RenderSettings settings;
    settings.spp = 4;
    const int cx = scene->camera().width() / 2, cy = scene->camera().height() / 2;
    settings.crop = std::array<int, 4>{cx - 16, cy - 16, cx + 16, cy + 16};
    const auto render_start = std::chrono::steady_clock::now();
    const RenderResult r = render(*scene, *integrator, settings, RenderControl{});
    ASSERT_EQ(r.image.width, 32);
    ASSERT_EQ(r.image.height, 32);
    double sum = 0;
    bool finite = true;
    for (float v : r.image.pixels) {
      finite &= std::isfinite(v) && v >= 0;
      sum += v;
    }
    std::printf("    32x32 crop at 4 spp in %.2f s: mean %.4f\n", seconds_since(render_start), sum / r.image.pixels.size());
    EXPECT_TRUE(finite);
    EXPECT_GT(sum / r.image.pixels.size(), 1e-4);
  }
}

}  // namespace
}  // namespace nearfar
