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

// The weighted second moment of a tabulated filter against the integral of the filter itself.
double integrated_variance(const PixelFilter& f) {
  double num = 0, den = 0;
  const double r = f.radius();
  for (int i = 0; i < 100000; ++i) {
    const double x = -r + 2 * r * (i + 0.5) / 100000;
    const double v = f.evaluate_1d(float(x));
    num += v * x * x;
    den += v;
  }
  return num / den;
}

TEST(PixelFilter, GaussianSigmaMitchellLanczosReproduceTheirMoments) {
  // pbrt-v4's defaults: gaussian radius 1.5 sigma 0.5, mitchell radius 2, lanczos radius 4.
  const auto check = [](const PixelFilter& f) {
    EXPECT_NEAR(weighted_variance(f), integrated_variance(f), 2e-3) << int(f.type()) << " r " << f.radius();
  };
  check(PixelFilter(FilterType::kGaussian, 1.5f, 0.5f));
  check(PixelFilter(FilterType::kGaussian, 2.0f, 0.3f));
  check(PixelFilter(FilterType::kMitchell, 2.0f));
  check(PixelFilter(FilterType::kLanczos, 4.0f));
  // A sigma of 0.5 at radius 1.5 is the default radius / 3 of nearfar's gaussian.
  EXPECT_EQ(PixelFilter(FilterType::kGaussian, 1.5f).sigma(), 0.5f);
}

TEST(PixelFilter, MitchellAndLanczosValues) {
  // Mitchell-Netravali B = C = 1/3 at the centre: (6 - 2B) / 6 = 8/9; zero at r/2 * 2 = 2 units.
  const PixelFilter m(FilterType::kMitchell, 2.0f);
  EXPECT_NEAR(m.evaluate_1d(0), 8.0f / 9.0f, 1e-6f);
  EXPECT_NEAR(m.evaluate_1d(1.0f), 1.0f / 18.0f, 1e-6f);  // (x = 1): (-18 + 12B + 6C + 12 - 9B - 6C + 6 - 2B) / 6 = B / 6
  EXPECT_LT(m.evaluate_1d(1.5f), 0.0f);                   // the negative lobe
  EXPECT_EQ(m.evaluate_1d(2.01f), 0.0f);
  const PixelFilter l(FilterType::kLanczos, 4.0f);
  EXPECT_NEAR(l.evaluate_1d(0), 1.0f, 1e-6f);
  EXPECT_NEAR(l.evaluate_1d(1.0f), 0.0f, 1e-6f);
  const float x = 0.5f, expected = std::sin(kPi * x) / (kPi * x) * std::sin(kPi * x / 3) / (kPi * x / 3);
  EXPECT_NEAR(l.evaluate_1d(x), expected, 1e-6f);
  // Samples in the negative lobes carry negative weights.
  bool negative = false;
  for (int i = 0; i < 1000; ++i) {
    float w = 0;
    m.sample({(i + 0.5f) / 1000, 0.5f}, &w);
    negative |= w < 0;
  }
  EXPECT_TRUE(negative);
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
  EXPECT_THROW(PixelFilter::parse_type("sinc"), Error);
  EXPECT_THROW(PixelFilter(FilterType::kGaussian, 1.0f, INFINITY), Error);
}

}  // namespace
}  // namespace nearfar
