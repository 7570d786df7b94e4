// The pixels of one region of the render window by an integrator that is already prepared: the
// loop render() runs after prepare(), and what a distributed render runs as one task per tile
// (python/nearfar/distributed). A pixel's value depends only on (scene, integrator state, seed,
// pixel), never on the region it was rendered in, so any split into regions gives the same image.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "nearfar/image/image.h"

namespace nearfar {

class ImageSampling;
class Integrator;
class Scene;
struct RenderControl;
struct RenderSettings;

struct RegionPixels {
  Image image;                  // RGB, region-sized; unfinished pixels stay black
  Image albedo, normal, depth;  // region-sized AOVs; empty without settings.aovs
  size_t pixels_done = 0;
  uint64_t closest = 0, shadow = 0;  // rays traced by the integrator
  // Samples left out of their pixel: a non-finite radiance, or a ray refused by Scene's guard
  // (accel/ray.h) while computing it; and samples whose AOVs alone were non-finite (kept in the
  // image, left out of the AOVs).
  uint64_t dropped_samples = 0, dropped_aov_samples = 0;
};

// Renders the pixels of `region` (x0, y0, x1, y1 in image pixels, x1/y1 exclusive, inside
// image.window()) in tiles of settings.tile_size, in parallel in the caller's task arena; the
// samples of one pixel run in order on one thread (integrators may memo per pixel). Polls
// control.cancel between pixel rows and calls control.progress(done, total) after each tile with
// the region's counts.
RegionPixels render_region(const Scene& scene, const Integrator& integrator, const ImageSampling& image,
                           const RenderSettings& settings, const std::array<int, 4>& region,
                           const RenderControl& control);

}  // namespace nearfar
