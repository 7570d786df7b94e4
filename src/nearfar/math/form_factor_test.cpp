// Point-to-polygon form factors against closed forms and Monte Carlo integration of
// cos(theta_x) cos(theta_y) / (pi r^2) over the triangle (< 1e-3 relative).
#include "nearfar/math/form_factor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"

namespace nearfar {
namespace {

// The form factor as seen from x: integral over the polygon's area of
// max(0, cos at x) |cos at y| / (pi r^2), by stratified sampling of the triangle (double sums).
double monte_carlo_form_factor(Vec3f x, Vec3f n, Vec3f a, Vec3f b, Vec3f c, int grid) {
  const Vec3f ng = cross(b - a, c - a);
  const double area = 0.5 * length(ng);
  const Vec3f nt = normalize(ng);
  Pcg32 rng(7, 11);
  double sum = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const Vec2f u{(i + rng.next_float()) / grid, (j + rng.next_float()) / grid};
      const Vec2f bary = sample_uniform_triangle(u);
      const Vec3f y = a * bary.x + b * bary.y + c * (1 - bary.x - bary.y);
      const Vec3f d = y - x;
      const double r2 = dot(d, d);
      const Vec3f w = d / std::sqrt(float(r2));
      sum += std::max(0.0f, dot(n, w)) * std::fabs(dot(nt, w)) / (M_PI * r2);
    }
  return sum * area / (double(grid) * grid);
}

double polygon_ff(Vec3f x, Vec3f n, Vec3f a, Vec3f b, Vec3f c) {
  const ClippedPolygon p = clip_to_tangent_plane(a, b, c, x, n);
  return polygon_form_factor(x, n, p.v.data(), p.count);
}

TEST(FormFactor, DiskOnAxisMatchesClosedForm) {
  // A disk of radius r at height h facing the receiver: F = r^2 / (h^2 + r^2).
  const float r = 0.7f, h = 1.3f;
  const int segments = 4096;  // the polygon converges to the disk as 1/segments^2
  double f = 0;
  for (int i = 0; i < segments; ++i) {
    const float p0 = 2 * kPi * i / segments, p1 = 2 * kPi * (i + 1) / segments;
    const Vec3f a{0, 0, h}, b{r * std::cos(p0), r * std::sin(p0), h}, c{r * std::cos(p1), r * std::sin(p1), h};
    f += polygon_ff({0, 0, 0}, {0, 0, 1}, a, b, c);
  }
  EXPECT_NEAR(f, r * r / (h * h + r * r), 1e-4);
}

TEST(FormFactor, RectangleAtCornerMatchesClosedForm) {
  // A parallel a x b rectangle at distance c with a corner above the receiver:
  // F = 1/(2pi) [X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) + Y/sqrt(1+Y^2) atan(X/sqrt(1+Y^2))].
  const double a = 1.5, b = 0.8, c = 1.1, X = a / c, Y = b / c;
  const double expected = 1 / (2 * M_PI) * (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
                                            Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y)));
  const Vec3f p0{0, 0, float(c)}, p1{float(a), 0, float(c)}, p2{float(a), float(b), float(c)}, p3{0, float(b), float(c)};
  const double f = polygon_ff({0, 0, 0}, {0, 0, 1}, p0, p1, p2) + polygon_ff({0, 0, 0}, {0, 0, 1}, p0, p2, p3);
  EXPECT_NEAR(f, expected, 1e-5 * expected);
}

TEST(FormFactor, RandomTrianglesMatchMonteCarlo) {
  Pcg32 rng(3, 5);
  auto random_point = [&](float scale) {
    return Vec3f((rng.next_float() - 0.5f) * scale, (rng.next_float() - 0.5f) * scale, rng.next_float() * scale);
  };
  int clipped = 0;
  for (int t = 0; t < 24; ++t) {
    // Above the plane, or straddling it (clipped) when z may go negative.
    const bool straddle = t % 2 == 1;
    Vec3f a = random_point(2), b = random_point(2), c = random_point(2);
    if (straddle) {
      a.z -= 1.0f;
      b.z -= 0.2f;
    } else {
      a.z += 0.3f;
      b.z += 0.3f;
      c.z += 0.3f;
    }
    const Vec3f n{0, 0, 1};
    const ClippedPolygon p = clip_to_tangent_plane(a, b, c, {0, 0, 0}, n);
    clipped += p.count == 4 || (p.count == 3 && straddle);
    const double ff = polygon_form_factor({0, 0, 0}, n, p.v.data(), p.count);
    const double mc = monte_carlo_form_factor({0, 0, 0}, n, a, b, c, 1500);
    EXPECT_NEAR(ff, mc, 1e-3 * mc + 1e-7) << "triangle " << t;
  }
  EXPECT_GT(clipped, 6);
}

TEST(FormFactor, HemisphereCoveredByALargeTriangleApproachesOne) {
  // A huge triangle far above covering the view: F -> 1 (within its angular gaps).
  const float s = 1e4f;
  const double f = polygon_ff({0, 0, 0}, {0, 0, 1}, {-s, -s, 1}, {3 * s, -s, 1}, {-s, 3 * s, 1});
  EXPECT_NEAR(f, 1.0, 1e-3);
  // Below the tangent plane: nothing.
  EXPECT_EQ(polygon_ff({0, 0, 0}, {0, 0, 1}, {0, 0, -1}, {1, 0, -1}, {0, 1, -1}), 0.0);
}

