// Ray throughput of an integrator (the path tracer by default) against bare Embree on the same
// rays.
//
//   nearfar_bench_rays SCENE [--integrator NAME] [--set key=value ...] [--spp N] [--width W]
//                      [--height H] [--threads T] [--reps R] [--max-rays M] [--batch B]
//                      [--seed S] [--json OUT]
//
// (a) renders SCENE with the integrator (default `path`) through nearfar::render() and takes its
//     rays/s from its statistics (rays.total / phases.image: the image loop's rays; a cache's
//     prepare-pass rays are reported from its own counters, see below);
// (b) records every ray the integrator traces for the same pixels and samples (RayCounters::log,
//     one vector per image row, so rows keep the order in which their rays were traced). To bound
//     memory (36 bytes a ray) at most --max-rays rays are kept (default 30M): the recorded sample
//     count is lowered to fit, and when even one sample per pixel does not fit, only every k-th
//     row is recorded. The report says what was recorded;
// (c) replays the recorded rays against a bare Embree scene built here from Scene::positions()
//     and indices() with the settings of src/nearfar/accel/embree_scene.cpp (one triangle
//     geometry, RTC_BUILD_QUALITY_HIGH, RTC_SCENE_FLAG_ROBUST), with plain rtcIntersect1 /
//     rtcOccluded1 in a tbb::parallel_for over rows at the same thread count.
//
// More replays of the same rays locate the overhead between the two: bare Embree built a second
// time (the noise floor: each layer has its own BVH, and two builds trace a few percent apart),
// through
// nearfar::EmbreeScene (the wrapper: Ray -> RTCRayHit -> RayHit), through Scene::intersect /
// Scene::occluded with the raw hit record (RayHit: no shading data) and with the SurfaceHit
// (which also fetches position, normals, uv, material: Scene::surface_hit). One more replay
// traces the closest-hit rays as streams: rtcIntersect1M (coherent context flag) over batches of
// --batch consecutive closest-hit rays of a row (default 256: one gather's rays from one shading
// point when the integrator is `gather` with rays=256; a radiance-cache record's batch is the
// same shape), against bare rtcIntersect1 on the closest-hit rays alone.
//
// A cache's prepare pass (the radiance cache's far field, the irradiance cache's records) is not
// replayed: its rays are not logged. Its rate, closest-hit rays over its phase time from the
// render's statistics (radiance_cache.far_field_rays / phases.radiance_cache.far_field), is
// printed against the bare closest-hit rate of the recorded image rays when the stats have it.
//
// Every timing is repeated --reps times (default 3) and the best is reported. The runs are
// interleaved (render, bare, bare closest, bare shadow, streams, bare again, wrapper, Scene; again)
// so that a burst of load from other processes hits one round of everything. Besides wall-clock
// rays/s, rays per CPU second (getrusage, all threads) are reported: on a shared machine they vary
// much less, because time spent descheduled does not count. The path tracer's rate is the whole
// render() call's rays per CPU second (its prepare and film work included, a few percent).
#include <CLI/CLI.hpp>
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "bench_main.h"
#include "cpu_seconds.h"
#include "json_report.h"
#include "nearfar/accel/embree_scene.h"
#include "nearfar/accel/ray.h"
#include "nearfar/integrators/registry.h"
#include "nearfar/scene/pixel_filter.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/error.h"
#include "nearfar/util/log.h"
#include "nearfar/util/params.h"
#include "nearfar/util/timing.h"

