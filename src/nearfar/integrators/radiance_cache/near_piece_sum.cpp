#include "nearfar/integrators/radiance_cache/near_piece_sum.h"

#include <array>
#include <cmath>

#include "nearfar/math/vec.h"

namespace nearfar {

bool hidden_parts(Vec3f x, Vec3f n, const ClippedPolygon* polygon, float f, float split_form_factor,
                  PieceParts* parts) {
  parts->clear();
  if (!polygon || !(f > split_form_factor)) return false;
  // The polygon projected onto the unit sphere about x (the same cone, so the same form factors),
  // so that the parts split its solid angle, not its area: a part's direction is then its own
  // (the centroid of a part reaching from overhead to far away leans to the far end).
  std::array<Vec3f, 4> u;
  Vec3f centre(0.0f);
  for (int i = 0; i < polygon->count; ++i) {
    u[size_t(i)] = x + normalize(polygon->v[size_t(i)] - x);
    centre += u[size_t(i)];
  }
  centre /= float(polygon->count);
  // A part (on the sphere) larger than a quarter of the threshold is cut into four, at most
  // three times.
  const float part_limit = 0.25f * split_form_factor;
  auto add = [&](auto&& self, Vec3f a, Vec3f b, Vec3f c, int depth) -> void {
    const Vec3f t[3] = {a, b, c};
    const float part = polygon_form_factor(x, n, t, 3);
    if (!(part > 0)) return;
    if (depth < 3 && part > part_limit) {
      const Vec3f ab = x + normalize(0.5f * (a + b) - x), bc = x + normalize(0.5f * (b + c) - x),
                  ca = x + normalize(0.5f * (c + a) - x);
      self(self, a, ab, ca, depth + 1);
      self(self, ab, b, bc, depth + 1);
      self(self, ca, bc, c, depth + 1);
      self(self, ab, bc, ca, depth + 1);
      return;
    }
    parts->emplace_back(normalize(a + b + c - 3.0f * x), part);
  };
  const Vec3f centre_on_sphere = x + normalize(centre - x);
  for (int i = 0; i < polygon->count; ++i)
    add(add, centre_on_sphere, u[size_t(i)], u[size_t((i + 1) % polygon->count)], 0);
  return !parts->empty();
}

void add_piece(const FarRadiance* far, Vec3f x, Vec3f n, const ClippedPolygon* polygon, float f, Vec3f w, Rgb light,
               float split_form_factor, PieceParts* parts, NearCellBudget* budget, Rgb* irradiance,
               Rgb* hidden) {
  if (!budget) *irradiance += light;
  if (!far) return;
  const bool split = hidden_parts(x, n, polygon, f, split_form_factor, parts);
  float f_sum = 0;
  for (const auto& part : *parts) f_sum += part.second;
  if (budget) {
    if (!split) {
      budget->add(w, kPi * f, light);
      return;
    }
    for (const auto& [direction, part] : *parts) budget->add(direction, kPi * f * (part / f_sum), light * (part / f_sum));
    return;
  }
  if (!split) {
    *hidden += max(Rgb(0.0f), far->towards(w)) * (kPi * f);
    return;
  }
  Rgb sum(0.0f);
  for (const auto& [direction, part] : *parts) sum += max(Rgb(0.0f), far->towards(direction)) * part;
  *hidden += sum * (kPi * f / f_sum);
}

}  // namespace nearfar
