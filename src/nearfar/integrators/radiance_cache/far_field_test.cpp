// The far field on its own: record placement, the SH fit against closed forms, and the index's
// interpolation.
#include "nearfar/integrators/radiance_cache/far_field.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/radiance_cache/far_field_index.h"
#include "nearfar/integrators/radiance_cache/record_placement.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::scene_from_json;

std::vector<ShadingPoint> grid_points(int n, float spacing, Vec3f offset, Vec3f normal) {
  std::vector<ShadingPoint> points;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) points.push_back({offset + Vec3f(i * spacing, 0, j * spacing), normal, normal});
  return points;
}

TEST(RecordPlacement, TwoMeansSeparatesTwoGroups) {
  auto points = grid_points(4, 0.01f, Vec3f(0.0f), Vec3f(0, 1, 0));
  const auto far = grid_points(4, 0.01f, Vec3f(5, 0, 0), Vec3f(0, 1, 0));
  points.insert(points.end(), far.begin(), far.end());
  std::vector<uint32_t> ids(points.size());
  for (uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  std::vector<uint32_t> left, right;
  two_means(points, ids, 0.1f, describe_cluster(points, ids), &left, &right);
  ASSERT_EQ(left.size(), 16u);
  ASSERT_EQ(right.size(), 16u);
  const bool left_is_near = points[left[0]].p.x < 1;
  for (uint32_t i : left) EXPECT_EQ(points[i].p.x < 1, left_is_near);
  for (uint32_t i : right) EXPECT_EQ(points[i].p.x < 1, !left_is_near);
}

TEST(RecordPlacement, SplitRule) {
  Cluster small_flat{Vec3f(0.0f), Vec3f(0, 1, 0), 0.05f, 1.0f};
  Cluster large_flat{Vec3f(0.0f), Vec3f(0, 1, 0), 0.5f, 1.0f};
  Cluster small_bent{Vec3f(0.0f), Vec3f(0, 1, 0), 0.05f, 0.2f};
  const float alpha = 0.1f, cos_spread = 0.5f;
  EXPECT_FALSE(should_split(small_flat, alpha, cos_spread, SplitRule::kOr));
  EXPECT_TRUE(should_split(large_flat, alpha, cos_spread, SplitRule::kOr));
  EXPECT_TRUE(should_split(small_bent, alpha, cos_spread, SplitRule::kOr));
  EXPECT_FALSE(should_split(large_flat, alpha, cos_spread, SplitRule::kAnd));
  EXPECT_FALSE(should_split(small_bent, alpha, cos_spread, SplitRule::kAnd));
}

// An open plane under a constant sky of radiance L, gathered by the far field: every record sees
// L over its upper hemisphere. The order-2 SH of that hemispherical step gives E(up) = pi L
// exactly (pi Y00 c00 + 2pi/3 Y10 c10 with c00 = 2 pi Y00, c10 = pi 0.488603), so each record's
// irradiance at its normal must be pi L up to the projection's Monte Carlo error.
constexpr const char* kOpenPlane = R"({
  "camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [16, 16]},
  "shapes": [{"type": "rectangle", "transform": [{"scale": 20}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}}],
  "environment": {"radiance": 0.7}})";

std::unique_ptr<SecondaryRadiance> path_source() {
  SecondarySettings settings;
  settings.source = "path";
  return make_secondary(settings);
}

TEST(FarField, RecordsOfAConstantSkyGiveItsIrradiance) {
  auto scene = scene_from_json(kOpenPlane);
  auto source = path_source();
  const auto points = grid_points(12, 0.05f, Vec3f(-0.3f, 0, -0.3f), Vec3f(0, 1, 0));
  for (FarFit fit : {FarFit::kProjection, FarFit::kLeastSquares}) {
    RadianceCacheSettings settings;
    settings.fit = fit;
    settings.rays_per_record = 2048;
    FarFieldStats stats;
    const auto records = build_far_field(*scene, *source, points, settings, 0.2f, 1, nullptr, &stats);
    ASSERT_FALSE(records.empty());
    for (const auto& r : records) {
      const float e = r.radiance.irradiance(r.normal).x;
      // Projection: unbiased; the estimator of c00 has weight 1/cos (heavy tail): 1.5% budget
      // (measured 0.1-0.3%). Least squares with antipodal zero dummies weighs the step by the
      // cosine density of its samples, which is not the projection: 5.6% dark here (measured
      // 2.0769 for 2.1991), the darkening settings.h documents; budget 7%.
      if (fit == FarFit::kProjection) EXPECT_NEAR(e, kPi * 0.7f, 0.015f * kPi * 0.7f);
      else EXPECT_NEAR(e, kPi * 0.7f * 0.944f, 0.015f * kPi * 0.7f);
      EXPECT_LE(r.cluster_radius, settings.record_max_radius * 0.2f);
    }
  }
}