namespace nearfar {
namespace {

using Clock = std::chrono::steady_clock;

// The 1-minute load average (/proc/loadavg), to judge how busy the machine was; -1 if unknown.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double l = -1;
  in >> l;
  return in ? l : -1.0;
}

struct Options {
  std::string scene;
  std::string integrator = "path";
  std::vector<std::string> sets;
  int batch = 256;
  bool embree_settings = false;
  int spp = 16;
  int width = 256;
  int height = 0;  // 0: keep the camera's aspect ratio
  int threads = 0;  // 0: all cores
  int reps = 3;
  uint64_t seed = 0;
  double max_rays = 30e6;
  std::string json;
};

void add_options(CLI::App& app, Options& o) {
  app.description("Ray throughput of the path tracer against bare Embree on the same rays.");
  app.add_option("scene", o.scene, "Scene file (.json, .pbrt, .gltf, .glb)")->required();
  app.add_option("--integrator", o.integrator, "Integrator to render and record")->capture_default_str();
  app.add_option("--set", o.sets, "Integrator parameter key=value (repeatable)");
  add_number_option(app, "--batch", o.batch, "Closest-hit rays per rtcIntersect1M stream", 1);
  app.add_flag("--embree-settings", o.embree_settings,
               "Also replay the rays through bare Embree built with other build qualities and scene flags");
  add_number_option(app, "--spp", o.spp, "Samples per pixel", 1);
  add_number_option(app, "--width", o.width, "Image width", 1);
  add_number_option(app, "--height", o.height, "Image height (0: the camera's aspect ratio)", 0);
  add_number_option(app, "--threads", o.threads, "Worker threads (0: all cores)", 0);
  add_number_option(app, "--reps", o.reps, "Repetitions of every timing (the best is reported)", 1);
  add_number_option(app, "--max-rays", o.max_rays, "At most this many rays are recorded for the replays",
                    1.0);
  app.add_option("--seed", o.seed, "Random seed")->capture_default_str();
  app.add_option("--json", o.json, "Write the results to this JSON file");
}

// --- bare Embree -------------------------------------------------------------------------------

// Embree's build settings: accel/embree_scene.cpp uses the first (kSettings[0]); the others are
// measured against it on the same rays (--embree-settings).
struct EmbreeSettings {
  const char* name;
  RTCBuildQuality quality;
  RTCSceneFlags flags;
};
const EmbreeSettings kSettings[] = {
    {"high, robust (nearfar)", RTC_BUILD_QUALITY_HIGH, RTC_SCENE_FLAG_ROBUST},
    {"medium, robust", RTC_BUILD_QUALITY_MEDIUM, RTC_SCENE_FLAG_ROBUST},
    {"high, no flags", RTC_BUILD_QUALITY_HIGH, RTC_SCENE_FLAG_NONE},
    {"high, robust + compact", RTC_BUILD_QUALITY_HIGH, RTCSceneFlags(int(RTC_SCENE_FLAG_ROBUST) | int(RTC_SCENE_FLAG_COMPACT))},
};

struct BareEmbree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  double build_seconds = 0;

