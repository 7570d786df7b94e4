// Translational gradients of a far-field record's SH (issue 14: a sparser, smoother far field).
//
// A record's rays leave from random shading points of its cluster, so the single-point stratified
// gradient of Ward & Heckbert (and Krivanek et al. 2005 for SH) does not apply. Instead the rays
// themselves say how the radiance changes across the cluster: with the record's SH c_k fixed
// (the Monte Carlo projection), fit the linear model
//
//   L(w, P + d) ~ sum_k (c_k + g_k . d) Y_k(w)
//
// to the rays (w_j, d_j = origin_j - P, L_j) by least squares on the residuals
// L_j - sum_k c_k Y_k(w_j): 9 x 3 unknowns per channel. Offsets are normalised by the cluster
// radius, and a ridge of kGradientRidge of the mean normal-matrix diagonal shrinks directions the
// origins do not span (the normal direction of a flat cluster) to zero gradient. Rays only see
// each origin's upper hemisphere; the model's lower half is left to the ridge.
//
// The look-up (far_field_index.h) then extrapolates each record to the query point before the
// Gaussian-weighted mean: c_k(x) = c_k + g_k . (x - P), with |x - P| limited.
//
// Measured (issue 14): it removes most of the bias on curved surfaces (the bunny's -1.4%) but its
// noise costs more on flat walls and floors than it gains, whatever the ridge (1e-3 to 1) or the
// limit (0.5 to 3 radii): an option, off by default (settings.h, docs/integrators.md).
#pragma once

#include <array>
#include <vector>

#include "nearfar/math/sh.h"

namespace nearfar {

// d[a].c[k] = d c_k / d x_a along world axis a, radiance per scene unit.
struct ShGradient {
  std::array<ShRgb, 3> d{};
};

// base + the gradient times offset, coefficient by coefficient.
ShRgb extrapolate(const ShRgb& base, const ShGradient& gradient, Vec3f offset);

// Collects a record's rays, then fits the gradient once the record's SH is known.
class ShGradientFit {
 public:
  // The ridge, as a fraction of the mean diagonal of the normal matrix (offsets normalised by the
  // cluster radius). Chosen by the gradient-vs-finite-difference test and the bench.
  static constexpr double kGradientRidge = 1e-3;
  // The look-up carries a gradient at most this many cluster radii from the record's centre
  // (the default scene at alpha_fraction 0.03: relMSE against a 1024-ray gather 0.00177 with no
  // limit, 0.00106 with 0.5; 0.00099 without gradients).
  static constexpr float kMaxExtrapolation = 0.5f;

  void add(Vec3f w, Vec3f offset, Rgb radiance) { samples_.push_back({w, offset, radiance}); }
  // The gradient of `base` over a cluster of radius `cluster_radius`: zero for a single point.
  ShGradient solve(const ShRgb& base, float cluster_radius) const;

 private:
  struct Sample {
    Vec3f w, offset;
    Rgb radiance;
  };
  std::vector<Sample> samples_;
};

}  // namespace nearfar
