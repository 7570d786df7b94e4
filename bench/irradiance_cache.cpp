// The irradiance cache at several settings against a converged gather: records, time and error,
// the tables of the irradiance-cache note.
//
//   nearfar_bench_irradiance_cache [--scene NAME]... [--only LABEL,...] [--reference-rays N]
//                                  [--cache-dir DIR] [--outliers] [--json OUT]
//
// For each scene (default: all of bench_scenes()) and each variant of the cache's settings
// (default: all of variants()), renders at 1 spp, seed 7, and compares with a converged gather
// (the scene's reference rays, or --reference-rays, per shading point; same seed and spp, hence
// the very same direct-light samples), beside the gather at equal rays. The error is relative MSE
// (testing::relative_mse); times are wall seconds without the GI solution (the photon map is the
// same for both integrators); "speedup" is the gather's CPU time over the variant's.
// The converged gather is cached in --cache-dir (default /tmp/nearfar_ic_bench), keyed by a hash
// of the GI solution as photon_view shows it and of a small probe gather, so that it is rendered
// again when either's code changes; the error maps of every variant (PNG, 3x upscaled; red:
// brighter than the reference, blue: darker, 3x the relative difference) are written beside it.
// --outliers prints the worst pixels of each variant. The table goes to stdout, the results to
// --json (default bench/results/irradiance_cache.json in the source tree).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench_main.h"
#include "cpu_seconds.h"
#include "json_report.h"
#include "nearfar/image/image_io.h"
#include "nearfar/integrators/registry.h"
#include "nearfar/math/rng.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/scene.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::relative_mse;
using testing::render_scene;

constexpr int kSpp = 1;
constexpr uint64_t kSeed = 7;  // render_scene's

// One bench scene: how to build it, the parameters shared by the gather and the cache (GI
// solution, rays per shading point), and the rays of its converged reference gather.
struct BenchScene {
  std::string key;
  std::function<std::unique_ptr<Scene>()> build;
  Json source;
  int reference_rays = 0;
};

std::unique_ptr<Scene> cornell_box_128() {
  return testing::scene_from_json(testing::cornell_box_json(128, 96));
}

std::unique_ptr<Scene> default_scene(int width, int height) {
  SceneDescription d = load_scene_description(NEARFAR_SOURCE_DIR "/data/default/scene.json");
  d.camera.width = width;
  d.camera.height = height;
  return Scene::build(std::move(d), testing::quiet_logger());
}

std::vector<BenchScene> bench_scenes() {
  const Json photon_gi = {{"photons", 200000}, {"rays", 512}};
  Json photon_direct = photon_gi;
  photon_direct["direct"] = "photon";
  return {{"cornell128", cornell_box_128, photon_gi, 4096},
          {"cornell128pd", cornell_box_128, photon_direct, 4096},
          {"default320", [] { return default_scene(320, 240); }, photon_gi, 2048},
          {"default160", [] { return default_scene(160, 120); }, photon_gi, 4096}};
}

// The cache's settings tried, as (label, parameters over the scene's source).
std::vector<std::pair<std::string, Json>> variants() {
  return {
      {"default", Json::object()},
      {"accuracy=0.1", {{"accuracy", 0.1}}},
      {"accuracy=0.15", {{"accuracy", 0.15}}},
      {"accuracy=0.3", {{"accuracy", 0.3}}},
      {"accuracy=0.5", {{"accuracy", 0.5}}},
      {"weight=ward", {{"weight", "ward"}}},
      {"gradients=none", {{"gradients", "none"}}},
      {"gradients=rotation", {{"gradients", "rotation"}}},
      {"gradient_limit=false", {{"gradient_limit", false}}},
      {"neighbour_clamp=false", {{"neighbour_clamp", false}}},
      {"min_spacing=0.5", {{"min_spacing", 0.5}}},
      {"min_spacing=2", {{"min_spacing", 2}}},
      {"max_spacing=15", {{"max_spacing", 15}}},
      {"prime_weight=0.5", {{"prime_weight", 0.5}}},
      {"max_angle=20", {{"max_angle", 20}}},
      {"rays=256", {{"rays", 256}}},
      {"rays=1024", {{"rays", 1024}}},
  };
}

struct Options {
  std::vector<std::string> scenes;  // empty: all
  std::vector<std::string> only;    // variant labels; empty: all
  int reference_rays = 0;           // 0: the scene's
  std::string cache_dir = "/tmp/nearfar_ic_bench";
  bool outliers = false;
  std::string json = NEARFAR_SOURCE_DIR "/bench/results/irradiance_cache.json";
};