TEST(FormFactor, ScaleInvariantAndRightForSmallDistantTriangles) {
  // The same view at scales 1e-12 to 1e8: the same form factor, to float rounding.
  const Vec3f n = normalize(Vec3f(0.2f, 0.1f, 1));
  const Vec3f a(0.3f, -0.2f, 0.5f), b(0.9f, 0.1f, 0.7f), c(0.1f, 0.6f, 0.4f);
  const double f1 = polygon_ff({0, 0, 0}, n, a, b, c);
  EXPECT_GT(f1, 0.01);
  for (float scale : {1e-12f, 1e-6f, 1e3f, 1e8f})
    EXPECT_NEAR(polygon_ff({0, 0, 0}, n, a * scale, b * scale, c * scale), f1, 2e-6 * f1) << scale;
  // Small triangles at a distance (side 0.05 at distance 1: the edge terms cancel to about 1e-3
  // of themselves) against Lambert's formula evaluated in double from the same float corners.
  Pcg32 rng(5, 17);
  for (int t = 0; t < 50; ++t) {
    const Vec3f centre = normalize(Vec3f(rng.next_float() - 0.5f, rng.next_float() - 0.5f, 0.3f + rng.next_float()));
    Vec3f v[3];
    for (Vec3f& p : v) p = centre + Vec3f(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f) * 0.05f;
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      const Vec3f& p = v[i];
      const Vec3f& q = v[(i + 1) % 3];
      const double lp = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
      const double lq = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z);
      const double u[3] = {p.x / lp, p.y / lp, p.z / lp}, w[3] = {q.x / lq, q.y / lq, q.z / lq};
      const double uw[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double cl = std::sqrt(uw[0] * uw[0] + uw[1] * uw[1] + uw[2] * uw[2]);
      const double angle = std::atan2(cl, u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
      for (int k = 0; k < 3; ++k) sum[k] += angle * uw[k] / cl;
    }
    const double expected = std::fabs(sum[2]) / (2 * M_PI);  // receiver normal +z, all above it
    // Nearly edge-on ones (F ~ 1e-6) keep an absolute error of about 1e-8 of the hemisphere.
    EXPECT_NEAR(polygon_form_factor({0, 0, 0}, {0, 0, 1}, v, 3), expected, 1e-3 * expected + 2e-8) << "triangle " << t;
  }
}

TEST(FormFactor, PointRulesConvergeWithDistanceInCornerReaches) {
  // Random triangles with their centroid k corner reaches (farthest corner from the centroid)
  // from x, wholly above its tangent plane and facing it: the three-point and the centroid rule
  // against Lambert's formula. Bounds on the 95th percentile of the relative error and on its
  // mean, with margin over what these 2000 triangles give: three-point k = 2: 1.6% / -0.11%,
  // 3: 0.38% / -0.024%, 4: 0.16%, 8: 0.028%; centroid k = 8: 2.0% / -0.13%, 16: 0.63% / -0.038%.
  Pcg32 rng(23, 5);
  auto unit = [&] {
    const Vec3f u(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
    return length(u) > 1e-3f ? normalize(u) : Vec3f(0, 0, 1);
  };
  using Rule = float (*)(Vec3f, Vec3f, Vec3f, Vec3f, Vec3f);
  const Rule three_point = triangle_form_factor_three_point, centroid = triangle_form_factor_centroid;
  for (const auto& [rule, k, p95_bound, mean_bound] :
       {std::tuple{three_point, 2.0f, 0.025, 0.003}, std::tuple{three_point, 3.0f, 0.007, 0.001},
        std::tuple{three_point, 4.0f, 0.003, 0.0005}, std::tuple{three_point, 8.0f, 0.0006, 0.0001},
        std::tuple{centroid, 8.0f, 0.03, 0.004}, std::tuple{centroid, 16.0f, 0.008, 0.001}}) {
    std::vector<double> errors;
    double mean = 0;
    while (errors.size() < 2000) {
      Vec3f v[3] = {unit() * rng.next_float(), unit() * rng.next_float(), unit() * rng.next_float()};
      const Vec3f c = (v[0] + v[1] + v[2]) / 3.0f;
      float reach = 0;
      for (Vec3f& p : v) reach = std::max(reach, length(p - c));
      if (!(reach > 1e-3f)) continue;
      const Vec3f x = c - unit() * (k * reach), n = unit();
      if (dot(cross(v[1] - v[0], v[2] - v[0]), x - v[0]) < 0) std::swap(v[1], v[2]);
      if (!(dot(v[0] - x, n) > 0 && dot(v[1] - x, n) > 0 && dot(v[2] - x, n) > 0)) continue;
      const double exact = polygon_form_factor(x, n, v, 3);
      if (!(exact > 1e-7)) continue;  // edge-on: no relative error to speak of
      const double e = rule(x, n, v[0], v[1], v[2]) / exact - 1;
      errors.push_back(std::fabs(e));
      mean += e / 2000;
    }
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[size_t(0.95 * errors.size())], p95_bound) << "k = " << k;
    EXPECT_LT(std::fabs(mean), mean_bound) << "k = " << k;
  }
}

}  // namespace
}  // namespace nearfar
