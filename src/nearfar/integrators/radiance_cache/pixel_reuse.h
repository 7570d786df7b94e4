// Whether a later camera sample of a pixel may reuse the E_indirect of its first sample
// (`reuse_per_pixel`, settings.h): the test is that both land in one pixel's footprint on one
// surface.
//
// A pixel's samples lie within `extent` pixel spacings of one another in the image (the filter's
// support, twice its radius: 1 for the default box). On the surface, across the slope that is
// span = extent * t * pixel_angle (t the hit distance); along the slope, the direction in which
// the view ray leans on the surface, it is span / cos, cos between the view ray and the
// geometric normal (a floor seen at grazing angles is covered by long pixels), clamped at
// kMinCos. Two samples of the pixel are then at most a corner-to-corner diagonal apart:
//
//   (a cos)^2 + c^2 <= 2 span^2,   a, c: their separation in the tangent plane, along and across,
//
// and off the tangent plane by at most span, so that a parallel surface a step behind is not
// taken for this one. Before, the reach was one pixel spacing in any direction: on Sponza (640x480,
// 4 spp) 280k of the 920k later samples paid a full look-up, now 41k (docs/integrators.md,
// "Samples of a pixel share one look-up").
#pragma once

#include <algorithm>
#include <cmath>

#include "nearfar/math/vec.h"

namespace nearfar {

struct PixelSample {
  Vec3f p;  // the hit
  Vec3f n;  // its shading normal (the one E_indirect was evaluated for)
};

// Smallest cosine between the view ray and the surface the footprint is stretched for (4x, as
// the irradiance cache's footprint; 0.1 saved 1.5% more look-ups on Sponza, 0.3% on the
// Breakfast Room).
inline constexpr float kPixelReuseMinCos = 0.25f;
// Shading normals of the two samples at least this close (about 18 degrees).
inline constexpr float kPixelReuseNormalCos = 0.95f;

// `first`: the pixel's first sample; `later`: another with its unit view direction `view`, hit
// distance `t` along it and geometric normal `ng` (unit, either side); `pixel_angle`: radians
// between neighbouring pixel centres; `extent`: the filter's support in pixels.
inline bool in_one_pixel_footprint(const PixelSample& first, const PixelSample& later, Vec3f view, Vec3f ng, float t,
                                   float pixel_angle, float extent) {
  if (!(dot(first.n, later.n) > kPixelReuseNormalCos)) return false;
  const float span = t * pixel_angle * extent;
  const Vec3f d = later.p - first.p;
  const float off = dot(d, ng);
  if (!(std::abs(off) <= span)) return false;
  const Vec3f in_plane = d - ng * off;
  const float cos_view = dot(view, ng);
  const Vec3f lean = view - ng * cos_view;  // the view ray's direction along the surface, length sin
  const float sin2 = length_squared(lean);
  const float a = sin2 > 1e-8f ? dot(in_plane, lean) / std::sqrt(sin2) : 0.0f;
  const float c2 = std::max(0.0f, length_squared(in_plane) - a * a);
  const float cos_clamped = std::max(std::abs(cos_view), kPixelReuseMinCos);
  return a * a * cos_clamped * cos_clamped + c2 <= 2.0f * span * span;
}

}  // namespace nearfar
