#include "nearfar/render/render_region.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "nearfar/integrators/integrator.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/image_sampling.h"

namespace nearfar {

RegionPixels render_region(const Scene& scene, const Integrator& integrator, const ImageSampling& image,
                           const RenderSettings& settings, const std::array<int, 4>& region,
                           const RenderControl& control) {
  auto cancelled = [&] { return control.cancel && control.cancel->load(std::memory_order_relaxed); };
  const int w = region[2] - region[0], h = region[3] - region[1];
  RegionPixels out;
  out.image = Image(w, h, 3);
  if (settings.aovs) {
    out.albedo = Image(w, h, 3);
    out.normal = Image(w, h, 3);
    out.depth = Image(w, h, 1);
  }
  if (cancelled()) return out;
  const int ts = settings.tile_size;
  const int tiles_x = (w + ts - 1) / ts, tiles_y = (h + ts - 1) / ts;
  const size_t pixels_total = size_t(w) * h;
  std::atomic<size_t> pixels_done{0};
  std::atomic<uint64_t> closest{0}, shadow{0}, dropped{0}, dropped_aovs{0};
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
          const int px = region[0] + x, py = region[1] + y;
          double sum[3] = {0, 0, 0}, weight_sum = 0;
          double a_sum[3] = {0, 0, 0}, n_sum[3] = {0, 0, 0}, d_sum = 0;
          int aov_hits = 0;
          for (int s = 0; s < settings.spp; ++s) {
            CameraSample cs = image.sample(px, py, s);
            FirstHit first;
            const uint64_t refused_before = rays.refused;
            const Rgb L = integrator.radiance(cs.ray, scene, cs.sampler, rays, settings.aovs ? &first : nullptr);
            // A non-finite sample would poison the pixel, and one that needed a refused ray is
            // wrong: leave it out of the pixel entirely (value and filter weight), and count it.
            if (!is_finite(L) || rays.refused != refused_before) {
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
          for (int c = 0; c < 3; ++c) out.image.at(x, y, c) = weight_sum != 0 ? float(sum[c] / weight_sum) : 0.0f;
          if (settings.aovs && aov_hits > 0) {
            for (int c = 0; c < 3; ++c) {
              out.albedo.at(x, y, c) = float(a_sum[c] / aov_hits);
              out.normal.at(x, y, c) = float(n_sum[c] / aov_hits);
            }
            out.depth.at(x, y, 0) = float(d_sum / aov_hits);
          }
          ++done;
        }
      }
      closest += rays.closest;
      shadow += rays.shadow;
      dropped += tile_dropped;
      dropped_aovs += tile_dropped_aovs;
      const size_t total_done = pixels_done += done;
      if (control.progress) control.progress(total_done, pixels_total);
    }
  });
  out.pixels_done = pixels_done.load();
  out.closest = closest.load();
  out.shadow = shadow.load();
  out.dropped_samples = dropped.load();
  out.dropped_aov_samples = dropped_aovs.load();
  return out;
}

}  // namespace nearfar
