#include "nearfar/accel/embree_point_query.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "nearfar/math/rng.h"

namespace nearfar {
namespace {

// `count` triangles with corners within size/2 of random centres in [0, 4)^3, drawn from rng.
void random_triangles(Pcg32& rng, int count, float size, std::vector<Vec3f>* positions,
                      std::vector<uint32_t>* indices) {
  for (int i = 0; i < count; ++i) {
    const Vec3f c{rng.next_float() * 4, rng.next_float() * 4, rng.next_float() * 4};
    const uint32_t base = uint32_t(positions->size());
    for (int k = 0; k < 3; ++k)
      positions->push_back(c + Vec3f(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f) * size);
    indices->insert(indices->end(), {base, base + 1, base + 2});
  }
}

// The triangles whose closest point lies within r of p, by the exact distance to every one.
std::vector<uint32_t> brute_force_within(const std::vector<Vec3f>& positions, const std::vector<uint32_t>& indices,
                                         Vec3f p, float r) {
  std::vector<uint32_t> within;
  for (uint32_t t = 0; t < indices.size() / 3; ++t) {
    const Vec3f c = closest_point_on_triangle(p, positions[indices[3 * t]], positions[indices[3 * t + 1]],
                                              positions[indices[3 * t + 2]]);
    if (length_squared(c - p) <= r * r) within.push_back(t);
  }
  return within;
}

TEST(EmbreePointQuery, FindsExactlyTheTrianglesWithinTheRadius) {
  // A grid of small triangles; compare against brute force with the exact distance.
  std::vector<Vec3f> positions;
  std::vector<uint32_t> indices;
  Pcg32 rng(1, 2);
  random_triangles(rng, 2000, 0.3f, &positions, &indices);
  const EmbreePointQuery query(positions, indices);
  std::vector<uint32_t> found, filtered;
  const EmbreePointQuery::Filter even = [](const void*, uint32_t t) { return t % 2 == 0; };
  for (int q = 0; q < 50; ++q) {
    const Vec3f p{rng.next_float() * 4, rng.next_float() * 4, rng.next_float() * 4};
    const float r = 0.1f + rng.next_float() * 0.4f;
    const size_t within = query.triangles_within(p, r, &found);
    const std::vector<uint32_t> expected = brute_force_within(positions, indices, p, r);
    EXPECT_EQ(found, expected) << "query " << q;
    EXPECT_GE(within, expected.size());  // a triangle the BVH reports twice counts twice
    // The filter sees every triangle within the radius and keeps only those it accepts.
    EXPECT_EQ(query.triangles_within(p, r, &filtered, even, nullptr), within);
    std::vector<uint32_t> expected_even;
    for (uint32_t t : expected)
      if (t % 2 == 0) expected_even.push_back(t);
    EXPECT_EQ(filtered, expected_even) << "query " << q;
  }
}

// The query keeps one copy of the triangles (Embree's buffers, which its callback reads): the
// caller's arrays may go once it is built, and the answers stay those of the arrays it was given.
TEST(EmbreePointQuery, OwnsItsTrianglesAndCountsItsMemory) {
  std::vector<Vec3f> positions;
  std::vector<uint32_t> indices;
  Pcg32 rng(3, 4);
  random_triangles(rng, 5000, 0.2f, &positions, &indices);
  auto query = std::make_unique<EmbreePointQuery>(positions, indices);
  const Vec3f p{2, 2, 2};
  const std::vector<uint32_t> expected = brute_force_within(positions, indices, p, 0.5f);
  ASSERT_FALSE(expected.empty());
  // Overwrite and free the caller's arrays: the query must not read them.
  std::fill(positions.begin(), positions.end(), Vec3f(100.0f));
  std::vector<Vec3f>().swap(positions);
  std::vector<uint32_t>().swap(indices);
  std::vector<uint32_t> found;
  query->triangles_within(p, 0.5f, &found);
  EXPECT_EQ(found, expected);
  // Embree's buffers (48 bytes a triangle) and BVH, and the bounding spheres (16): more than
  // the buffers, and a BVH of a few hundred bytes a triangle at most.
  const size_t triangles = 5000;
  EXPECT_GT(query->memory_bytes(), (48 + 16) * triangles);
  EXPECT_LT(query->memory_bytes(), 600 * triangles);
}

TEST(EmbreePointQuery, ClosestPointCoversAllRegions) {
  const Vec3f a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(closest_point_on_triangle({-1, -1, 1}, a, b, c), a);                        // vertex a
  EXPECT_EQ(closest_point_on_triangle({2, -0.5f, 0}, a, b, c), b);                     // vertex b
  EXPECT_EQ(closest_point_on_triangle({0.5f, -1, 3}, a, b, c), Vec3f(0.5f, 0, 0));     // edge ab
  EXPECT_EQ(closest_point_on_triangle({0.25f, 0.25f, 2}, a, b, c), Vec3f(0.25f, 0.25f, 0));  // face
  const Vec3f e = closest_point_on_triangle({1, 1, 0}, a, b, c);                        // edge bc
  EXPECT_NEAR(e.x, 0.5f, 1e-6);
  EXPECT_NEAR(e.y, 0.5f, 1e-6);
}

}  // namespace
}  // namespace nearfar
