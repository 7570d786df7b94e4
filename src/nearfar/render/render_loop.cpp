#include "nearfar/render/render_loop.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/memory_estimate.h"
#include "nearfar/render/render_region.h"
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

  RenderResult result;
  const ImageSampling image(scene.camera(), settings.seed, settings.crop, settings.filter, settings.filter_radius,
                            settings.filter_sigma);
  check_render_memory(integrator, size_t(image.window_width()) * size_t(image.window_height()), settings.aovs,
                      image.window_width(), image.window_height());
  const uint64_t refused_before = scene.refused_rays();
  {
    ScopedTimer timer(stats, "prepare");
    PrepareContext context{image, control.cancel, stats, settings.spp};
    arena.execute([&] { integrator.prepare(scene, context); });
  }

  const std::array<int, 4>& window = image.window();
  result.window = window;
  result.pixels_total = size_t(image.window_width()) * image.window_height();

  const auto image_start = std::chrono::steady_clock::now();
  RegionPixels pixels;
  arena.execute([&] { pixels = render_region(scene, integrator, image, settings, window, control); });
  result.image = std::move(pixels.image);
  const auto end = std::chrono::steady_clock::now();
  const double image_seconds = seconds_between(image_start, end);
  stats.add_time("image", image_seconds);
  stats.add_time("total", seconds_between(total_start, end));

  result.pixels_done = pixels.pixels_done;
  result.cancelled = result.pixels_done < result.pixels_total;
  if (settings.aovs) {
    result.aovs["albedo"] = std::move(pixels.albedo);
    result.aovs["normal"] = std::move(pixels.normal);
    result.aovs["depth"] = std::move(pixels.depth);
  }
  integrator.report(stats);
  const double rays_total = double(pixels.closest + pixels.shadow);
  stats.add("rays.closest_hit", double(pixels.closest));
  stats.add("rays.shadow", double(pixels.shadow));
  stats.add("rays.total", rays_total);
  stats.add("rays_per_second", image_seconds > 0 ? rays_total / image_seconds : 0.0);
  stats.add("samples", double(result.pixels_done) * settings.spp);
  // The guards (accel/ray.h, render_region.cpp): rays refused during this render, build passes
  // included (and any other render of this Scene at the same time), and samples left out.
  const uint64_t refused = scene.refused_rays() - refused_before;
  stats.add("rays.refused", double(refused));
  stats.add("samples.dropped", double(pixels.dropped_samples));
  stats.add("samples.aov_dropped", double(pixels.dropped_aov_samples));
  Json warnings = Json::array();
  if (refused > 0)
    warnings.push_back(concat(refused, " ray(s) with non-finite or out-of-range origin or direction were refused "
                                       "(never traced); see rays.refused"));
  if (pixels.dropped_samples > 0 || pixels.dropped_aov_samples > 0)
    warnings.push_back(concat(pixels.dropped_samples, " sample(s) with a non-finite value or a refused ray and ",
                              pixels.dropped_aov_samples, " with non-finite AOVs were left out of their pixels; "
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
