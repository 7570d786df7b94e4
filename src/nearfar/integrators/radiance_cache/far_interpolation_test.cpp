// The local linear weights against what a weighted linear fit must give.
#include "nearfar/integrators/radiance_cache/far_interpolation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace nearfar {
namespace {

struct Sample {
  Vec3f position;
  float w;
};

// The weighted mean of f over the samples, with the corrected weights.
template <typename F>
float interpolate(Vec3f x, Vec3f n, const std::vector<Sample>& samples, float cluster_radius, F f,
                  std::vector<float>* weights = nullptr) {
  TangentLinearWeights linear(x, n);
  for (const Sample& s : samples) linear.add(s.position, cluster_radius, s.w);
  linear.solve();
  double sum = 0, wsum = 0;
  for (const Sample& s : samples) {
    const float w = linear.weight(s.position, s.w);
    if (weights) weights->push_back(w);
    sum += double(w) * f(s.position);
    wsum += w;
  }
  return float(sum / wsum);
}

TEST(TangentLinearWeights, ReproduceALinearFieldOffCentre) {
  // Samples on a floor, most of their weight at x > 0 (the query at the origin, near an edge),
  // uneven weights; f linear in the plane. With a tiny cluster radius (ridge) and no factor
  // clamped (they are 1.71, 1.02, 0.77, 0.43, 0.42 here) the fit is exact.
  const std::vector<Sample> samples = {{{-0.1f, 0, 0}, 1.0f},    {{0.1f, 0, 0.1f}, 0.7f},  {{0.05f, 0, -0.1f}, 0.9f},
                                       {{0.2f, 0, 0.05f}, 0.4f}, {{0.15f, 0, -0.05f}, 0.5f}};
  auto f = [](Vec3f p) { return 2.0f + 3.0f * p.x - 1.5f * p.z; };
  std::vector<float> weights;
  EXPECT_NEAR(interpolate(Vec3f(0.0f), Vec3f(0, 1, 0), samples, 1e-4f, f, &weights), 2.0f, 1e-4f);
  EXPECT_NEAR(weights[0] / samples[0].w, 1.715f, 1e-3f);
  // The plain weighted mean for comparison: biased by the slope.
  double sum = 0, wsum = 0;
  for (const Sample& s : samples) { sum += s.w * f(s.position); wsum += s.w; }
  EXPECT_NEAR(sum / wsum, 2.156, 1e-3);
}

TEST(TangentLinearWeights, SymmetricSamplesKeepTheirWeights) {
  // Mirror pairs about the query: mu = 0, so no record is re-weighted.
  const std::vector<Sample> samples = {{{0.1f, 0, 0}, 0.8f}, {{-0.1f, 0, 0}, 0.8f}, {{0, 0, 0.2f}, 0.3f}, {{0, 0, -0.2f}, 0.3f}};
  std::vector<float> weights;
  interpolate(Vec3f(0.0f), Vec3f(0, 1, 0), samples, 0.05f, [](Vec3f) { return 1.0f; }, &weights);
  for (size_t i = 0; i < samples.size(); ++i) EXPECT_NEAR(weights[i], samples[i].w, 1e-6f);
}

TEST(TangentLinearWeights, OffsetsAlongTheNormalDoNotCount) {
  // On a wall (normal +z), offsets along z are out of the plane: samples above and below the
  // plane at the same (x, y) are treated alike.
  const std::vector<Sample> samples = {{{0.1f, 0, 0.3f}, 1.0f}, {{-0.1f, 0, -0.3f}, 1.0f}};
  std::vector<float> weights;
  interpolate(Vec3f(0.0f), Vec3f(0, 0, 1), samples, 0.05f, [](Vec3f) { return 1.0f; }, &weights);
  EXPECT_NEAR(weights[0], 1.0f, 1e-6f);
  EXPECT_NEAR(weights[1], 1.0f, 1e-6f);
}

TEST(TangentLinearWeights, WeightsStayNonNegativeAndBoundedOnALine) {
  // Samples on one line, far to one side of the query: the slope across the line is held by the
  // ridge, and the extrapolation along it by the clamp. Weights are in [0, kMaxFactor w], and
  // the result stays within the samples' range of f.
  std::vector<Sample> samples;
  for (int i = 1; i <= 6; ++i) samples.push_back({Vec3f(0.5f + 0.1f * i, 0, 0), 1.0f / i});
  std::vector<float> weights;
  auto f = [](Vec3f p) { return 1.0f + p.x; };
  const float v = interpolate(Vec3f(0.0f), Vec3f(0, 1, 0), samples, 0.05f, f, &weights);
  for (size_t i = 0; i < samples.size(); ++i) {
    EXPECT_GE(weights[i], 0.0f);
    EXPECT_LE(weights[i], TangentLinearWeights::kMaxFactor * samples[i].w + 1e-6f);
  }
  EXPECT_GE(v, 1.6f - 1e-5f);
  EXPECT_LE(v, 2.1f + 1e-5f);
  EXPECT_TRUE(std::isfinite(v));
}

TEST(TangentLinearWeights, OneSampleOrNoneIsLeftAlone) {
  TangentLinearWeights empty(Vec3f(0.0f), Vec3f(0, 1, 0));
  empty.solve();
  EXPECT_EQ(empty.weight(Vec3f(1, 0, 0), 0.5f), 0.5f);
  TangentLinearWeights one(Vec3f(0.0f), Vec3f(0, 1, 0));
  one.add(Vec3f(0.3f, 0, 0), 0.0f, 1.0f);  // zero radius: no ridge, zero covariance
  one.solve();
  EXPECT_EQ(one.weight(Vec3f(0.3f, 0, 0), 1.0f), 1.0f);
}

}  // namespace
}  // namespace nearfar
