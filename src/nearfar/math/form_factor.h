// The differential point-to-polygon form factor (Lambert 1760; Baum, Rushmeier & Winget 1989,
// "Improving Radiosity Solutions Through the Use of Analytically Determined Form-Factors"):
//
//   F = 1/(2 pi) | sum_i acos(u_i . u_{i+1}) normalize(u_i x u_{i+1}) . n |
//
// with u_i the unit vectors from the receiving point x to the polygon's vertices. F is the
// fraction of a cosine-weighted hemisphere the polygon covers: a uniform diffuse polygon of
// radiance L gives irradiance E = pi L F at x. Valid for polygons entirely above the tangent
// plane at x; clip first (clip_to_tangent_plane) otherwise.
#pragma once

#include <array>

#include "nearfar/math/vec.h"

namespace nearfar {

// A convex polygon of up to 4 vertices (a triangle clipped by a plane).
struct ClippedPolygon {
  std::array<Vec3f, 4> v;
  int count = 0;
};

// The part of triangle (a, b, c) on the side dot(p - x, n) >= 0 (Sutherland-Hodgman).
ClippedPolygon clip_to_tangent_plane(Vec3f a, Vec3f b, Vec3f c, Vec3f x, Vec3f n);

// Form factor from the point x with unit normal n to the polygon (vertices in order, above the
// tangent plane). Returns 0 for fewer than 3 vertices.
float polygon_form_factor(Vec3f x, Vec3f n, const Vec3f* vertices, int count);

// The same form factor for a triangle wholly above the tangent plane with x in front of its
// winding normal (b - a) x (c - a), so that both cosines are positive everywhere on it, by the
// symmetric three-point rule of degree 2 (Strang & Fix; points 2/3 v_i + 1/6 (v_j + v_k),
// weights 1/3) applied to cos_x cos_y / (pi r^2) = (n . d)(A n_t . -d) / (pi |d|^4): no
// trigonometry, no square root. Its error falls as (reach / distance)^3, where the centroid's
// point form factor falls as (reach / distance)^2. Over random triangles whose centroid lies k
// corner reaches from x (form_factor_test.cpp), 95% of them are within 1.6% / 0.38% / 0.16% /
// 0.03% of Lambert's formula at k = 2 / 3 / 4 / 8, where the centroid alone is off by 20% / 10%
// / 6% / 2%.
inline float triangle_form_factor_three_point(Vec3f x, Vec3f n, Vec3f a, Vec3f b, Vec3f c) {
  const Vec3f area_normal = cross(b - a, c - a) * 0.5f;
  const Vec3f sixth = (a + b + c) * (1.0f / 6.0f) - x;  // point i is v_i / 2 + sixth (relative to x)
  const auto term = [&](Vec3f v) {
    const Vec3f d = v * 0.5f + sixth;
    const float d2 = dot(d, d);
    return dot(n, d) * dot(area_normal, d) / (d2 * d2);
  };
  return (term(a) + term(b) + term(c)) * (-1.0f / (3.0f * kPi));
}

// The one-point rule at the centroid, under the same conditions: a third of the three-point
// rule's cost, its error falling as (reach / distance)^2: 95% of the random triangles within
// 2% at k = 8 corner reaches and 0.63% at k = 16 (form_factor_test.cpp).
inline float triangle_form_factor_centroid(Vec3f x, Vec3f n, Vec3f a, Vec3f b, Vec3f c) {
  const Vec3f d = (a + b + c) * (1.0f / 3.0f) - x;
  const float d2 = dot(d, d);
  return dot(n, d) * -dot(cross(b - a, c - a), d) * (0.5f / kPi) / (d2 * d2);
}

}  // namespace nearfar
