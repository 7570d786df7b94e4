// Scene::intersect's hit record and the SurfaceHit built from it (issue 11: hit data from one
// packed TriangleRecord per triangle), against values computed here from the scene's arrays the
// way Scene::surface_point computed them before the records existed (bit for bit), and against
// the analytic hit of each test ray.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::scene_from_json;

// Two tilted quads: one with per-vertex normals and uvs (smooth, textured-like), one flat without
// either; the second emits. A mirroring transform on the first swaps its winding.
const char* kScene = R"({
  "camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "resolution": [4, 4]},
  "materials": {"a": {"albedo": 0.3}, "b": {"albedo": [0.1, 0.2, 0.3]}},
  "shapes": [
    {"type": "triangles", "material": "a",
     "positions": [-1, -1, 0.2,  1, -1, -0.1,  1, 1, 0.3,  -1, 1, 0],
     "indices": [0, 1, 2, 0, 2, 3],
     "normals": [0, 0.2, 1,  0.1, 0, 1,  0, 0, 1,  -0.3, 0.1, 1],
     "uvs": [0, 0, 1, 0, 1, 1, 0, 1],
     "transform": {"scale": [-1, 1, 1]}},
    {"type": "triangles", "material": "b", "emission": 2,
     "positions": [-1, -1, -2,  1, -1, -2.5,  1, 1, -2,  -1, 1, -2.2],
     "indices": [0, 1, 2, 0, 2, 3]}],
  "lights": [{"type": "directional", "direction": [0, 0, -1], "irradiance": 1}]})";

// Scene::surface_point as it was before the TriangleRecord (reads the arrays).
SurfaceHit surface_point_from_arrays(const Scene& s, uint32_t t, float b1, float b2, bool has_normals,
                                     const std::vector<Vec3f>& normals, const std::vector<Vec2f>& uvs) {
  SurfaceHit hit;
  const auto& idx = s.indices();
  const auto& pos = s.positions();
  const uint32_t i0 = idx[3 * t], i1 = idx[3 * t + 1], i2 = idx[3 * t + 2];
  const Vec3f p0 = pos[i0], p1 = pos[i1], p2 = pos[i2];
  const float b0 = 1.0f - b1 - b2;
  hit.triangle = t;
  hit.p = p0 * b0 + p1 * b1 + p2 * b2;
  hit.ng = normalize(cross(p1 - p0, p2 - p0));
  hit.ns = hit.ng;
  if (has_normals) {
    const Vec3f n = normals[i0] * b0 + normals[i1] * b1 + normals[i2] * b2;
    const float len = length(n);
    if (len > 0) {
      hit.ns = n / len;
      if (dot(hit.ns, hit.ng) < 0) hit.ns = -hit.ns;
    }
  }
  hit.uv = !uvs.empty() ? uvs[i0] * b0 + uvs[i1] * b1 + uvs[i2] * b2 : Vec2f(b1, b2);
  return hit;
}