void add_options(CLI::App& app, Options& o) {
  app.description("The irradiance cache at several settings against a converged gather.");
  std::vector<std::string> scene_keys, labels;
  for (const BenchScene& s : bench_scenes()) scene_keys.push_back(s.key);
  for (const auto& v : variants()) labels.push_back(v.first);
  app.add_option("--scene", o.scenes, "Bench scene (repeatable; default: all)")
      ->check(CLI::IsMember(scene_keys));
  app.add_option("--only", o.only, "Only these variants (comma-separated labels; default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(labels));
  add_number_option(app, "--reference-rays", o.reference_rays,
                    "Rays per shading point of the reference gather (0: the scene's, 2048 or 4096)", 0);
  app.add_option("--cache-dir", o.cache_dir, "Folder of the cached references and the error maps")
      ->capture_default_str();
  app.add_flag("--outliers", o.outliers, "Print the worst pixels of every variant");
  app.add_option("--json", o.json, "Write the results to this JSON file")->capture_default_str();
}

Json with(Json base, const Json& extra) {
  base.update(extra);
  return base;
}

// A number from a render's statistics (`group` "counters" or "phases"); 0 when not recorded.
double stat(const RenderResult& r, const char* group, const std::string& name) {
  const Json& g = r.stats[group];
  return g.contains(name) ? g[name].get<double>() : 0.0;
}

// Wall seconds without the GI solution.
double render_seconds(const RenderResult& r) {
  return stat(r, "phases", "total") - stat(r, "phases", "gi_solution");
}

// --- the converged reference -------------------------------------------------------------------

struct Reference {
  Image image;
  double seconds = 0;
};

// The gather with 8 rays on the top-left 16 x 12 pixels: a cheap fingerprint of the gather's code.
RenderResult probe_gather(const Scene& scene, const Json& params) {
  const auto gather = make_integrator("gather", with(params, {{"rays", 8}}), "<bench>");
  RenderSettings settings;
  settings.spp = 1;
  settings.seed = kSeed;
  settings.crop = {0, 0, std::min(16, scene.camera().width()), std::min(12, scene.camera().height())};
  return render(scene, *gather, settings, RenderControl{});
}

// The gather with `params` at kSpp, read from `cache_dir` when a file of the same key is there.
Reference cached_gather(const Scene& scene, const std::string& key, const Json& params,
                        const std::string& cache_dir) {
  Json view_params = params;
  view_params.erase("rays");
  const auto view = render_scene(scene, "photon_view", view_params, 1);
  const auto probe = probe_gather(scene, params);
  uint64_t h = hash_combine(uint64_t(kSpp), std::hash<std::string>{}(params.dump()));
  for (const Image* image : {&view.image, &probe.image}) {
    for (float v : image->pixels) {
      uint32_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = hash_combine(h, bits);
    }
  }
  char hex[32];
  std::snprintf(hex, sizeof hex, "_%016llx", (unsigned long long)h);
  const std::string base = cache_dir + "/" + key + hex;
  Reference ref;
  if (std::filesystem::exists(base + ".pfm") && std::filesystem::exists(base + ".time")) {
    ref.image = read_pfm(base + ".pfm");
    std::ifstream(base + ".time") >> ref.seconds;
    return ref;
  }
  const auto r = render_scene(scene, "gather", params, kSpp);
  ref.image = r.image;
  ref.seconds = render_seconds(r);
  write_pfm(base + ".pfm", r.image);
  std::ofstream(base + ".time") << ref.seconds;
  return ref;
}

// --- error pictures ----------------------------------------------------------------------------

Image upscale(const Image& a, int k) {
  Image b(a.width * k, a.height * k, 3);
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      for (int c = 0; c < 3; ++c) b.at(x, y, c) = a.at(x / k, y / k, std::min(c, a.channels - 1));
  return b;
}

// Red: brighter than the reference, blue: darker; 3x the relative difference.
void write_error_map(const Image& a, const Image& ref, const std::string& path, int scale) {
  Image e(a.width, a.height, 3);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const float d = a.at(x, y, c) - ref.at(x, y, c);
        e.at(x, y, 0) += std::max(0.0f, d) / (ref.at(x, y, c) + 0.1f) * 3;
        e.at(x, y, 2) += std::max(0.0f, -d) / (ref.at(x, y, c) + 0.1f) * 3;
      }
  write_png(path, upscale(e, scale));
}

// The share of the squared error in the 50 worst pixels, and the 6 worst with their red values.
void print_outliers(const Image& image, const Image& ref, double error) {
  const int pixels = image.width * image.height;
  std::vector<std::pair<double, int>> errs;
  for (int i = 0; i < pixels; ++i) {
    double e = 0;
    for (int c = 0; c < 3; ++c) {
      const double rr = ref.pixels[size_t(i) * 3 + c], dd = image.pixels[size_t(i) * 3 + c] - rr;
      e += dd * dd / (rr * rr + 1e-2);
    }
    errs.push_back({e, i});
  }
  std::sort(errs.rbegin(), errs.rend());
  double top = 0;
  for (int i = 0; i < std::min(50, pixels); ++i) top += errs[size_t(i)].first;
  std::printf("    top-50 pixels hold %.1f%% of the squared error; worst:", 100 * top / (error * 3 * pixels));
  for (int i = 0; i < std::min(6, pixels); ++i) {
    const int p = errs[size_t(i)].second;
    std::printf(" (%d,%d) %.3f vs %.3f;", p % image.width, p / image.width, image.pixels[size_t(p) * 3],
                ref.pixels[size_t(p) * 3]);
  }
  std::printf("\n");
}

