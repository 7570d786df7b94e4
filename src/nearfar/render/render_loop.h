// The image loop: tiles over the (cropped) image, in parallel with oneTBB, one Sobol sampler per
// (seed, pixel, sample), so that the same seed gives the same image at any thread count.
// Cancellation is polled between pixel rows; what was finished is kept and flagged. The pixel
// loop after prepare() is render_region.h.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "nearfar/image/image.h"
#include "nearfar/scene/pixel_filter.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Integrator;
class Scene;
class Logger;

struct RenderSettings {
  int spp = 16;
  uint64_t seed = 0;
  int threads = 0;                          // 0: all cores
  std::optional<std::array<int, 4>> crop;   // x0, y0, x1, y1 in pixels, x1/y1 exclusive
  FilterType filter = FilterType::kBox;
  float filter_radius = 0.5f;               // pixels
  float filter_sigma = 0;                   // gaussian: standard deviation in pixels; <= 0: radius / 3
  bool aovs = true;                         // albedo, normal, depth
  int tile_size = 16;
};

struct RenderControl {
  const std::atomic<bool>* cancel = nullptr;  // set to stop; finished pixels are kept
  // Called after each tile with (finished pixels, total pixels); must be thread-safe.
  std::function<void(size_t, size_t)> progress;
};

struct RenderResult {
  Image image;                          // RGB, the crop window (or the whole image)
  std::map<std::string, Image> aovs;    // "albedo" (RGB), "normal" (XYZ), "depth" (Z)
  Json stats;
  bool cancelled = false;
  size_t pixels_done = 0, pixels_total = 0;
  std::array<int, 4> window{0, 0, 0, 0};  // x0, y0, x1, y1 rendered
};

// Validates settings against the scene (crop inside the image, spp >= 1); throws Error.
void check_render_settings(const RenderSettings& settings, const Scene& scene);

RenderResult render(const Scene& scene, Integrator& integrator, const RenderSettings& settings,
                    const RenderControl& control);

}  // namespace nearfar
