// The near-field visibility buffer against exact answers and against ray casting.
#include "nearfar/integrators/radiance_cache/near_visibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "nearfar/accel/embree_point_query.h"
#include "nearfar/math/form_factor.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"

namespace nearfar {
namespace {

struct Quad {
  Vec3f v[4];
};

// An axis-aligned square of side s centred at (cx, cy) at height z, facing down (towards the
// receiver at the origin, normal +z).
Quad square(float cx, float cy, float z, float s) {
  const float h = s / 2;
  return {{{cx - h, cy - h, z}, {cx + h, cy - h, z}, {cx + h, cy + h, z}, {cx - h, cy + h, z}}};
}

// A square in a tilted plane: the square at height z, rotated about the x axis through its
// centre by `degrees`.
Quad tilted_square(float cy, float z, float s, float degrees) {
  const float a = degrees * kPi / 180, h = s / 2;
  Quad q;
  const Vec2f corners[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int k = 0; k < 4; ++k)
    q.v[k] = {corners[k].x, cy + corners[k].y * std::cos(a), z + corners[k].y * std::sin(a)};
  return q;
}

const Vec3f kX{0, 0, 0}, kN{0, 0, 1};

float form_factor(const Quad& q) { return polygon_form_factor(kX, kN, q.v, 4); }

// The distance from the receiver to the quad's nearest point.
float nearest_distance(const Quad& q) {
  return std::min(length(closest_point_on_triangle(kX, q.v[0], q.v[1], q.v[2])),
                  length(closest_point_on_triangle(kX, q.v[0], q.v[2], q.v[3])));
}

// The visible form factor of each quad (given nearest first) by the buffer; quads nearer than
// `layer_tolerance` to each other count as one layer.
std::vector<float> buffer_visible(const std::vector<Quad>& quads, int resolution, float layer_tolerance = 0) {
  NearVisibilityBuffer buffer(resolution);
  buffer.reset(kX, kN);
  std::vector<float> out;
  for (const Quad& q : quads) {
    const float f = form_factor(q);
    out.push_back(f * buffer.add(q.v, 4, f, nearest_distance(q), layer_tolerance));
  }
  return out;
}

// Ray-quad intersection distance (convex quad, any orientation), or infinity.
float hit_distance(const Quad& q, Vec3f w) {
  const Vec3f n = cross(q.v[1] - q.v[0], q.v[2] - q.v[0]);
  const float denom = dot(n, w);
  if (std::fabs(denom) < 1e-12f) return INFINITY;
  const float t = dot(n, q.v[0]) / denom;
  if (!(t > 0)) return INFINITY;
  const Vec3f p = w * t;
  for (int k = 0; k < 4; ++k)
    if (dot(cross(q.v[(k + 1) % 4] - q.v[k], p - q.v[k]), n) < 0) return INFINITY;
  return t;
}

// The visible form factor of each quad by cosine-weighted rays: the share of rays it is the
// first hit of.
std::vector<float> ray_visible(const std::vector<Quad>& quads, int rays) {
  std::vector<float> out(quads.size(), 0.0f);
  Pcg32 rng(7);
  for (int r = 0; r < rays; ++r) {
    const Vec3f w = sample_cosine_hemisphere({rng.next_float(), rng.next_float()});
    float best = INFINITY;
    int first = -1;
    for (size_t i = 0; i < quads.size(); ++i)
      if (const float t = hit_distance(quads[i], w); t < best) { best = t; first = int(i); }
    if (first >= 0) out[first] += 1.0f / float(rays);
  }
  return out;
}

TEST(NearVisibility, CellWeightsAreTheDiskMeasure) {
  for (int n : {2, 8, 16, 33}) {
    NearVisibilityBuffer b(n);
    double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) sum += b.cell_weight(i, j);
    EXPECT_NEAR(sum, 1.0, 1e-5) << n;
    // Interior cells weigh their area over pi.
    if (n >= 8) {
      EXPECT_NEAR(b.cell_weight(n / 2, n / 2), (4.0 / (n * n)) / M_PI, 1e-3 * (4.0 / (n * n)) / M_PI) << n;
    }
  }
}

TEST(NearVisibility, AnUnoccludedPieceIsWhollyVisible) {
  const auto v = buffer_visible({square(0, 0, 1, 1)}, 16);
  EXPECT_FLOAT_EQ(v[0], form_factor(square(0, 0, 1, 1)));
  // Disjoint pieces do not hide each other.
  const auto d = buffer_visible({square(-1, 0, 1, 0.8f), square(1, 0, 1, 0.8f)}, 16);
  EXPECT_FLOAT_EQ(d[0], form_factor(square(-1, 0, 1, 0.8f)));
  EXPECT_FLOAT_EQ(d[1], form_factor(square(1, 0, 1, 0.8f)));
}

TEST(NearVisibility, StackedSquaresCountOnlyTheFrontOne) {
  // The back square has the front one's angular size (twice as far, twice as large) or less:
  // sum F is the front square's alone.
  for (float back_side : {2.0f, 1.5f}) {
    const Quad front = square(0, 0, 1, 1), back = square(0, 0, 2, back_side);
    const auto v = buffer_visible({front, back}, 16);
    EXPECT_FLOAT_EQ(v[0], form_factor(front));
    EXPECT_NEAR(v[1], 0.0f, 0.01f * form_factor(front)) << back_side;
  }
  // Assumed visibility (Pixie) would count both: the buffer must not.
  const Quad front = square(0, 0, 1, 1), back = square(0, 0, 2, 2);
  EXPECT_GT(form_factor(front) + form_factor(back), 1.9f * form_factor(front));
}

TEST(NearVisibility, PartialOcclusionMatchesRayCasting) {
  // Stacked with an offset, tilted and facing pieces: the buffer's visible form factors against
  // 400k cosine-weighted rays (noise ~0.001). Budget: 0.02 absolute per piece at N = 16 (four cells; a cell
  // weighs 0.005; the error is the outline's discretisation) and 0.004 at N = 48.
  const std::vector<std::vector<Quad>> cases = {
      {square(0.3f, 0, 1, 1), square(0, 0, 1.5f, 1.5f)},
      {tilted_square(0.2f, 0.8f, 1.2f, 40), square(0, 0.3f, 1.4f, 2)},
      {tilted_square(-0.5f, 0.6f, 0.8f, -60), tilted_square(0.5f, 0.6f, 0.8f, 60), square(0, 0, 1.2f, 2.5f)},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const auto reference = ray_visible(cases[k], 400000);
    for (auto [n, budget] : {std::pair{16, 0.02f}, std::pair{48, 0.004f}}) {
      const auto v = buffer_visible(cases[k], n);
      for (size_t i = 0; i < v.size(); ++i)
        EXPECT_NEAR(v[i], reference[i], budget) << "case " << k << " piece " << i << " N " << n;
    }
  }
}

TEST(NearVisibility, ManySmallPiecesOccludeLikeOneLargeOne) {
  // A square cut into 40 x 40 pieces (each far smaller than a cell) in front of a square of the
  // same angular size: the pieces together are fully visible, and hide the back square except
  // in the cells along the outline, which the small pieces cover only partly (a cell knows how
  // much of it is covered, not where). That leak shrinks with the resolution: budgets of 17%
  // and 5% of the back square at N = 16 and 48 (measured: 14% and 3.6%).
  std::vector<Quad> quads;
  const int m = 40;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i)
      quads.push_back(square(-0.5f + (i + 0.5f) / m, -0.5f + (j + 0.5f) / m, 1, 1.0f / m));
  const Quad back = square(0, 0, 2, 2);
  quads.push_back(back);
  for (auto [n, leak] : {std::pair{16, 0.17f}, std::pair{48, 0.05f}}) {
    const auto v = buffer_visible(quads, n, 2.0f / n + 2.0f / m);  // as NearField's layer_tolerance
    float front_sum = 0;
    for (int i = 0; i < m * m; ++i) front_sum += v[i];
    const float f_front = form_factor(square(0, 0, 1, 1));
    std::printf("N %d: small pieces visible %.4f of %.4f, back %.4f of %.4f\n", n, front_sum, f_front, v.back(),
                form_factor(back));
    EXPECT_NEAR(front_sum, f_front, 0.01f * f_front) << n;
    EXPECT_LT(v.back(), leak * form_factor(back)) << n;
  }
}

TEST(NearVisibility, CoverageNeverExceedsTheHemisphere) {
  // A closed box around the receiver, faces added in arbitrary (nearest-first by construction)
  // order: the visible form factors sum to the covered fraction, at most 1.
  NearVisibilityBuffer buffer(16);
  buffer.reset(kX, kN);
  float sum = 0;
  const std::vector<Quad> layers = {square(0, 0, 0.5f, 6), square(0, 0, 1, 8), square(0, 0, 2, 16)};
  for (const Quad& q : layers) {
    const ClippedPolygon poly = [&] {
      ClippedPolygon p;
      p.count = 4;
      for (int k = 0; k < 4; ++k) p.v[k] = q.v[k];
      return p;
    }();
    const float f = polygon_form_factor(kX, kN, poly.v.data(), 4);
    sum += f * buffer.add(poly.v.data(), 4, f, nearest_distance(q), 0);
  }
  EXPECT_LE(buffer.covered(), 1.0f);
  EXPECT_NEAR(sum, form_factor(layers[0]), 0.01f);
}

}  // namespace
}  // namespace nearfar