// far_fill: rays that hit near geometry take the mean of the record's other rays. A black wall
// stands 0.3 beside points on the open plane (alpha = 1): with every wall hit filled (far_fill 5)
// the others all see the sky, so the record holds the sky alone and E(up) = pi L as on the open
// plane; keeping the hits (far_fill 0) the wall's black shows (E(up) 29% darker here).
constexpr const char* kPlaneBesideAWall = R"({
  "camera": {"origin": [0, 3, 3], "target": [0, 0, 0], "resolution": [16, 16]},
  "shapes": [
    {"type": "rectangle", "transform": [{"scale": 20}, {"rotate": [-90, 1, 0, 0]}], "material": {"albedo": 0.5}},
    {"type": "rectangle", "transform": [{"scale": 0.5}, {"rotate": [-90, 0, 1, 0]}, {"translate": [0.3, 0.5, 0]}],
     "material": {"albedo": 0}}],
  "environment": {"radiance": 0.7}})";

TEST(FarField, FilledNearHitsLeaveTheFarFieldAlone) {
  auto scene = scene_from_json(kPlaneBesideAWall);
  auto source = path_source();
  const auto points = grid_points(3, 0.02f, Vec3f(-0.02f, 0, -0.02f), Vec3f(0, 1, 0));
  float e[2];
  for (int fill = 0; fill < 2; ++fill) {
    RadianceCacheSettings settings;
    settings.rays_per_record = 4096;
    settings.far_fill = fill ? 5.0f : 0.0f;
    const auto records = build_far_field(*scene, *source, points, settings, 1.0f, 1, nullptr, nullptr);
    ASSERT_EQ(records.size(), 1u);
    e[fill] = records[0].radiance.irradiance(Vec3f(0, 1, 0)).x;
  }
  EXPECT_NEAR(e[1], kPi * 0.7f, 0.015f * kPi * 0.7f);
  EXPECT_LT(e[0], 0.9f * kPi * 0.7f) << e[0] / (kPi * 0.7f);
}

TEST(FarField, EveryShadingPointIsCoveredAndRecordsAreOrdered) {
  auto scene = scene_from_json(kOpenPlane);
  auto source = path_source();
  const auto points = grid_points(20, 0.05f, Vec3f(-0.5f, 0, -0.5f), Vec3f(0, 1, 0));
  RadianceCacheSettings settings;
  settings.rays_per_record = 16;
  const auto records = build_far_field(*scene, *source, points, settings, 0.1f, 1, nullptr, nullptr);
  uint32_t covered_points = 0;
  for (size_t i = 1; i < records.size(); ++i) EXPECT_LT(records[i - 1].first_point, records[i].first_point);
  for (const auto& r : records) covered_points += r.point_count;
  EXPECT_EQ(covered_points, points.size());
  const FarFieldIndex index(records, FarInterpolation::kLinear);
  for (const auto& p : points) {
    bool fallback = true;
    index.radiance(p.p, p.n, &fallback);
    EXPECT_FALSE(fallback);
  }
}

TEST(FarFieldIndex, InterpolatesWithGaussianWeights) {
  // Two records of constant radiance 1 and 3 at distance 1 apart, R = 2: halfway, the weights
  // are equal (mean 2); at a record's centre the other's weight is exp(-3 / 4).
  auto record = [](Vec3f p, float value) {
    FarFieldRecord r;
    r.position = p;
    r.normal = Vec3f(0, 1, 0);
    r.radius = 2;
    r.radiance.c[0] = Rgb(value);
    return r;
  };
  const std::vector<FarFieldRecord> records = {record(Vec3f(0.0f), 1), record(Vec3f(1, 0, 0), 3)};
  const FarFieldIndex index(records, FarInterpolation::kConstant);
  bool fallback = true;
  EXPECT_NEAR(index.radiance(Vec3f(0.5f, 0, 0), Vec3f(0, 1, 0), &fallback).c[0].x, 2.0f, 1e-5f);
  EXPECT_FALSE(fallback);
  const float w = std::exp(-3.0f / 4.0f);
  EXPECT_NEAR(index.radiance(Vec3f(0.0f), Vec3f(0, 1, 0), &fallback).c[0].x, (1 + 3 * w) / (1 + w), 1e-5f);
  // Outside every influence sphere: the nearest record, flagged.
  EXPECT_NEAR(index.radiance(Vec3f(10, 0, 0), Vec3f(0, 1, 0), &fallback).c[0].x, 3.0f, 0.0f);
  EXPECT_TRUE(fallback);
}