  BareEmbree(const std::vector<Vec3f>& positions, const std::vector<uint32_t>& indices,
             const EmbreeSettings& settings = kSettings[0]) {
    const auto start = Clock::now();
    device = rtcNewDevice("verbose=0");
    if (!device) throw Error("Embree: could not create a device");
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, settings.quality);
    rtcSetSceneFlags(scene, settings.flags);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), positions.size()));
    auto* i = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), indices.size() / 3));
    if (!v || !i) throw Error("Embree: out of memory");
    std::memcpy(v, positions.data(), positions.size() * sizeof(Vec3f));
    std::memcpy(i, indices.data(), indices.size() * sizeof(uint32_t));
    rtcSetGeometryBuildQuality(geom, settings.quality);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw Error("Embree: BVH build failed");
    build_seconds = seconds_since(start);
  }
  ~BareEmbree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  BareEmbree(const BareEmbree&) = delete;
  BareEmbree& operator=(const BareEmbree&) = delete;

  bool intersect(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = ray.origin.x; rh.ray.org_y = ray.origin.y; rh.ray.org_z = ray.origin.z;
    rh.ray.dir_x = ray.direction.x; rh.ray.dir_y = ray.direction.y; rh.ray.dir_z = ray.direction.z;
    rh.ray.tnear = ray.tnear;
    rh.ray.tfar = ray.tfar;
    rh.ray.time = 0;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  bool occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r;
    r.org_x = ray.origin.x; r.org_y = ray.origin.y; r.org_z = ray.origin.z;
    r.dir_x = ray.direction.x; r.dir_y = ray.direction.y; r.dir_z = ray.direction.z;
    r.tnear = ray.tnear;
    r.tfar = ray.tfar;
    r.time = 0;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
    rtcOccluded1(scene, &context, &r);
    return r.tfar < 0;
  }
  // Closest hits of `n` rays as one stream (rtcIntersect1M, coherent): the number of hits.
  uint64_t intersect_stream(const Ray* rays, size_t n, std::vector<RTCRayHit>& buffer) const {
    buffer.resize(n);
    for (size_t k = 0; k < n; ++k) {
      RTCRayHit& rh = buffer[k];
      const Ray& ray = rays[k];
      rh.ray.org_x = ray.origin.x; rh.ray.org_y = ray.origin.y; rh.ray.org_z = ray.origin.z;
      rh.ray.dir_x = ray.direction.x; rh.ray.dir_y = ray.direction.y; rh.ray.dir_z = ray.direction.z;
      rh.ray.tnear = ray.tnear;
      rh.ray.tfar = ray.tfar;
      rh.ray.time = 0;
      rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(scene, &context, buffer.data(), unsigned(n), sizeof(RTCRayHit));
    uint64_t hits = 0;
    for (size_t k = 0; k < n; ++k) hits += buffer[k].hit.geomID != RTC_INVALID_GEOMETRY_ID;
    return hits;
  }
};

// --- replay ------------------------------------------------------------------------------------

using Rows = std::vector<std::vector<LoggedRay>>;
enum class Which { kAll, kClosest, kShadow };

struct Replay {
  double seconds = 0, cpu = 0;  // best wall and best CPU seconds
  uint64_t rays = 0, hits = 0;
  std::vector<double> runs, cpu_runs;
  double rays_per_second() const { return seconds > 0 ? double(rays) / seconds : 0; }
  double rays_per_cpu_second() const { return cpu > 0 ? double(rays) / cpu : 0; }
};

// Traces the rows' rays (those selected by `which`) with `closest` / `shadow`, `reps` times.
// Adds `reps` runs to `r` (runs are interleaved with the other measurements).
template <typename Closest, typename Shadow>
void replay(Replay& r, const Rows& rows, Which which, int reps, tbb::task_arena& arena, const Closest& closest,
            const Shadow& shadow) {
  if (r.rays == 0)
    for (const auto& row : rows)
      for (const LoggedRay& l : row)
        r.rays += which == Which::kAll || (which == Which::kShadow) == l.shadow;
  for (int rep = 0; rep < reps; ++rep) {
    std::atomic<uint64_t> hits{0};
    const double cpu0 = cpu_seconds();
    const auto start = Clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rows.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
        uint64_t h = 0;
        for (size_t y = range.begin(); y != range.end(); ++y) {
          for (const LoggedRay& l : rows[y]) {
            if (l.shadow) {
              if (which != Which::kClosest) h += shadow(l.ray);
            } else {
              if (which != Which::kShadow) h += closest(l.ray);
            }
          }
        }
        hits += h;
      });
    });
    const double s = seconds_since(start), cpu = cpu_seconds() - cpu0;
    if (r.runs.empty() || s < r.seconds) r.seconds = s;
    if (r.cpu_runs.empty() || cpu < r.cpu) r.cpu = cpu;
    r.runs.push_back(s);
    r.cpu_runs.push_back(cpu);
    r.hits = hits.load();
  }
}


