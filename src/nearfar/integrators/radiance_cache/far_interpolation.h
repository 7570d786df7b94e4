// Local linear weights for the far field's interpolation (far_field_index.h).
//
// The records' Gaussian-weighted mean (method.md 3.3) is a Nadaraya-Watson kernel estimate: where
// every covering record lies on one side of the query (at a wall-floor edge, at the border of a
// surface), it extrapolates a constant and is biased by the far field's slope. On the sunlit
// dragon room the wall just above the floor came out up to 11% too bright: the irradiance falls
// towards the edge, and every record there sits above it (docs/integrators.md).
//
// Local linear regression in the query's tangent plane removes that bias: fitting
// c_i ~ a + b . d_i (d_i the record's offset from the query in the plane, weighted by w_i) and
// keeping a is the same as re-weighting each record by
//     w_i (1 - (d_i - mu) . S^-1 mu),
// with mu and S the weighted mean and covariance of the offsets. A linear far field is then
// reproduced exactly, and records placed symmetrically about the query keep their weights.
//
// Two safeguards keep it from amplifying record noise:
//   - a ridge, a fraction kRidge of the records' mean squared cluster radius, added to S, so
//     that records along a line (one row of clusters) do not give an unbounded slope across it;
//   - each factor clamped to [0, kMaxFactor]: weights stay non-negative, so the result is still a
//     convex combination of the records (never negative, never beyond their range).
// The result is exact for a linear field only while no factor is clamped.
#pragma once

#include "nearfar/math/frame.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class TangentLinearWeights {
 public:
  static constexpr float kRidge = 0.1f;
  static constexpr float kMaxFactor = 2.0f;

  // x: the query point; n: its unit normal (the plane the offsets are measured in).
  TangentLinearWeights(Vec3f x, Vec3f n) : x_(x), frame_(n) {}

  // First pass: every record that will be weighted, with its Gaussian weight w > 0.
  void add(Vec3f position, float cluster_radius, float w);
  // After the first pass: the slope correction (none when no record was added).
  void solve();
  // Second pass: the record's weight after the correction (>= 0).
  float weight(Vec3f position, float w) const;

 private:
  Vec3f x_;
  Frame frame_;
  double sum_w_ = 0, sum_x_ = 0, sum_y_ = 0, sum_xx_ = 0, sum_xy_ = 0, sum_yy_ = 0, sum_r2_ = 0;
  float mu_x_ = 0, mu_y_ = 0, g_x_ = 0, g_y_ = 0;
};

}  // namespace nearfar
