// Linear least squares with N unknowns per RGB channel through the normal equations, solved by
// Cholesky in double precision: minimises sum_j |b_j - a_j . x|^2 + ridge |x|^2 per channel,
// with ridge = ridge_fraction * trace(A^T A) / N (scale-free: the fraction of the mean diagonal).
// A tiny fraction only keeps degenerate sample sets solvable; a larger one shrinks unknowns the
// samples barely determine towards zero. Accumulate rows with add(), then solve().
#pragma once

#include <array>
#include <cmath>

#include "nearfar/math/vec.h"

namespace nearfar {

template <int N>
class RidgeLeastSquares {
 public:
  // One sample: row a (N values) and its RGB target b.
  void add(const std::array<float, N>& a, Rgb b) {
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j <= i; ++j) ata_[i][j] += double(a[i]) * a[j];
      for (int c = 0; c < 3; ++c) atb_[i][c] += double(a[i]) * b[c];
    }
    ++samples_;
  }
  int samples() const { return samples_; }

  // x[i] per channel. All zero when no sample was added.
  std::array<Rgb, N> solve(double ridge_fraction) const {
    std::array<Rgb, N> x{};
    double trace = 0;
    for (int i = 0; i < N; ++i) trace += ata_[i][i];
    if (!(trace > 0)) return x;
    const double ridge = ridge_fraction * trace / N;
    // Lower-triangular Cholesky factor of A^T A + ridge I (the lower triangle is what add() fills).
    std::array<std::array<double, N>, N> l{};
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j <= i; ++j) {
        double s = ata_[i][j] + (i == j ? ridge : 0.0);
        for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
        if (i == j) {
          l[i][i] = std::sqrt(s > 1e-300 ? s : 1e-300);
        } else {
          l[i][j] = s / l[j][j];
        }
      }
    }
    for (int c = 0; c < 3; ++c) {
      std::array<double, N> z{}, y{};
      for (int i = 0; i < N; ++i) {
        double s = atb_[i][c];
        for (int k = 0; k < i; ++k) s -= l[i][k] * z[k];
        z[i] = s / l[i][i];
      }
      for (int i = N - 1; i >= 0; --i) {
        double s = z[i];
        for (int k = i + 1; k < N; ++k) s -= l[k][i] * y[k];
        y[i] = s / l[i][i];
      }
      for (int i = 0; i < N; ++i) x[i][c] = float(y[i]);
    }
    return x;
  }

 private:
  std::array<std::array<double, N>, N> ata_{};  // lower triangle used
  std::array<std::array<double, 3>, N> atb_{};
  int samples_ = 0;
};

}  // namespace nearfar