// The closest-hit rays of `rows` as streams of `batch` consecutive rays of a row (the last of a
// row shorter), traced with rtcIntersect1M, `reps` times; shadow rays are left out.
void replay_streams(Replay& r, const Rows& rows, size_t batch, int reps, tbb::task_arena& arena,
                    const BareEmbree& bare) {
  std::vector<std::vector<Ray>> closest(rows.size());
  for (size_t y = 0; y < rows.size(); ++y)
    for (const LoggedRay& l : rows[y])
      if (!l.shadow) closest[y].push_back(l.ray);
  if (r.rays == 0)
    for (const auto& row : closest) r.rays += row.size();
  for (int rep = 0; rep < reps; ++rep) {
    std::atomic<uint64_t> hits{0};
    const double cpu0 = cpu_seconds();
    const auto start = Clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rows.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
        std::vector<RTCRayHit> buffer;
        uint64_t h = 0;
        for (size_t y = range.begin(); y != range.end(); ++y)
          for (size_t k = 0; k < closest[y].size(); k += batch)
            h += bare.intersect_stream(closest[y].data() + k, std::min(batch, closest[y].size() - k), buffer);
        hits += h;
      });
    });
    const double s = seconds_since(start), cpu = cpu_seconds() - cpu0;
    if (r.runs.empty() || s < r.seconds) r.seconds = s;
    if (r.cpu_runs.empty() || cpu < r.cpu) r.cpu = cpu;
    r.runs.push_back(s);
    r.cpu_runs.push_back(cpu);
    r.hits = hits.load();
  }
}

// --- the integrator's own numbers -------------------------------------------------------------

struct PathRun {
  double rays_per_second = 0, image_seconds = 0, closest = 0, shadow = 0, total = 0;
  double far_rays = 0, far_seconds = 0;  // the radiance cache's far-field pass, when present
  double cpu_seconds = 0;  // of the whole render() call
  double rays_per_cpu_second() const { return cpu_seconds > 0 ? total / cpu_seconds : 0; }
};

PathRun path_run(const Json& stats) {
  PathRun r;
  r.image_seconds = stats["phases"]["image"].get<double>();
  r.closest = stats["counters"]["rays.closest_hit"].get<double>();
  r.shadow = stats["counters"]["rays.shadow"].get<double>();
  r.total = stats["counters"]["rays.total"].get<double>();
  r.rays_per_second = r.image_seconds > 0 ? r.total / r.image_seconds : 0;
  if (stats["counters"].contains("radiance_cache.far_field_rays") && stats["phases"].contains("radiance_cache.far_field")) {
    r.far_rays = stats["counters"]["radiance_cache.far_field_rays"].get<double>();
    r.far_seconds = stats["phases"]["radiance_cache.far_field"].get<double>();
  }
  return r;
}

std::string mrays(double rays_per_second) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%8.2f", rays_per_second * 1e-6);
  return buf;
}

Json replay_json(const Replay& r) {
  return Json{{"rays", r.rays},
              {"hits", r.hits},
              {"best_seconds", r.seconds},
              {"runs_seconds", r.runs},
              {"rays_per_second", r.rays_per_second()},
              {"best_cpu_seconds", r.cpu},
              {"runs_cpu_seconds", r.cpu_runs},
              {"rays_per_cpu_second", r.rays_per_cpu_second()}};
}

