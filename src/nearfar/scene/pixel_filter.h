// Pixel reconstruction filters, applied by filter importance sampling: each camera sample's
// offset from the pixel centre is drawn from the filter itself, and the sample is weighted by
// f / pdf (exactly 1 for box and tent, close to 1 for the tabulated Gaussian). No sample touches
// another pixel, so tiles never share pixels and the image does not depend on scheduling.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nearfar/math/distribution.h"
#include "nearfar/math/vec.h"

namespace nearfar {

enum class FilterType { kBox, kTent, kGaussian };

class PixelFilter {
 public:
  // radius in pixels (> 0). Gaussian: sigma = radius / 3, truncated at the radius.
  PixelFilter(FilterType type, float radius);
  static FilterType parse_type(const std::string& name);  // "box" | "tent" | "gaussian"
  // Offset from the pixel centre (pixels) and the sample weight f / pdf.
  Vec2f sample(Vec2f u, float* weight) const;
  FilterType type() const { return type_; }
  float radius() const { return radius_; }

 private:
  float sample_1d(float u, float* weight) const;
  FilterType type_;
  float radius_;
  std::vector<float> gaussian_;          // tabulated 1-D filter over [-radius, radius]
  std::unique_ptr<Distribution1D> gaussian_distribution_;
};

}  // namespace nearfar
