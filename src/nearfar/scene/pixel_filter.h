// Pixel reconstruction filters, applied by filter importance sampling: each camera sample's
// offset from the pixel centre is drawn from the filter itself, and the sample is weighted by
// f / pdf (exactly 1 for box and tent; for the tabulated filters the true f over the table's
// density: close to 1 for the Gaussian, -1 in the negative lobes of Mitchell and Lanczos). The
// image loop divides each pixel's weighted sum by its sum of weights, so constant factors cancel.
// No sample touches another pixel, so tiles never share pixels and the image does not depend on
// scheduling. All filters are separable products of one 1-D filter in x and y, as in pbrt-v4:
//   box       1 on [-r, r]
//   tent      r - |x| (pbrt's "triangle")
//   gaussian  max(0, g(x) - g(r)), g the normal density of standard deviation sigma
//   mitchell  Mitchell-Netravali (B = C = 1/3) of 2|x| / r
//   lanczos   sinc(x) sinc(x / tau) on [-r, r], tau = 3
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nearfar/math/distribution.h"
#include "nearfar/math/vec.h"

namespace nearfar {

enum class FilterType { kBox, kTent, kGaussian, kMitchell, kLanczos };

class PixelFilter {
 public:
  // radius in pixels, in (0, 16]. `sigma` (pixels) is the Gaussian's standard deviation; <= 0
  // means radius / 3. Mitchell uses pbrt-v4's B = C = 1/3 and Lanczos tau = 3.
  PixelFilter(FilterType type, float radius, float sigma = 0);
  static FilterType parse_type(const std::string& name);  // "box" | "tent" | "gaussian" | "mitchell" | "lanczos"
  // The 1-D filter at offset x (pixels): its value, possibly negative (mitchell, lanczos).
  float evaluate_1d(float x) const;
  // Offset from the pixel centre (pixels) and the sample weight f / pdf.
  Vec2f sample(Vec2f u, float* weight) const;
  FilterType type() const { return type_; }
  float radius() const { return radius_; }
  float sigma() const { return sigma_; }

 private:
  float sample_1d(float u, float* weight) const;
  FilterType type_;
  float radius_, sigma_;
  std::vector<float> table_;  // |f| at the centres of kBins bins over [-radius, radius]
  std::unique_ptr<Distribution1D> table_distribution_;
};

}  // namespace nearfar
