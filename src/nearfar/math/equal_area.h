// The equal-area octahedral mapping between the unit square and the unit sphere (Clarberg 2008,
// "Fast equal-area mapping of the (hemi)sphere using SIMD"), as pbrt-v4 uses for environment
// maps ("infinite" lights with an image).
//
// Convention (the map frame; pbrt-v4's light space):
//   (u, v) = (1/2, 1/2), the centre of the square, is +Z; the four corners are -Z;
//   the inscribed diamond |2u - 1| + |2v - 1| <= 1 is the upper hemisphere z >= 0;
//   along the axes of the square: u = 1 (v = 1/2) is +X, v = 1 (u = 1/2) is +Y.
// Pixel (i, j) of a W x H image (rows top to bottom) covers u in [i/W, (i+1)/W),
// v in [j/H, (j+1)/H): v = 0 is the top row, as in pbrt-v4's Image.
//
// Measure: the map preserves area, so d omega = 4 pi du dv and
//   pdf_solid_angle(w) = pdf_uv(u, v) / (4 pi)
// everywhere (no sin(theta) factor, unlike the equirectangular map).
#pragma once

#include <algorithm>
#include <cmath>

#include "nearfar/math/fast_atan.h"
#include "nearfar/math/vec.h"

namespace nearfar {

// The unit direction at (u, v) in [0,1]^2.
inline Vec3f equal_area_square_to_sphere(Vec2f p) {
  const float u = 2.0f * p.x - 1.0f, v = 2.0f * p.y - 1.0f;
  const float au = std::fabs(u), av = std::fabs(v);
  // Signed distance from the diamond's edge: > 0 inside (upper hemisphere).
  const float signed_distance = 1.0f - (au + av);
  const float r = 1.0f - std::fabs(signed_distance);
  // Angle within the quadrant, measured from the u axis.
  const float phi = (r == 0.0f ? 1.0f : (av - au) / r + 1.0f) * (kPi / 4.0f);
  const float z = std::copysign(1.0f - r * r, signed_distance);
  const float cos_phi = std::copysign(std::cos(phi), u);
  const float sin_phi = std::copysign(std::sin(phi), v);
  const float s = r * std::sqrt(std::max(0.0f, 2.0f - r * r));
  return {cos_phi * s, sin_phi * s, z};
}

// (u, v) in [0,1]^2 of a unit direction (the inverse of equal_area_square_to_sphere).
inline Vec2f equal_area_sphere_to_square(Vec3f d) {
  const float x = std::fabs(d.x), y = std::fabs(d.y), z = std::fabs(d.z);
  const float r = std::sqrt(std::max(0.0f, 1.0f - z));
  const float a = std::max(x, y), b = std::min(x, y);
  // phi / (pi/2) within the quadrant, in [0, 1].
  float phi = a == 0.0f ? 0.0f : atan_unit(b / a) * (2.0f / kPi);  // b / a in [0, 1]; 2 ulp
  if (x < y) phi = 1.0f - phi;
  float v = phi * r;
  float u = r - v;
  if (d.z < 0) {  // lower hemisphere: reflect across the diamond's edge
    std::swap(u, v);
    u = 1.0f - u;
    v = 1.0f - v;
  }
  u = std::copysign(u, d.x);
  v = std::copysign(v, d.y);
  return {std::clamp(0.5f * (u + 1.0f), 0.0f, 1.0f), std::clamp(0.5f * (v + 1.0f), 0.0f, 1.0f)};
}

// Converts a density per unit area of (u, v) to one per steradian.
inline constexpr float equal_area_pdf_to_solid_angle(float pdf_uv) { return pdf_uv * kInv4Pi; }

}  // namespace nearfar
