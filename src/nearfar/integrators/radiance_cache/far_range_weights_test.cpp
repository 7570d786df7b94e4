#include "nearfar/integrators/radiance_cache/far_range_weights.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nearfar/integrators/radiance_cache/far_field_index.h"

namespace nearfar {
namespace {

// A record on the plane y = 0 facing up, of constant radiance `value` (its SH's first
// coefficient), reaching `radius`.
FarFieldRecord constant_record(Vec3f p, float value, float radius = 2) {
  FarFieldRecord r;
  r.position = p;
  r.normal = Vec3f(0, 1, 0);
  r.cluster_radius = radius / 3;
  r.radius = radius;
  r.radiance.c[0] = Rgb(value);
  return r;
}

TEST(RangeWeights, RecordsThatAgreeWithinNoiseKeepTheirWeights) {
  // 4% and 3% from the nearest record: a 2048-ray record's noise, not a change of the far field.
  const FarFieldRecord a = constant_record(Vec3f(0.0f), 1.0f), b = constant_record(Vec3f(1, 0, 0), 1.04f),
                       c = constant_record(Vec3f(0, 0, 1), 0.97f);
  CoveringRecords covering = {{&a, 1.0f}, {&b, 0.5f}, {&c, 0.25f}};
  apply_range_weights(&covering, Vec3f(0, 1, 0), 0.3f);
  EXPECT_FLOAT_EQ(covering[0].second, 1.0f);  // the reference itself
  const float d_b = 0.04f / (0.3f * 0.5f * 2.04f);
  EXPECT_NEAR(covering[1].second, 0.5f * std::exp(-0.5f * d_b * d_b), 1e-6f);
  EXPECT_GT(covering[1].second, 0.5f * 0.98f);
  EXPECT_GT(covering[2].second, 0.25f * 0.98f);
}

TEST(RangeWeights, RecordsAcrossAChangeLoseTheirWeight) {
  // Four times as bright: d = 3 / (0.3 x 2.5) = 4, the weight times exp(-8).
  const FarFieldRecord dark = constant_record(Vec3f(0.0f), 1.0f), bright = constant_record(Vec3f(1, 0, 0), 4.0f);
  CoveringRecords covering = {{&bright, 0.6f}, {&dark, 0.9f}};
  apply_range_weights(&covering, Vec3f(0, 1, 0), 0.3f);
  EXPECT_FLOAT_EQ(covering[1].second, 0.9f);
  EXPECT_NEAR(covering[0].second, 0.6f * std::exp(-8.0f), 1e-7f);
  // Off, or a single record: unchanged.
  CoveringRecords off = {{&bright, 0.6f}, {&dark, 0.9f}};
  apply_range_weights(&off, Vec3f(0, 1, 0), 0.0f);
  EXPECT_FLOAT_EQ(off[0].second, 0.6f);
  CoveringRecords one = {{&bright, 0.6f}};
  apply_range_weights(&one, Vec3f(0, 1, 0), 0.3f);
  EXPECT_FLOAT_EQ(one[0].second, 0.6f);
}

TEST(FarFieldIndex, RangeKernelKeepsAStepOfTheFarFieldSharp) {
  // Records every 0.25 along x, radiance 1 for x < 0 and 4 beyond, each reaching 1: a query at
  // x = -0.1 (nearest record at 0 - 0.125 = dark) takes the dark side's value with the kernel;
  // the plain (linear) interpolation blurs the step into it.
  std::vector<FarFieldRecord> records;
  for (int i = -8; i < 8; ++i) {
    const float x = (float(i) + 0.5f) * 0.25f;
    records.push_back(constant_record(Vec3f(x, 0, 0), x < 0 ? 1.0f : 4.0f, 1.0f));
  }
  const FarFieldIndex plain(records, FarInterpolation::kLinear), ranged(records, FarInterpolation::kLinear, 1, 1, 0.3f);
  bool fallback = true;
  const Vec3f x(-0.1f, 0, 0), n(0, 1, 0);
  const float blurred = plain.radiance(x, n, &fallback).c[0].x;
  EXPECT_GT(blurred, 1.5f);
  EXPECT_NEAR(ranged.radiance(x, n, &fallback).c[0].x, 1.0f, 0.01f);
  EXPECT_FALSE(fallback);
  // A smooth far field (radiance 1 + 0.05 x) comes out the same within 0.2%.
  std::vector<FarFieldRecord> smooth;
  for (int i = -8; i < 8; ++i) {
    const float px = (float(i) + 0.5f) * 0.25f;
    smooth.push_back(constant_record(Vec3f(px, 0, 0), 1.0f + 0.05f * px, 1.0f));
  }
  const FarFieldIndex smooth_plain(smooth, FarInterpolation::kLinear),
      smooth_ranged(smooth, FarInterpolation::kLinear, 1, 1, 0.3f);
  for (float q : {-0.6f, -0.1f, 0.3f}) {
    const float a = smooth_plain.radiance(Vec3f(q, 0, 0), n, &fallback).c[0].x;
    const float b = smooth_ranged.radiance(Vec3f(q, 0, 0), n, &fallback).c[0].x;
    EXPECT_NEAR(b, a, 0.002f * a) << q;
  }
}

}  // namespace
}  // namespace nearfar