// A label as a file name: every character other than a letter or digit becomes '_'.
std::string file_name(std::string label) {
  for (char& ch : label)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return label;
}

// --- the bench ---------------------------------------------------------------------------------

// Every selected variant of one scene against its reference and beside the gather at equal rays.
Json bench_scene(const BenchScene& bench, const std::vector<std::pair<std::string, Json>>& selected,
                 const Options& o) {
  const auto scene = bench.build();
  const int reference_rays = o.reference_rays > 0 ? o.reference_rays : bench.reference_rays;
  const std::string& key = bench.key;
  const Reference ref =
      cached_gather(*scene, key + "_ref", with(bench.source, {{"rays", reference_rays}}), o.cache_dir);
  const double c0 = cpu_seconds();
  const auto gather = render_scene(*scene, "gather", bench.source, kSpp);
  const double gather_cpu = cpu_seconds() - c0, gather_seconds = render_seconds(gather);
  const double gather_error = relative_mse(gather.image, ref.image);
  const int rays = bench.source["rays"].get<int>();
  std::printf("%s: %dx%d, %d spp, %d rays; reference: gather with %d rays\n", key.c_str(), ref.image.width,
              ref.image.height, kSpp, rays, reference_rays);
  std::printf("  %-24s %9s %7s %9s %7s %7s %7s %7s %8s %8s\n", "variant", "relMSE", "records", "uncovered",
              "prime s", "image s", "total s", "cpu s", "speedup", "err/gath");
  std::printf("  %-24s %9.6f %7s %9s %7s %7.2f %7.2f %7.2f %8s %8s\n", "gather (equal rays)", gather_error, "-", "-",
              "-", stat(gather, "phases", "image"), gather_seconds, gather_cpu, "1.0", "1.00");
  std::fflush(stdout);
  Json rows = Json::array();
  for (const auto& [label, extra] : selected) {
    const double c1 = cpu_seconds();
    const auto r = render_scene(*scene, "irradiance_cache", with(bench.source, extra), kSpp);
    const double cpu = cpu_seconds() - c1, seconds = render_seconds(r);
    const double error = relative_mse(r.image, ref.image);
    const double records = stat(r, "counters", "irradiance_cache.records");
    const double uncovered = stat(r, "counters", "irradiance_cache.uncovered_lookups") /
                             stat(r, "counters", "irradiance_cache.lookups");
    const double prime = stat(r, "phases", "irradiance_cache.prime"), image = stat(r, "phases", "image");
    std::printf("  %-24s %9.6f %7.0f %9.5f %7.2f %7.2f %7.2f %7.2f %8.1f %8.2f\n", label.c_str(), error, records,
                uncovered, prime, image, seconds, cpu, gather_cpu / cpu, error / gather_error);
    if (o.outliers) print_outliers(r.image, ref.image, error);
    write_error_map(r.image, ref.image, o.cache_dir + "/" + key + "_err_" + file_name(label) + ".png", 3);
    std::fflush(stdout);
    rows.push_back({{"label", label},
                    {"settings", extra},
                    {"relmse", error},
                    {"records", records},
                    {"uncovered_fraction", uncovered},
                    {"prime_seconds", prime},
                    {"image_seconds", image},
                    {"seconds", seconds},
                    {"cpu_seconds", cpu},
                    {"speedup_cpu", gather_cpu / cpu},
                    {"error_over_gather", error / gather_error}});
  }
  write_error_map(gather.image, ref.image, o.cache_dir + "/" + key + "_err_gather.png", 3);
  write_png(o.cache_dir + "/" + key + "_ref.png", upscale(ref.image, 3));
  return {{"scene", key},
          {"width", ref.image.width},
          {"height", ref.image.height},
          {"spp", kSpp},
          {"seed", kSeed},
          {"source", bench.source},
          {"reference_rays", reference_rays},
          {"reference_seconds", ref.seconds},
          {"gather",
           {{"relmse", gather_error},
            {"image_seconds", stat(gather, "phases", "image")},
            {"seconds", gather_seconds},
            {"cpu_seconds", gather_cpu}}},
          {"variants", rows}};
}

int run(const Options& o) {
  std::filesystem::create_directories(o.cache_dir);
  std::vector<std::pair<std::string, Json>> selected;
  for (const auto& v : variants())
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), v.first) != o.only.end())
      selected.push_back(v);
  Json scenes = Json::array();
  for (const BenchScene& bench : bench_scenes())
    if (o.scenes.empty() || std::find(o.scenes.begin(), o.scenes.end(), bench.key) != o.scenes.end())
      scenes.push_back(bench_scene(bench, selected, o));
  std::printf("(times: wall seconds without the GI solution; speedup: by CPU time; error maps in %s)\n",
              o.cache_dir.c_str());
  if (!o.json.empty()) write_json_report(o.json, {{"cache_dir", o.cache_dir}, {"scenes", scenes}});
  return 0;
}

}  // namespace
}  // namespace nearfar

int main(int argc, char** argv) {
  return nearfar::bench_main<nearfar::Options>(argc, argv, nearfar::add_options, nearfar::run);
}
