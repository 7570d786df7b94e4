#include "nearfar/scene/pixel_filter.h"

#include <cmath>

#include "nearfar/util/error.h"

namespace nearfar {
namespace {

constexpr int kTableBins = 256;
constexpr float kMitchellB = 1.0f / 3.0f, kMitchellC = 1.0f / 3.0f, kLanczosTau = 3.0f;

float gaussian(float x, float sigma) { return std::exp(-x * x / (2 * sigma * sigma)); }

// pbrt-v4's MitchellFilter::Mitchell1D, x in [-2, 2].
float mitchell(float x) {
  const float b = kMitchellB, c = kMitchellC;
  x = std::fabs(x);
  if (x <= 1) return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) / 6;
  if (x <= 2) return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) / 6;
  return 0;
}

float sinc(float x) {
  if (std::fabs(x) < 1e-5f) return 1 - kPi * kPi * x * x / 6;  // its series: no 0 / 0
  return std::sin(kPi * x) / (kPi * x);
}

bool tabulated(FilterType t) { return t == FilterType::kGaussian || t == FilterType::kMitchell || t == FilterType::kLanczos; }

}  // namespace

PixelFilter::PixelFilter(FilterType type, float radius, float sigma)
    : type_(type), radius_(radius), sigma_(sigma > 0 ? sigma : radius / 3.0f) {
  if (!(radius > 0) || radius > 16) throw Error(concat("pixel filter radius must be in (0, 16], got ", radius));
  if (!std::isfinite(sigma) || sigma > 1e3f) throw Error(concat("gaussian filter sigma must be finite and <= 1000, got ", sigma));
  if (tabulated(type)) {
    for (int i = 0; i < kTableBins; ++i)
      table_.push_back(std::fabs(evaluate_1d(-radius + 2 * radius * (i + 0.5f) / kTableBins)));
    table_distribution_ = std::make_unique<Distribution1D>(table_);
  }
}

FilterType PixelFilter::parse_type(const std::string& name) {
  if (name == "box") return FilterType::kBox;
  if (name == "tent") return FilterType::kTent;
  if (name == "gaussian") return FilterType::kGaussian;
  if (name == "mitchell") return FilterType::kMitchell;
  if (name == "lanczos") return FilterType::kLanczos;
  throw Error(concat("unknown pixel filter '", name, "'; expected one of: box, tent, gaussian, mitchell, lanczos"));
}

float PixelFilter::evaluate_1d(float x) const {
  if (std::fabs(x) > radius_) return 0;
  switch (type_) {
    case FilterType::kBox: return 1;
    case FilterType::kTent: return radius_ - std::fabs(x);
    // Subtracting the value at the radius makes the truncated filter reach 0 continuously.
    case FilterType::kGaussian: return std::max(0.0f, gaussian(x, sigma_) - gaussian(radius_, sigma_));
    case FilterType::kMitchell: return mitchell(2 * x / radius_);
    case FilterType::kLanczos: return sinc(x) * sinc(x / kLanczosTau);
  }
  return 0;
}

float PixelFilter::sample_1d(float u, float* weight) const {
  *weight = 1.0f;
  switch (type_) {
    case FilterType::kBox:
      return (2 * u - 1) * radius_;
    case FilterType::kTent:  // inverse CDF of the triangle on [-r, r]
      return u < 0.5f ? radius_ * (std::sqrt(2 * u) - 1) : radius_ * (1 - std::sqrt(2 - 2 * u));
    case FilterType::kGaussian:
    case FilterType::kMitchell:
    case FilterType::kLanczos: {
      float pdf = 0;
      size_t bin = 0;
      const float x01 = table_distribution_->sample_continuous(u, &pdf, &bin);
      const float x = -radius_ + 2 * radius_ * x01;
      // The piecewise-constant |f| table is the density sampled; weight by the true filter over it.
      const float table = table_[bin];
      *weight = table > 0 ? evaluate_1d(x) / table : 0.0f;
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
