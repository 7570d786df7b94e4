#include "nearfar/math/form_factor.h"

#include <algorithm>
#include <cmath>

#include "nearfar/math/fast_atan.h"

namespace nearfar {

ClippedPolygon clip_to_tangent_plane(Vec3f a, Vec3f b, Vec3f c, Vec3f x, Vec3f n) {
  const Vec3f in[3] = {a, b, c};
  float d[3];
  for (int i = 0; i < 3; ++i) d[i] = dot(in[i] - x, n);
  ClippedPolygon out;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const bool inside_i = d[i] >= 0, inside_j = d[j] >= 0;
    if (inside_i) out.v[out.count++] = in[i];
    if (inside_i != inside_j) {
      const float t = d[i] / (d[i] - d[j]);
      out.v[out.count++] = in[i] + (in[j] - in[i]) * t;
    }
  }
  return out;
}

float polygon_form_factor(Vec3f x, Vec3f n, const Vec3f* vertices, int count) {
  if (count < 3) return 0.0f;
  Vec3f u[4];
  for (int i = 0; i < count; ++i) {
    const Vec3f d = vertices[i] - x;
    const float len = length(d);
    if (!(len > 0)) return 0.0f;  // x on a vertex: a measure-zero case
    u[i] = d / len;
  }
  // The angle to about 2 ulp (atan2_upper), as good as the float unit vectors it reads; the sum
  // stays in double because its terms cancel for small, distant polygons.
  double sum = 0;
  for (int i = 0; i < count; ++i) {
    const Vec3f a = u[i], b = u[(i + 1) % count];
    const Vec3f c = cross(a, b);
    const float c_len = length(c);
    if (!(c_len > 0)) continue;  // coincident or opposite directions: no area
    // The angle between u_i and u_{i+1}: acos(u_i . u_{i+1}) computed as atan2(|u_i x u_{i+1}|,
    // u_i . u_{i+1}), the same value without acos's loss of precision for small angles (where
    // the cosine is within float rounding of 1) that matters for distant, small triangles.
    const float angle = atan2_upper(c_len, dot(a, b));
    sum += angle * double(dot(c, n)) / c_len;
  }
  return float(std::fabs(sum) / (2.0 * M_PI));
}

}  // namespace nearfar
