// What a build pass (an integrator's or a secondary source's prepare()) may use: how the image
// will be sampled, a cancel flag to poll, and the statistics to add its phases to. prepare()
// runs once before the image loop, in the render's task arena (it may use every thread).
#pragma once

#include <atomic>

#include "nearfar/scene/image_sampling.h"

namespace nearfar {

class Stats;

struct PrepareContext {
  // The seed, the pixel window, the filter and the camera rays the image loop will use: caches
  // that place records where the camera looks replay exactly those rays.
  const ImageSampling& image;
  const std::atomic<bool>* cancel;  // may be null
  Stats& stats;
  int spp = 0;  // camera samples per pixel the image loop will take (0: not known)
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
};

}  // namespace nearfar
