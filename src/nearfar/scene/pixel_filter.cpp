#include "nearfar/scene/pixel_filter.h"

#include <cmath>

#include "nearfar/util/error.h"

namespace nearfar {
namespace {
constexpr int kGaussianBins = 256;

float gaussian(float x, float sigma) { return std::exp(-x * x / (2 * sigma * sigma)); }
}  // namespace

PixelFilter::PixelFilter(FilterType type, float radius) : type_(type), radius_(radius) {
  if (!(radius > 0) || radius > 16) throw Error(concat("pixel filter radius must be in (0, 16], got ", radius));
  if (type == FilterType::kGaussian) {
    const float sigma = radius / 3.0f;
    // Subtracting the value at the radius makes the truncated filter reach 0 continuously.
    const float edge = gaussian(radius, sigma);
    for (int i = 0; i < kGaussianBins; ++i) {
      const float x = -radius + 2 * radius * (i + 0.5f) / kGaussianBins;
      gaussian_.push_back(std::max(0.0f, gaussian(x, sigma) - edge));
    }
    gaussian_distribution_ = std::make_unique<Distribution1D>(gaussian_);
  }
}

FilterType PixelFilter::parse_type(const std::string& name) {
  if (name == "box") return FilterType::kBox;
  if (name == "tent") return FilterType::kTent;
  if (name == "gaussian") return FilterType::kGaussian;
  throw Error(concat("unknown pixel filter '", name, "'; expected one of: box, tent, gaussian"));
}

float PixelFilter::sample_1d(float u, float* weight) const {
  *weight = 1.0f;
  switch (type_) {
    case FilterType::kBox:
      return (2 * u - 1) * radius_;
    case FilterType::kTent:  // inverse CDF of the triangle on [-r, r]
      return u < 0.5f ? radius_ * (std::sqrt(2 * u) - 1) : radius_ * (1 - std::sqrt(2 - 2 * u));
    case FilterType::kGaussian: {
      float pdf = 0;
      size_t bin = 0;
      const float x01 = gaussian_distribution_->sample_continuous(u, &pdf, &bin);
      const float x = -radius_ + 2 * radius_ * x01;
      // The piecewise-constant table is the density sampled; weight by the true filter over it.
      const float sigma = radius_ / 3.0f;
      const float f = std::max(0.0f, gaussian(x, sigma) - gaussian(radius_, sigma));
      const float table = gaussian_[bin];
      *weight = table > 0 ? f / table : 0.0f;
      return x;
    }
  }
  return 0;
}

Vec2f PixelFilter::sample(Vec2f u, float* weight) const {
  float wx = 1, wy = 1;
  const float x = sample_1d(u.x, &wx), y = sample_1d(u.y, &wy);
  *weight = wx * wy;
  return {x, y};
}

}  // namespace nearfar
