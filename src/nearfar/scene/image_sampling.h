// How the image loop samples the image: which pixels (the crop window, or the whole image), the
// pixel filter, and the camera ray of each pixel sample, drawn from that sample's own sampler.
// Build passes that replay the image's camera rays (the irradiance cache's priming pass) call the
// same sample(), so they trace exactly the rays the image loop will trace.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "nearfar/accel/ray.h"
#include "nearfar/math/sampler.h"
#include "nearfar/scene/pixel_filter.h"

namespace nearfar {

class Camera;

// One camera sample. `sampler` has consumed the filter's 2-D value and is ready for the
// integrator; `film` is the film point (continuous pixels, camera.h), `weight` the filter's
// f / pdf, `ray` the camera ray through `film` (unit direction).
struct CameraSample {
  Sampler sampler;
  Vec2f film;
  float weight = 1;
  Ray ray;
};

class ImageSampling {
 public:
  // `crop`: x0, y0, x1, y1 in pixels, x1/y1 exclusive, inside the camera's image (the render
  // loop checks it first). Without it the window is the whole image. The camera must outlive
  // this object.
  // `filter_sigma`: the Gaussian's standard deviation in pixels (<= 0: filter_radius / 3).
  ImageSampling(const Camera& camera, uint64_t seed, const std::optional<std::array<int, 4>>& crop,
                FilterType filter, float filter_radius, float filter_sigma = 0);

  uint64_t seed() const { return seed_; }
  // The pixels rendered: x0, y0, x1, y1 in image pixels, x1/y1 exclusive.
  const std::array<int, 4>& window() const { return window_; }
  int window_width() const { return window_[2] - window_[0]; }
  int window_height() const { return window_[3] - window_[1]; }
  const PixelFilter& filter() const { return filter_; }
  const Camera& camera() const { return camera_; }

  // Sample `s` of image pixel (px, py): Sampler(seed, px, py, s), whose first 2-D value places
  // the sample by filter importance sampling around the pixel centre.
  CameraSample sample(int px, int py, int s) const;

 private:
  const Camera& camera_;
  uint64_t seed_;
  std::array<int, 4> window_;
  PixelFilter filter_;
};

}  // namespace nearfar