bool same_bits(Vec3f a, Vec3f b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(Vec2f a, Vec2f b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(SceneHit, RecordAndSurfaceHitAgreeWithTheArraysAndTheRay) {
  auto scene = scene_from_json(kScene);
  ASSERT_EQ(scene->triangle_count(), 4u);
  int hits_front = 0, hits_back = 0;
  for (float x = -0.9f; x <= 0.9f; x += 0.15f) {
    for (float y = -0.9f; y <= 0.9f; y += 0.15f) {
      Ray ray;
      ray.origin = {x, y, 3};
      ray.direction = {0.01f, -0.02f, -2.0f};  // not unit: t is in units of |direction|
      RayCounters counters;
      RayHit record;
      SurfaceHit hit;
      ASSERT_TRUE(scene->intersect(ray, &record, counters));
      ASSERT_TRUE(scene->intersect(ray, &hit, counters));
      EXPECT_EQ(counters.closest, 2u);
      // The SurfaceHit is the record completed.
      const SurfaceHit from_record = scene->surface_hit(record);
      EXPECT_EQ(hit.t, record.t);
      EXPECT_EQ(hit.triangle, record.triangle);
      EXPECT_TRUE(same_bits(hit.p, from_record.p) && same_bits(hit.ng, from_record.ng) &&
                  same_bits(hit.ns, from_record.ns) && same_bits(hit.uv, from_record.uv));
      // The first quad (triangles 0, 1) is in front everywhere in this window.
      ASSERT_LT(record.triangle, 2u);
      ++(record.triangle == 0 ? hits_front : hits_back);
      EXPECT_EQ(hit.material, 1);  // materials: 0 is the default grey, then a, b
      EXPECT_EQ(hit.light, -1);
      // The hit lies on the ray at t, and on the triangle's plane.
      const Vec3f on_ray = ray.origin + ray.direction * hit.t;
      EXPECT_NEAR(length(on_ray - hit.p), 0.0f, 1e-5f);
      const auto& idx = scene->indices();
      const Vec3f p0 = scene->positions()[idx[3 * hit.triangle]];
      EXPECT_NEAR(dot(hit.p - p0, hit.ng), 0.0f, 1e-5f);
      EXPECT_NEAR(length(hit.ng), 1.0f, 1e-6f);
      EXPECT_NEAR(length(hit.ns), 1.0f, 1e-6f);
      EXPECT_GT(dot(hit.ns, hit.ng), 0.0f);
      // The mirrored quad keeps its front face towards +z (the camera side).
      EXPECT_GT(hit.ng.z, 0.0f);
      // Bit for bit what the arrays give. The test rebuilds the first shape's world-space normals
      // and uvs: scale (-1, 1, 1) maps a normal (x, y, z) to (-x, y, z) (the inverse transpose).
      std::vector<Vec3f> normals = {{-0.0f, 0.2f, 1}, {-0.1f, 0, 1}, {-0.0f, 0, 1}, {0.3f, 0.1f, 1}};
      for (Vec3f& n : normals) n = n / length(n);
      normals.resize(8, Vec3f(0.0f));
      std::vector<Vec2f> uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      uvs.resize(8, Vec2f(0, 0));
      const SurfaceHit expected =
          surface_point_from_arrays(*scene, record.triangle, record.b1, record.b2, true, normals, uvs);
      EXPECT_TRUE(same_bits(hit.p, expected.p)) << x << "," << y;
      EXPECT_TRUE(same_bits(hit.ng, expected.ng)) << x << "," << y;
      EXPECT_NEAR(length(hit.ns - expected.ns), 0.0f, 1e-6f) << x << "," << y;
      EXPECT_TRUE(same_bits(hit.uv, expected.uv)) << x << "," << y;
      // uv = the hit's object-space (x, y) mapped to [0,1]^2 (object x = -world x).
      EXPECT_NEAR(hit.uv.x, (-hit.p.x + 1) / 2, 1e-5f);
      EXPECT_NEAR(hit.uv.y, (hit.p.y + 1) / 2, 1e-5f);
    }
  }
  EXPECT_GT(hits_front, 10);
  EXPECT_GT(hits_back, 10);
}

TEST(SceneHit, FlatTrianglesWithoutUvsGiveBarycentricUvsAndTheirLight) {
  auto scene = scene_from_json(kScene);
  Ray ray;
  ray.origin = {0.4f, -0.5f, -1};  // between the quads, looking at the emitter
  ray.direction = {0, 0, -1};
  RayCounters counters;
  RayHit record;
  ASSERT_TRUE(scene->intersect(ray, &record, counters));
  const SurfaceHit hit = scene->surface_hit(record);
  EXPECT_GE(hit.triangle, 2u);
  EXPECT_EQ(hit.material, 2);
  EXPECT_EQ(hit.light, 0);
  EXPECT_TRUE(same_bits(hit.ns, hit.ng));  // no normals: shading normal = geometric
  EXPECT_TRUE(same_bits(hit.uv, Vec2f(record.b1, record.b2)));
  EXPECT_NEAR(length(ray.origin + ray.direction * hit.t - hit.p), 0.0f, 1e-5f);
  // A miss leaves the record alone and says so; t is clipped by tfar.
  ray.direction = {0, 0, 1};
  ray.origin = {0, 0, 4};
  EXPECT_FALSE(scene->intersect(ray, &record, counters));
  ray.origin = {0.4f, -0.5f, -1};
  ray.direction = {0, 0, -1};
  ray.tfar = 0.5f;  // the emitter is ~1.2 away
  EXPECT_FALSE(scene->intersect(ray, &record, counters));
  EXPECT_EQ(counters.closest, 3u);
}

}  // namespace
}  // namespace nearfar
