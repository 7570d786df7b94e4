#include "nearfar/scene/pixel_filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nearfar/util/error.h"

namespace nearfar {
namespace {

// The weighted sample distribution must reproduce the filter: E[w g(x)] = integral f g / integral f.
// Checked with g = x^2 (the filter's variance) against closed forms.
double weighted_variance(const PixelFilter& filter) {
  double sum = 0, wsum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const Vec2f u{(i + 0.5f) / n, 0.5f};
    float w = 0;
    const Vec2f d = filter.sample(u, &w);
    sum += w * d.x * d.x;
    wsum += w;
  }
  return sum / wsum;
}

TEST(PixelFilter, BoxTentGaussianVariances) {
  const float r = 1.5f;
  EXPECT_NEAR(weighted_variance(PixelFilter(FilterType::kBox, r)), r * r / 3, 1e-3);
  EXPECT_NEAR(weighted_variance(PixelFilter(FilterType::kTent, r)), r * r / 6, 1e-3);
  // Gaussian sigma = r/3 truncated at r (minus its edge value): integrate numerically.
  const double sigma = r / 3.0, edge = std::exp(-r * r / (2 * sigma * sigma));
  double num = 0, den = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = -r + 2 * r * (i + 0.5) / 100000;
    const double f = std::exp(-x * x / (2 * sigma * sigma)) - edge;
    num += f * x * x;
    den += f;
  }
  EXPECT_NEAR(weighted_variance(PixelFilter(FilterType::kGaussian, r)), num / den, 2e-3);
}

TEST(PixelFilter, SamplesStayInsideTheRadius) {
  for (FilterType t : {FilterType::kBox, FilterType::kTent, FilterType::kGaussian}) {
    PixelFilter f(t, 0.75f);
    for (int i = 0; i <= 1000; ++i) {
      float w = 0;
      const Vec2f d = f.sample({std::min(i / 1000.0f, 0x1.fffffep-1f), 0.3f}, &w);
      EXPECT_LE(std::fabs(d.x), 0.75f + 1e-6f);
      EXPECT_GE(w, 0.0f);
    }
  }
}

TEST(PixelFilter, RejectsBadInput) {
  EXPECT_THROW(PixelFilter(FilterType::kBox, 0.0f), Error);
  EXPECT_THROW(PixelFilter::parse_type("mitchell"), Error);
}

}  // namespace
}  // namespace nearfar
