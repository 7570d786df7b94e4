// atan2 for the upper half-plane (y >= 0), the angle between two unit vectors from |u x v| and
// u . v: an odd degree-15 polynomial for atan on [0, 1] (coefficients fitted to the relative
// error by weighted least squares; maximum relative error 2.2e-7 in float, about 2 ulp, and
// exact to first order at 0, where the form factor's terms cancel), then the octant folds.
// About five times cheaper than glibc's atan2f, which dominated the near field's form factors.
#pragma once

#include <algorithm>
#include <cmath>

#include "nearfar/math/vec.h"

namespace nearfar {

// atan(a) for a in [0, 1].
inline float atan_unit(float a) {
  const float s = a * a;
  float p = -4.693334922e-03f;
  p = p * s + 2.425260842e-02f;
  p = p * s - 5.948667228e-02f;
  p = p * s + 9.914311767e-02f;
  p = p * s - 1.401948780e-01f;
  p = p * s + 1.996972561e-01f;
  p = p * s - 3.333199024e-01f;
  p = p * s + 9.999998808e-01f;
  return a * p;
}

// The angle in [0, pi] of the point (x, y), y >= 0; 0 for (0, 0).
inline float atan2_upper(float y, float x) {
  const float ax = std::fabs(x);
  const float hi = std::max(ax, y), lo = std::min(ax, y);
  if (!(hi > 0)) return 0.0f;
  float r = atan_unit(lo / hi);
  if (y > ax) r = 0.5f * kPi - r;
  if (x < 0) r = kPi - r;
  return r;
}

}  // namespace nearfar
