// The hierarchy as the near field's query: with no solid-angle budget its cut is exactly the set
// of pieces within alpha that the culls accept (checked against every piece, one by one), and its
// tree does not depend on the number of threads that built it.
#include "nearfar/integrators/radiance_cache/near_hierarchy.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "nearfar/math/rng.h"

namespace nearfar {
namespace {

// A bumpy height field over [-1, 1]^2 (y up), cut into `n` x `n` cells of two triangles each
// (counter-clockwise seen from above), plus `loose` random triangles above it: pieces that face
// every way, lie in every node, and straddle every radius.
struct Soup {
  std::vector<Vec3f> corners;  // three per piece
  std::vector<Vec3f> normals;  // one unit winding normal per piece
};

Soup bumpy_soup(int n, int loose) {
  Soup s;
  auto height = [](float x, float z) { return 0.05f * std::sin(9 * x) * std::cos(7 * z) + 0.02f * std::sin(31 * x); };
  auto vertex = [&](int i, int j) {
    const float x = -1 + 2 * float(i) / float(n), z = -1 + 2 * float(j) / float(n);
    return Vec3f(x, height(x, z), z);
  };
  auto add = [&](Vec3f a, Vec3f b, Vec3f c) {
    const Vec3f nt = cross(b - a, c - a);
    if (!(length(nt) > 0)) return;
    s.corners.insert(s.corners.end(), {a, b, c});
    s.normals.push_back(normalize(nt));
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec3f a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      add(a, d, c);
      add(a, c, b);
    }
  Pcg32 rng(7, 3);
  for (int k = 0; k < loose; ++k) {
    const Vec3f c{rng.next_float() * 2 - 1, rng.next_float() * 0.4f, rng.next_float() * 2 - 1};
    auto corner = [&] { return c + Vec3f(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f) * 0.1f; };
    const Vec3f a = corner(), b = corner(), d = corner();
    add(a, b, d);
  }
  return s;
}

// The near field's culls (NearField::passes_culls), for the comparison.
bool culls_pass(const Soup& s, uint32_t p, Vec3f x, Vec3f n) {
  const Vec3f a = s.corners[3 * p], b = s.corners[3 * p + 1], c = s.corners[3 * p + 2];
  const Vec3f nt = s.normals[p];
  if (dot(nt, n) >= kCoplanarCos) return false;
  if (dot(x - a, nt) <= 1e-5f) return false;
  return dot(a - x, n) > 0 || dot(b - x, n) > 0 || dot(c - x, n) > 0;
}

// A cut that takes no node whole: every piece within alpha the culls accept.
NearHierarchy::Choice open_all(const NearHierarchy::View&) { return NearHierarchy::Choice::kOpen; }

TEST(NearHierarchy, CutIsEveryAcceptedPieceWithinAlpha) {
  const Soup s = bumpy_soup(60, 400);
  const NearHierarchy hierarchy(s.corners.data(), s.normals);
  Pcg32 rng(11, 5);
  size_t found = 0;
  for (int q = 0; q < 200; ++q) {
    const float u = rng.next_float() * 2 - 1, v = rng.next_float() * 2 - 1;
    const Vec3f x(u, 0.05f * std::sin(9 * u) * std::cos(7 * v) + 0.02f * std::sin(31 * u) + 1e-4f, v);
    const Vec3f n = normalize(Vec3f(rng.next_float() - 0.5f, 2, rng.next_float() - 0.5f));
    const float alpha = 0.02f + 0.3f * rng.next_float();
    std::vector<uint32_t> pieces, nodes;
    hierarchy.cut(x, n, alpha, [&](uint32_t p) { return culls_pass(s, p, x, n); }, open_all, &pieces, &nodes);
    EXPECT_TRUE(nodes.empty());
    std::vector<uint32_t> expected;
    for (uint32_t p = 0; p < s.normals.size(); ++p) {
      const Vec3f c = closest_point_on_triangle(x, s.corners[3 * p], s.corners[3 * p + 1], s.corners[3 * p + 2]);
      if (length_squared(c - x) <= alpha * alpha && culls_pass(s, p, x, n)) expected.push_back(p);
    }
    std::sort(pieces.begin(), pieces.end());
    EXPECT_EQ(std::adjacent_find(pieces.begin(), pieces.end()), pieces.end()) << "a piece reported twice";
    EXPECT_EQ(pieces, expected) << "query " << q;
    found += expected.size();
  }
  EXPECT_GT(found, 2000u);  // the queries are not empty
}

TEST(NearHierarchy, WithoutCullsTheCutIsThePointQuery) {
  const Soup s = bumpy_soup(40, 200);
  const NearHierarchy hierarchy(s.corners.data(), s.normals);
  std::vector<uint32_t> indices(s.corners.size());
  for (uint32_t i = 0; i < indices.size(); ++i) indices[i] = i;
  const EmbreePointQuery query(s.corners, indices);
  Pcg32 rng(3, 9);
  for (int q = 0; q < 100; ++q) {
    const Vec3f x{rng.next_float() * 2 - 1, rng.next_float() * 0.3f - 0.1f, rng.next_float() * 2 - 1};
    const Vec3f n = normalize(Vec3f(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f));
    const float alpha = 0.05f + 0.5f * rng.next_float();
    std::vector<uint32_t> pieces, nodes, expected;
    // Only the culls the hierarchy makes by itself remain: below the tangent plane, coplanar.
    auto below_or_coplanar = [&](uint32_t p) {
      const Vec3f* c = &s.corners[3 * p];
      const bool above = dot(c[0] - x, n) >= 0 || dot(c[1] - x, n) >= 0 || dot(c[2] - x, n) >= 0;
      return !above || dot(s.normals[p], n) >= kCoplanarCos;
    };
    hierarchy.cut(x, n, alpha, [&](uint32_t p) { return !below_or_coplanar(p); }, open_all, &pieces, &nodes);
    query.triangles_within(x, alpha, &expected);
    expected.erase(std::remove_if(expected.begin(), expected.end(), below_or_coplanar), expected.end());
    std::sort(pieces.begin(), pieces.end());
    EXPECT_EQ(pieces, expected) << "query " << q;
  }
}

TEST(NearHierarchy, TreeDoesNotDependOnTheThreadCount) {
  const Soup s = bumpy_soup(200, 100);  // 80k pieces: the build splits into parallel tasks
  auto build = [&](int threads) {
    tbb::task_arena arena(threads);
    std::unique_ptr<NearHierarchy> h;
    arena.execute([&] { h = std::make_unique<NearHierarchy>(s.corners.data(), s.normals); });
    return h;
  };
  const auto one = build(1), two = build(2);
  ASSERT_EQ(one->node_count(), two->node_count());
  EXPECT_EQ(one->order(), two->order());
  uint32_t pieces_in_leaves = 0;
  for (uint32_t i = 0; i < one->node_count(); ++i) {
    const auto &a = one->node(i), &b = two->node(i);
    EXPECT_EQ(a.first, b.first);
    EXPECT_EQ(a.second, b.second);
    EXPECT_EQ(a.count, b.count);
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.cone_cos, b.cone_cos);
    pieces_in_leaves += a.count;
  }
  EXPECT_EQ(pieces_in_leaves, s.normals.size());  // every piece in exactly one leaf
}

TEST(NearHierarchy, NodeSpheresBoxesAndConesBoundTheirPieces) {
  const Soup s = bumpy_soup(30, 50);
  const NearHierarchy h(s.corners.data(), s.normals);
  for (uint32_t i = 0; i < h.node_count(); ++i) {
    const auto& node = h.node(i);
    uint32_t begin, end;
    h.piece_range(i, &begin, &end);
    float area = 0;
    for (uint32_t k = begin; k < end; ++k) {
      const uint32_t p = h.order()[k];
      for (int c = 0; c < 3; ++c) {
        const Vec3f off = s.corners[3 * p + c] - node.centre;
        EXPECT_LE(length(off), node.radius * (1 + 1e-6f));
        for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(off[a]), node.half_extent[a] * (1 + 1e-5f) + 1e-7f);
      }
      EXPECT_GE(dot(s.normals[p], node.normal), node.cone_cos - 1e-6f);
      area += 0.5f * length(cross(s.corners[3 * p + 1] - s.corners[3 * p], s.corners[3 * p + 2] - s.corners[3 * p]));
    }
    EXPECT_NEAR(node.area, area, 1e-4f * area);
    if (node.count == 0) {
      uint32_t lb, le, rb, re;
      h.piece_range(node.first, &lb, &le);
      h.piece_range(node.second, &rb, &re);
      EXPECT_EQ(lb, begin);
      EXPECT_EQ(le, rb);
      EXPECT_EQ(re, end);
    }
  }
}

}  // namespace
}  // namespace nearfar