TEST(FarFieldIndex, TiltedRecordsReachLessFar) {
  // Records of radiance 1 (normal +y, as the shading point's) and 3 (normal tilted 60 degrees),
  // each at distance 0.5 from x, R = 2: the tilted one's Gaussian width is R cos^p, cos = 1/2,
  // so its weight is exp(-3 d^2 / (R cos^p)^2) against exp(-3 d^2 / R^2).
  auto record = [](Vec3f p, Vec3f n, float value) {
    FarFieldRecord r;
    r.position = p;
    r.normal = n;
    r.radius = 2;
    r.radiance.c[0] = Rgb(value);
    return r;
  };
  const Vec3f tilted(std::sqrt(3.0f) / 2, 0.5f, 0);
  const std::vector<FarFieldRecord> records = {record(Vec3f(-0.5f, 0, 0), Vec3f(0, 1, 0), 1),
                                               record(Vec3f(0.5f, 0, 0), tilted, 3)};
  bool fallback = true;
  for (float power : {1.0f, 4.0f}) {
    const FarFieldIndex index(records, FarInterpolation::kConstant, 1, power);
    const float s = 2 * std::pow(0.5f, power);
    const float w0 = std::exp(-3 * 0.25f / 4), w1 = std::exp(-3 * 0.25f / (s * s));
    EXPECT_NEAR(index.radiance(Vec3f(0.0f), Vec3f(0, 1, 0), &fallback).c[0].x, (w0 + 3 * w1) / (w0 + w1), 1e-5f)
        << power;
  }
}

TEST(FarFieldIndex, LinearInterpolationFollowsASlopeToTheEdge) {
  // A row of records every 0.1 along x on a floor, radiance 1 + 2 x, each reaching R = 0.3: at
  // the row's end (x = 0) all covering records lie on one side. The Gaussian mean is biased
  // towards the inner records; the local linear fit removes most of that (not all: its factors
  // are clamped at 0, far_interpolation.h) and is exact inside the row. Two rows (z = 0, 0.1)
  // so that the plane's second axis is spanned too.
  std::vector<FarFieldRecord> records;
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i < 10; ++i) {
      FarFieldRecord r;
      r.position = Vec3f(0.1f * i, 0, 0.1f * row);
      r.normal = Vec3f(0, 1, 0);
      r.cluster_radius = 0.05f;
      r.radius = 0.3f;
      r.radiance.c[0] = Rgb(1 + 2 * r.position.x);
      records.push_back(r);
    }
  const FarFieldIndex constant(records, FarInterpolation::kConstant), linear(records, FarInterpolation::kLinear);
  bool fallback = true;
  const Vec3f up(0, 1, 0);
  const float at_edge_constant = constant.radiance(Vec3f(0, 0, 0.05f), up, &fallback).c[0].x;
  const float at_edge_linear = linear.radiance(Vec3f(0, 0, 0.05f), up, &fallback).c[0].x;
  EXPECT_FALSE(fallback);
  EXPECT_GT(at_edge_constant, 1.1f);  // 1.126: the mean sits at x ~ 0.06
  EXPECT_LT(std::fabs(at_edge_linear - 1.0f), 0.3f * (at_edge_constant - 1.0f));  // 1.037
  EXPECT_NEAR(linear.radiance(Vec3f(0.45f, 0, 0.05f), up, &fallback).c[0].x, 1.9f, 1e-3f);
}

TEST(FarFieldIndex, CellsBlendOverTheRecordsThatSawThem) {
  // Two records of two-cell maps, weighed equally halfway between them, prior 1 ray. Cell 0: both
  // saw it with 10 rays (values 1 and 3): the plain mean, 2. Cell 1: only the second saw it
  // (value 5; the first holds its mean, 1, as map.finish fills an empty cell): (1 * 1 + 5 * 11)
  // / (1 + 11). Without coverage, every cell is the plain mean.
  auto record = [](Vec3f p, Rgb cell0, Rgb cell1, float rays1) {
    FarFieldRecord r;
    r.position = p;
    r.normal = Vec3f(0, 1, 0);
    r.radius = 2;
    r.directions = {cell0, cell1};
    r.coverage = {10.0f, rays1};
    return r;
  };
  std::vector<FarFieldRecord> records = {record(Vec3f(0.0f), Rgb(1), Rgb(1), 0), record(Vec3f(1, 0, 0), Rgb(3), Rgb(5), 10)};
  bool fallback = true;
  std::vector<Rgb> cells;
  {
    const FarFieldIndex index(records, FarInterpolation::kConstant, /*cell_prior=*/1);
    index.radiance(Vec3f(0.5f, 0, 0), Vec3f(0, 1, 0), &fallback, &cells);
    ASSERT_EQ(cells.size(), 2u);
    EXPECT_NEAR(cells[0].x, 2.0f, 1e-5f);
    EXPECT_NEAR(cells[1].x, 56.0f / 12.0f, 1e-5f);
  }
  for (auto& r : records) r.coverage.clear();
  const FarFieldIndex plain(records, FarInterpolation::kConstant);
  plain.radiance(Vec3f(0.5f, 0, 0), Vec3f(0, 1, 0), &fallback, &cells);
  EXPECT_NEAR(cells[1].x, 3.0f, 1e-5f);
}

}  // namespace
}  // namespace nearfar
