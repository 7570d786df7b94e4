// Real spherical harmonics of order 2 (bands l = 0, 1, 2; 9 coefficients), with the standard
// orthonormal normalisation (integral over the sphere of Y_i Y_j = delta_ij):
//
//   index  0: Y_0,0  = 0.282095
//          1: Y_1,-1 = 0.488603 y       2: Y_1,0 = 0.488603 z       3: Y_1,1 = 0.488603 x
//          4: Y_2,-2 = 1.092548 x y     5: Y_2,-1 = 1.092548 y z
//          6: Y_2,0  = 0.315392 (3 z^2 - 1)
//          7: Y_2,1  = 1.092548 x z     8: Y_2,2 = 0.546274 (x^2 - y^2)
//
// i.e. index l (l + 1) + m, directions in world space (unit vectors). Coefficients store
// radiance (W m^-2 sr^-1) per RGB channel. Irradiance for a normal n is the convolution with the
// clamped cosine (Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance
// Environment Maps"): E(n) = sum_lm A_l L_lm Y_lm(n), A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
#pragma once

#include <array>

#include "nearfar/math/ridge_least_squares.h"
#include "nearfar/math/vec.h"

namespace nearfar {

inline constexpr int kShCoefficients = 9;
using ShBasis = std::array<float, kShCoefficients>;

// The 9 basis functions at the unit direction w.
inline ShBasis sh_basis(Vec3f w) {
  const float x = w.x, y = w.y, z = w.z;
  return {0.282095f,
          0.488603f * y, 0.488603f * z, 0.488603f * x,
          1.092548f * x * y, 1.092548f * y * z, 0.315392f * (3 * z * z - 1),
          1.092548f * x * z, 0.546274f * (x * x - y * y)};
}

// The clamped-cosine convolution weight of coefficient i (A_l of its band).
inline constexpr float sh_cosine_lobe(int i) {
  return i == 0 ? kPi : (i < 4 ? 2.0f * kPi / 3.0f : kPi / 4.0f);
}

// Radiance in RGB as order-2 SH.
struct ShRgb {
  std::array<Rgb, kShCoefficients> c{};

  // Radiance towards the unit direction w (the band-limited reconstruction).
  Rgb radiance(Vec3f w) const {
    const ShBasis y = sh_basis(w);
    Rgb sum(0.0f);
    for (int i = 0; i < kShCoefficients; ++i) sum += c[i] * y[i];
    return sum;
  }
  // Irradiance on a surface with unit normal n (Ramamoorthi-Hanrahan).
  Rgb irradiance(Vec3f n) const {
    const ShBasis y = sh_basis(n);
    Rgb sum(0.0f);
    for (int i = 0; i < kShCoefficients; ++i) sum += c[i] * (sh_cosine_lobe(i) * y[i]);
    return sum;
  }
};

// Least-squares fit of SH coefficients to radiance samples (w_i, L_i), solved through the 9x9
// normal equations with a tiny ridge (1e-6 of the mean diagonal) so that degenerate sample sets
// still give an answer (ridge_least_squares.h). Accumulate with add(), then solve().
class ShLeastSquares {
 public:
  void add(Vec3f w, Rgb radiance) { fit_.add(sh_basis(w), radiance); }
  ShRgb solve() const {
    ShRgb out;
    out.c = fit_.solve(1e-6);
    return out;
  }
  int samples() const { return fit_.samples(); }

 private:
  RidgeLeastSquares<kShCoefficients> fit_;
};

}  // namespace nearfar
