#include "nearfar/render/render_loop.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/memory_estimate.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/error.h"
#include "nearfar/util/stats.h"
#include "nearfar/util/timing.h"

namespace nearfar {

void check_render_settings(const RenderSettings& s, const Scene& scene) {
  if (s.spp < 1) throw Error(concat("spp must be >= 1, got ", s.spp));
  if (s.threads < 0) throw Error(concat("threads must be >= 0 (0: all cores), got ", s.threads));
  if (s.tile_size < 1) throw Error("tile size must be >= 1");
  if (s.crop) {
    const auto& c = *s.crop;
    const int w = scene.camera().width(), h = scene.camera().height();
    if (c[0] < 0 || c[1] < 0 || c[2] > w || c[3] > h || c[0] >= c[2] || c[1] >= c[3])
      throw Error(concat("crop ", c[0], ",", c[1], ",", c[2], ",", c[3],
                         " must satisfy 0 <= x0 < x1 <= ", w, " and 0 <= y0 < y1 <= ", h));
  }
}

RenderResult render(const Scene& scene, Integrator& integrator, const RenderSettings& settings,
                    const RenderControl& control) {
  check_render_settings(settings, scene);
  Stats stats;
  const auto total_start = std::chrono::steady_clock::now();
  const int threads = settings.threads > 0 ? settings.threads
                                           : int(std::max(1u, std::thread::hardware_concurrency()));
  tbb::task_arena arena(threads);
  auto cancelled = [&] { return control.cancel && control.cancel->load(std::memory_order_relaxed); };

  RenderResult result;
  const ImageSampling image(scene.camera(), settings.seed, settings.crop, settings.filter, settings.filter_radius,
                            settings.filter_sigma);
  check_render_memory(integrator, size_t(image.window_width()) * size_t(image.window_height()), settings.aovs,
                      image.window_width(), image.window_height());
  const uint64_t refused_before = scene.refused_rays();
  {
    ScopedTimer timer(stats, "prepare");
    PrepareContext context{image, control.cancel, stats};
    arena.execute([&] { integrator.prepare(scene, context); });
  }

  const std::array<int, 4>& window = image.window();
  result.window = window;
  const int w = image.window_width(), h = image.window_height();
  result.image = Image(w, h, 3);
  Image albedo, normal, depth;
  if (settings.aovs) {
    albedo = Image(w, h, 3);
    normal = Image(w, h, 3);
    depth = Image(w, h, 1);
  }
  const int ts = settings.tile_size;
  const int tiles_x = (w + ts - 1) / ts, tiles_y = (h + ts - 1) / ts;
  std::atomic<size_t> pixels_done{0};
  std::atomic<uint64_t> closest{0}, shadow{0}, dropped{0}, dropped_aovs{0};
  result.pixels_total = size_t(w) * h;

  const auto image_start = std::chrono::steady_clock::now();
  if (!cancelled()) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& r) {
        for (int tile = r.begin(); tile != r.end(); ++tile) {
          if (cancelled()) return;
          RayCounters rays;
          const int tx = tile % tiles_x, ty = tile / tiles_x;
          const int x_end = std::min(w, (tx + 1) * ts), y_end = std::min(h, (ty + 1) * ts);
          size_t done = 0;
          uint64_t tile_dropped = 0, tile_dropped_aovs = 0;
          for (int y = ty * ts; y < y_end && !cancelled(); ++y) {
            for (int x = tx * ts; x < x_end; ++x) {
              const int px = window[0] + x, py = window[1] + y;
              double sum[3] = {0, 0, 0}, weight_sum = 0;
              double a_sum[3] = {0, 0, 0}, n_sum[3] = {0, 0, 0}, d_sum = 0;
              int aov_hits = 0;
              for (int s = 0; s < settings.spp; ++s) {
                CameraSample cs = image.sample(px, py, s);
                FirstHit first;
                const uint64_t refused_rays = rays.refused;
                const Rgb L = integrator.radiance(cs.ray, scene, cs.sampler, rays, settings.aovs ? &first : nullptr);
                // A non-finite sample would poison the pixel, and one that needed a refused ray is
                // wrong: leave it out of the pixel entirely (value and filter weight), and count it.
                if (!is_finite(L) || rays.refused != refused_rays) {
                  ++tile_dropped;
                  continue;
                }
                for (int c = 0; c < 3; ++c) sum[c] += double(cs.weight) * L[c];
                weight_sum += cs.weight;
                if (first.valid && !(is_finite(first.albedo) && is_finite(first.normal) && std::isfinite(first.depth))) {
                  ++tile_dropped_aovs;
                } else if (first.valid) {
                  ++aov_hits;
                  for (int c = 0; c < 3; ++c) {
                    a_sum[c] += first.albedo[c];
                    n_sum[c] += first.normal[c];
                  }
                  d_sum += first.depth;
                }
              }
              for (int c = 0; c < 3; ++c)
                result.image.at(x, y, c) = weight_sum != 0 ? float(sum[c] / weight_sum) : 0.0f;
              if (settings.aovs && aov_hits > 0) {
                for (int c = 0; c < 3; ++c) {
                  albedo.at(x, y, c) = float(a_sum[c] / aov_hits);
                  normal.at(x, y, c) = float(n_sum[c] / aov_hits);
                }
                depth.at(x, y, 0) = float(d_sum / aov_hits);
              }
              ++done;
            }
          }
          closest += rays.closest;
          shadow += rays.shadow;
          dropped += tile_dropped;
          dropped_aovs += tile_dropped_aovs;
          const size_t total_done = pixels_done += done;
          if (control.progress) control.progress(total_done, result.pixels_total);
        }
      });
    });
  }
  const auto end = std::chrono::steady_clock::now();
  const double image_seconds = seconds_between(image_start, end);
  stats.add_time("image", image_seconds);
  stats.add_time("total", seconds_between(total_start, end));

  result.pixels_done = pixels_done.load();
  result.cancelled = result.pixels_done < result.pixels_total;
  if (settings.aovs) {
    result.aovs["albedo"] = std::move(albedo);
    result.aovs["normal"] = std::move(normal);
    result.aovs["depth"] = std::move(depth);
  }
  integrator.report(stats);
  const double rays_total = double(closest.load() + shadow.load());
  stats.add("rays.closest_hit", double(closest.load()));
  stats.add("rays.shadow", double(shadow.load()));
  stats.add("rays.total", rays_total);
  stats.add("rays_per_second", image_seconds > 0 ? rays_total / image_seconds : 0.0);
  stats.add("samples", double(result.pixels_done) * settings.spp);
  // The guards (accel/ray.h and the sample loop above): rays refused during this render, build
  // passes included (and any other render of this Scene at the same time), and samples left out.
  const uint64_t refused = scene.refused_rays() - refused_before;
  stats.add("rays.refused", double(refused));
  stats.add("samples.dropped", double(dropped.load()));
  stats.add("samples.aov_dropped", double(dropped_aovs.load()));
  Json warnings = Json::array();
  if (refused > 0)
    warnings.push_back(concat(refused, " ray(s) with non-finite or out-of-range origin or direction were refused "
                                       "(never traced); see rays.refused"));
  if (dropped.load() > 0 || dropped_aovs.load() > 0)
    warnings.push_back(concat(dropped.load(), " sample(s) with a non-finite value or a refused ray and ",
                              dropped_aovs.load(), " with non-finite AOVs were left out of their pixels; "
                              "see samples.dropped and samples.aov_dropped"));
  if (!warnings.empty()) stats.set("warnings", warnings);
  stats.add("threads", threads);
  stats.add("memory.scene_bytes", double(scene.memory_bytes()));
  stats.add("memory.peak_resident_bytes", double(peak_resident_memory_bytes()));
  stats.set("integrator", integrator.name());
  stats.set("settings", integrator.settings());
  stats.set("spp", settings.spp);
  stats.set("seed", settings.seed);
  stats.set("cancelled", result.cancelled);
  stats.add_time("scene.load", scene.timings().load_seconds);
  stats.add_time("scene.bvh_build", scene.timings().build_seconds);
  result.stats = stats.to_json();
  return result;
}

}  // namespace nearfar