int run(Options o) {
  if (o.threads == 0) o.threads = int(std::max(1u, std::thread::hardware_concurrency()));
  Logger log;
  const double load_before = load_average();
  SceneDescription description = load_scene_description(o.scene);
  const CameraDescription& cam = description.camera;
  const int width = o.width;
  const int height = o.height > 0 ? o.height
                                  : std::max(1, int(std::lround(double(o.width) * cam.height / cam.width)));
  description.camera.width = width;
  description.camera.height = height;
  const auto build_start = Clock::now();
  const auto scene = Scene::build(std::move(description), log);
  const double scene_build = seconds_since(build_start);
  std::printf("scene      %s: %zu triangles, %d x %d, %d spp, %d threads (Scene::build %.3f s, BVH %.3f s)\n",
              o.scene.c_str(), scene->triangle_count(), width, height, o.spp, o.threads, scene_build,
              scene->timings().build_seconds);
  std::printf("integrator %s", o.integrator.c_str());
  for (const auto& kv : o.sets) std::printf(" %s", kv.c_str());
  std::printf("\n");
  std::fflush(stdout);

  const auto integrator = make_integrator(o.integrator, parse_key_values(o.sets), "--set");
  RenderSettings settings;
  settings.spp = o.spp;
  settings.seed = o.seed;
  settings.threads = o.threads;

  // (a) the path tracer through render(): one run here (it sizes the recording), the others
  // interleaved with the bare Embree runs below so that both see the same machine load.
  std::vector<PathRun> path_runs;
  PathRun best, best_cpu;
  Json best_stats;
  auto render_once = [&] {
    const double cpu0 = cpu_seconds();
    const RenderResult result = render(*scene, *integrator, settings, RenderControl{});
    PathRun r = path_run(result.stats);
    r.cpu_seconds = cpu_seconds() - cpu0;
    path_runs.push_back(r);
    std::printf("render %zu   %.3f s (%.3f CPU s), %.0f rays, %s Mrays/s\n", path_runs.size(), r.image_seconds,
                r.cpu_seconds, r.total, mrays(r.rays_per_second).c_str());
    std::fflush(stdout);
    if (r.rays_per_second > best.rays_per_second) {
      best = r;
      best_stats = result.stats;
    }
    if (r.rays_per_cpu_second() > best_cpu.rays_per_cpu_second()) best_cpu = r;
  };
  render_once();

  // (b) record the same pixels and samples (fewer samples, or rows, when over the ray budget).
  const double rays_per_sample = path_runs[0].total / (double(width) * height * o.spp);
  const double rays_per_spp = rays_per_sample * double(width) * height;  // one sample per pixel
  const int record_spp = int(std::clamp(std::floor(o.max_rays / std::max(1.0, rays_per_spp)), 1.0, double(o.spp)));
  int row_stride = 1;
  if (rays_per_spp > o.max_rays) row_stride = int(std::ceil(rays_per_spp / o.max_rays));
  std::vector<int> record_rows;
  for (int y = 0; y < height; y += row_stride) record_rows.push_back(y);
  Rows rows(record_rows.size());
  const size_t reserve_per_row = size_t(1.1 * rays_per_sample * width * record_spp) + 16;
  tbb::task_arena arena(o.threads);
  const auto record_start = Clock::now();
  {
    const PixelFilter filter(settings.filter, settings.filter_radius);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rows.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
        for (size_t ri = range.begin(); ri != range.end(); ++ri) {
          auto& row = rows[ri];
          row.reserve(reserve_per_row);
          RayCounters rays;
          rays.log = &row;
          const int py = record_rows[ri];
          // The render loop's per-sample code, without the film.
          for (int px = 0; px < width; ++px) {
            for (int s = 0; s < record_spp; ++s) {
              Sampler sampler(settings.seed, uint32_t(px), uint32_t(py), uint32_t(s));
              float weight = 1;
              const Vec2f offset = filter.sample(sampler.get_2d(), &weight);
              const Ray ray = scene->camera().generate_ray({px + 0.5f + offset.x, py + 0.5f + offset.y});
              FirstHit first;
              (void)integrator->radiance(ray, *scene, sampler, rays, settings.aovs ? &first : nullptr);
            }
          }
          row.shrink_to_fit();
        }
      });
    });
  }
  const double record_seconds = seconds_since(record_start);
  uint64_t recorded = 0, recorded_shadow = 0;
  for (const auto& row : rows) {
    recorded += row.size();
    for (const LoggedRay& l : row) recorded_shadow += l.shadow;
  }
  std::printf("recorded   %llu rays (%llu closest, %llu shadow) from %d of %d spp, %zu of %d rows, %.0f MB, %.2f s\n",
              (unsigned long long)recorded, (unsigned long long)(recorded - recorded_shadow),
              (unsigned long long)recorded_shadow, record_spp, o.spp, rows.size(), height,
              double(recorded) * sizeof(LoggedRay) / 1e6, record_seconds);
  std::fflush(stdout);

  // (c) bare Embree, then the two nearfar layers above it, on the same rays.
  const BareEmbree bare(scene->positions(), scene->indices());
  auto bare_closest = [&](const Ray& r) { return bare.intersect(r); };
  auto bare_shadow = [&](const Ray& r) { return bare.occluded(r); };
  // The same bare Embree built a second time: every layer above has its own BVH, in other
  // memory, and two builds of the same triangles trace at rates a few percent apart. This
  // replay's distance from 100% is the noise floor of the wall and CPU ratios below.
  const BareEmbree bare_again(scene->positions(), scene->indices());
  auto again_closest = [&](const Ray& r) { return bare_again.intersect(r); };
  auto again_shadow = [&](const Ray& r) { return bare_again.occluded(r); };
  const EmbreeScene wrapper(scene->positions(), scene->indices());
  auto wrap_closest = [&](const Ray& r) {
    RayHit h;
    return wrapper.intersect(r, &h);
  };
  auto wrap_shadow = [&](const Ray& r) { return wrapper.occluded(r); };
  auto record_closest = [&](const Ray& r) {
    RayCounters c;
    RayHit h;
    return scene->intersect(r, &h, c);
  };
  auto scene_closest = [&](const Ray& r) {
    RayCounters c;
    SurfaceHit h;
    return scene->intersect(r, &h, c);
  };
  auto scene_shadow = [&](const Ray& r) {
    RayCounters c;
    return scene->occluded(r, c);
  };
  // Rounds: every measurement once per round, so that a burst of load elsewhere hits one round
  // of everything rather than all runs of one measurement.
  Replay bare_all, bare_c, bare_s, bare_stream, again_all, wrap_all, record_all, scene_all;
  for (int rep = 0; rep < o.reps; ++rep) {
    if (rep > 0) render_once();
    replay(bare_all, rows, Which::kAll, 1, arena, bare_closest, bare_shadow);
    std::printf("bare %d     %.3f s (%.3f CPU s), %llu rays, %s Mrays/s\n", rep + 1, bare_all.runs.back(),
                bare_all.cpu_runs.back(), (unsigned long long)bare_all.rays,
                mrays(double(bare_all.rays) / bare_all.runs.back()).c_str());
    std::fflush(stdout);
    replay(bare_c, rows, Which::kClosest, 1, arena, bare_closest, bare_shadow);
    replay(bare_s, rows, Which::kShadow, 1, arena, bare_closest, bare_shadow);
    replay_streams(bare_stream, rows, size_t(o.batch), 1, arena, bare);
    replay(again_all, rows, Which::kAll, 1, arena, again_closest, again_shadow);
    replay(wrap_all, rows, Which::kAll, 1, arena, wrap_closest, wrap_shadow);
    replay(record_all, rows, Which::kAll, 1, arena, record_closest, scene_shadow);
    replay(scene_all, rows, Which::kAll, 1, arena, scene_closest, scene_shadow);
  }

  // Other Embree settings on the same rays, after the main rounds (each built once, `reps` runs
  // interleaved with a run of the nearfar settings so that both see the same load).
  Json settings_json = Json::array();
  if (o.embree_settings) {
    std::printf("\n%-28s %9s %11s %9s %11s %9s  %s\n", "Embree settings", "build s", "Mrays/CPUs", "of [0]",
                "hits", "same", "(all recorded rays; best of runs; CPU seconds)");
    std::vector<Replay> other_runs(std::size(kSettings)), base_runs(std::size(kSettings));
    for (size_t k = 0; k < std::size(kSettings); ++k) {
      const BareEmbree other(scene->positions(), scene->indices(), kSettings[k]);
      auto oc = [&](const Ray& r) { return other.intersect(r); };
      auto os = [&](const Ray& r) { return other.occluded(r); };
      for (int rep = 0; rep < o.reps; ++rep) {
        replay(base_runs[k], rows, Which::kAll, 1, arena, bare_closest, bare_shadow);
        replay(other_runs[k], rows, Which::kAll, 1, arena, oc, os);
      }
      const double rel = base_runs[k].rays_per_cpu_second() > 0
                             ? other_runs[k].rays_per_cpu_second() / base_runs[k].rays_per_cpu_second() : 0;
      std::printf("%-28s %9.3f %11s %8.1f%% %11llu %9s\n", kSettings[k].name, other.build_seconds,
                  mrays(other_runs[k].rays_per_cpu_second()).c_str(), 100 * rel,
                  (unsigned long long)other_runs[k].hits, other_runs[k].hits == bare_all.hits ? "yes" : "NO");
      settings_json.push_back({{"name", kSettings[k].name},
                               {"build_seconds", other.build_seconds},
                               {"replay", replay_json(other_runs[k])},
                               {"nearfar_settings_replay", replay_json(base_runs[k])},
                               {"cpu_rate_over_nearfar_settings", rel}});
    }
  }

  const double ratio = bare_all.rays_per_second() > 0 ? best.rays_per_second / bare_all.rays_per_second() : 0;
  const double cpu_ratio =
      bare_all.rays_per_cpu_second() > 0 ? best_cpu.rays_per_cpu_second() / bare_all.rays_per_cpu_second() : 0;
  std::printf("\n%-44s %9s %8s %11s %8s\n", "(best of runs)", "Mrays/s", "of bare", "Mrays/CPUs", "of bare");
  auto line = [&](const char* name, double rps, double rpc) {
    std::printf("%-44s %9s %7.1f%% %11s %7.1f%%\n", name, mrays(rps).c_str(),
                bare_all.rays_per_second() > 0 ? 100 * rps / bare_all.rays_per_second() : 0.0, mrays(rpc).c_str(),
                bare_all.rays_per_cpu_second() > 0 ? 100 * rpc / bare_all.rays_per_cpu_second() : 0.0);
  };
  auto replay_line = [&](const char* name, const Replay& r) {
    line(name, r.rays_per_second(), r.rays_per_cpu_second());
  };
  const std::string render_label = o.integrator + " (render(), image loop)";
  line(render_label.c_str(), best.rays_per_second, best_cpu.rays_per_cpu_second());
  replay_line("bare Embree, recorded rays (all)", bare_all);
  replay_line("  bare closest-hit only (rtcIntersect1)", bare_c);
  replay_line("  bare shadow only (rtcOccluded1)", bare_s);
  replay_line("  bare Embree, a second BVH build (noise)", again_all);
  replay_line("replay via nearfar::EmbreeScene", wrap_all);
  replay_line("replay via Scene::intersect/occluded, RayHit", record_all);
  replay_line("replay via Scene::intersect/occluded", scene_all);
  auto closest_line = [&](const char* name, const Replay& r) {
    std::printf("%-44s %9s %7.1f%% %11s %7.1f%%   (of bare closest-hit only)\n", name, mrays(r.rays_per_second()).c_str(),
                bare_c.rays_per_second() > 0 ? 100 * r.rays_per_second() / bare_c.rays_per_second() : 0.0,
                mrays(r.rays_per_cpu_second()).c_str(),
                bare_c.rays_per_cpu_second() > 0 ? 100 * r.rays_per_cpu_second() / bare_c.rays_per_cpu_second() : 0.0);
  };
  const std::string stream_label = concat("  bare closest-hit, rtcIntersect1M x ", o.batch);
  closest_line(stream_label.c_str(), bare_stream);
  if (best.far_seconds > 0) {
    const double far_rate = best.far_rays / best.far_seconds;
    std::printf("%-44s %9s %7.1f%%                         (of bare closest-hit only; wall, one run's phase)\n",
                "radiance_cache far field (prepare)", mrays(far_rate).c_str(),
                bare_c.rays_per_second() > 0 ? 100 * far_rate / bare_c.rays_per_second() : 0.0);
  }
  const double closest_frac = best.total > 0 ? best.closest / best.total : 0;
  std::printf("\n%s rays: %.0f closest-hit (%.1f%%), %.0f shadow (%.1f%%); %.2f rays/sample\n", o.integrator.c_str(),
              best.closest, 100 * closest_frac, best.shadow, 100 * (1 - closest_frac), rays_per_sample);
  std::printf("bare Embree time split: closest %.3f s, shadow %.3f s (all together %.3f s)\n", bare_c.seconds,
              bare_s.seconds, bare_all.seconds);
  std::printf("ratio %s / bare Embree: %.1f%% wall, %.1f%% per CPU second (path tracer target >= 70%%: %s)\n",
              o.integrator.c_str(), 100 * ratio, 100 * cpu_ratio, ratio >= 0.7 ? "met" : "NOT met");
  const double load_after = load_average();
  std::printf("load average %.2f before, %.2f after (%u cores): wall-clock rates are only comparable within a run\n",
              load_before, load_after, std::thread::hardware_concurrency());

  if (!o.json.empty()) {
    Json runs = Json::array();
    for (const auto& r : path_runs)
      runs.push_back({{"image_seconds", r.image_seconds},
                      {"cpu_seconds", r.cpu_seconds},
                      {"rays", r.total},
                      {"rays_per_second", r.rays_per_second},
                      {"rays_per_cpu_second", r.rays_per_cpu_second()}});
    Json j = {
        {"scene", o.scene},
        {"integrator", o.integrator},
        {"sets", o.sets},
        {"batch", o.batch},
        {"triangles", scene->triangle_count()},
        {"width", width},
        {"height", height},
        {"spp", o.spp},
        {"threads", o.threads},
        {"reps", o.reps},
        {"bvh_build_seconds", scene->timings().build_seconds},
        {"bare_bvh_build_seconds", bare.build_seconds},
        {"path_tracer",
         {{"rays_per_second", best.rays_per_second},
          {"image_seconds", best.image_seconds},
          {"rays_closest", best.closest},
          {"rays_shadow", best.shadow},
          {"rays_total", best.total},
          {"rays_per_sample", rays_per_sample},
          {"rays_per_cpu_second", best_cpu.rays_per_cpu_second()},
          {"runs", runs},
          {"far_field_rays", best.far_rays},
          {"far_field_seconds", best.far_seconds},
          {"stats", best_stats}}},
        {"recorded",
         {{"rays", recorded},
          {"closest", recorded - recorded_shadow},
          {"shadow", recorded_shadow},
          {"spp", record_spp},
          {"row_stride", row_stride},
          {"rows", rows.size()},
          {"max_rays", o.max_rays},
          {"bytes", double(recorded) * sizeof(LoggedRay)}}},
        {"bare_embree", {{"all", replay_json(bare_all)}, {"closest", replay_json(bare_c)}, {"shadow", replay_json(bare_s)},
                         {"closest_stream", replay_json(bare_stream)},
                         {"second_build", replay_json(again_all)}}},
        {"embree_scene_wrapper", replay_json(wrap_all)},
        {"scene_intersect_record", replay_json(record_all)},
        {"scene_intersect", replay_json(scene_all)},
        {"embree_settings", settings_json},
        {"ratio", ratio},
        {"ratio_cpu", cpu_ratio},
        {"load_average", {load_before, load_after}},
        {"hardware_threads", std::thread::hardware_concurrency()},
        {"target_ratio", 0.7},
    };
    write_json_report(o.json, j);
  }
  return 0;
}

}  // namespace
}  // namespace nearfar

int main(int argc, char** argv) {
  return nearfar::bench_main<nearfar::Options>(argc, argv, nearfar::add_options, nearfar::run);
}
