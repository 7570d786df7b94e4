#include "nearfar/integrators/radiance_cache/far_range_weights.h"

#include <gtest/gtest.h>

#include <algorithm>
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
  EXPECT_GT(covering[0].second, 1.0f * 0.999f);
  EXPECT_GT(covering[1].second, 0.5f * 0.98f);
  EXPECT_GT(covering[2].second, 0.25f * 0.98f);
  EXPECT_LE(covering[1].second, 0.5f);
}

TEST(RangeWeights, RecordsAcrossAChangeLoseTheirWeight) {
  // Four times as bright, at 2/3 of the dark record's weight: the reference is
  // (1 + (2/3)^4 x 4) / (1 + (2/3)^4) = 1.495, d = (4 - 1.495) / (0.3 x (4 + 1.495) / 2) for
  // the bright record, (1 - 1.495) / (0.3 x (1 + 1.495) / 2) for the dark one.
  const FarFieldRecord dark = constant_record(Vec3f(0.0f), 1.0f), bright = constant_record(Vec3f(1, 0, 0), 4.0f);
  CoveringRecords covering = {{&bright, 0.6f}, {&dark, 0.9f}};
  apply_range_weights(&covering, Vec3f(0, 1, 0), 0.3f);
  const double q = std::pow(2.0 / 3.0, 4.0), ref = (1 + 4 * q) / (1 + q);
  const double d_bright = (4 - ref) / (0.15 * (4 + ref)), d_dark = (1 - ref) / (0.15 * (1 + ref));
  EXPECT_NEAR(covering[0].second, 0.6 * std::exp(-0.5 * d_bright * d_bright), 1e-5);
  EXPECT_NEAR(covering[1].second, 0.9 * std::exp(-0.5 * d_dark * d_dark), 1e-5);
  // The bright record's share of the blend: 40% before, under 2% after.
  EXPECT_LT(covering[0].second / (covering[0].second + covering[1].second), 0.02f);
  // Off, or a single record: unchanged.
  CoveringRecords off = {{&bright, 0.6f}, {&dark, 0.9f}};
  apply_range_weights(&off, Vec3f(0, 1, 0), 0.0f);
  EXPECT_FLOAT_EQ(off[0].second, 0.6f);
  CoveringRecords one = {{&bright, 0.6f}};
  apply_range_weights(&one, Vec3f(0, 1, 0), 0.3f);
  EXPECT_FLOAT_EQ(one[0].second, 0.6f);
}

TEST(RangeWeights, NoisyRecordsWidenTheKernel) {
  // 70% apart: a change for records of 2% standard error (b keeps 0.24 of its weight), less of
  // one for records of 15%, whose kernel is sqrt(0.3^2 + 4 (0.15^2 + 0.15^2)) = 0.52 wide (0.61).
  auto with_error = [](FarFieldRecord r, float e) { r.relative_error = e; return r; };
  const FarFieldRecord a = constant_record(Vec3f(0.0f), 1.0f), b = constant_record(Vec3f(1, 0, 0), 1.7f);
  auto weight_of_b = [&](float error) {
    const FarFieldRecord na = with_error(a, error), nb = with_error(b, error);
    CoveringRecords covering = {{&na, 1.0f}, {&nb, 0.1f}};  // the reference: about a's value
    apply_range_weights(&covering, Vec3f(0, 1, 0), 0.3f);
    return covering[1].second / 0.1f;
  };
  const float quiet = weight_of_b(0.02f), noisy = weight_of_b(0.15f);
  const double ref = (1 + 1e-4 * 1.7) / (1 + 1e-4), width = std::sqrt(0.09 + 4 * (2 * 0.0225));
  const double d = (1.7 - ref) / (width * 0.5 * (1.7 + ref));
  EXPECT_NEAR(noisy, std::exp(-0.5 * d * d), 1e-5);
  EXPECT_LT(quiet, 0.3f);
  EXPECT_GT(noisy, 0.55f);
}

TEST(FarFieldIndex, RangeKernelKeepsAStepOfTheFarFieldSharp) {
  // Records every 0.25 along x (cluster radius 0.125, reach 3 x that), radiance 1 for x < 0 and
  // 4 beyond: a query at x = -0.1 (nearest record at -0.125, dark) takes the dark side's value
  // with the kernel; the plain (linear) interpolation blurs the step into it.
  std::vector<FarFieldRecord> records;
  for (int i = -8; i < 8; ++i) {
    const float x = (float(i) + 0.5f) * 0.25f;
    records.push_back(constant_record(Vec3f(x, 0, 0), x < 0 ? 1.0f : 4.0f, 0.375f));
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
    smooth.push_back(constant_record(Vec3f(px, 0, 0), 1.0f + 0.05f * px, 0.375f));
  }
  const FarFieldIndex smooth_plain(smooth, FarInterpolation::kLinear),
      smooth_ranged(smooth, FarInterpolation::kLinear, 1, 1, 0.3f);
  for (float q : {-0.6f, -0.1f, 0.3f}) {
    const float a = smooth_plain.radiance(Vec3f(q, 0, 0), n, &fallback).c[0].x;
    const float b = smooth_ranged.radiance(Vec3f(q, 0, 0), n, &fallback).c[0].x;
    EXPECT_NEAR(b, a, 0.002f * a) << q;
  }
}

TEST(FarFieldIndex, RangeKernelIsContinuousWhereTheNearestRecordChanges) {
  // Rows of records 0.25 apart whose far field rises by 60% from one to the next: crossing the
  // middle between two of them, where the nearest record changes, the result moves smoothly:
  // 0.0026 per step of 0.001 at most (the slope's own), where a reference taken from the nearest
  // record alone jumps by 0.018.
  std::vector<FarFieldRecord> records;
  for (int i = -4; i < 4; ++i) {
    const float x = (float(i) + 0.5f) * 0.25f;
    records.push_back(constant_record(Vec3f(x, 0, 0), std::pow(1.6f, float(i)), 0.375f));
  }
  const FarFieldIndex index(records, FarInterpolation::kLinear, 1, 1, 0.3f);
  bool fallback = true;
  float previous = index.radiance(Vec3f(-0.05f, 0, 0), Vec3f(0, 1, 0), &fallback).c[0].x, largest_step = 0;
  for (int k = 1; k <= 100; ++k) {
    const float value = index.radiance(Vec3f(-0.05f + 0.001f * float(k), 0, 0), Vec3f(0, 1, 0), &fallback).c[0].x;
    largest_step = std::max(largest_step, std::abs(value - previous));
    previous = value;
  }
  EXPECT_LT(largest_step, 0.01f);
}

}  // namespace
}  // namespace nearfar
