// What a ray hit reads about its triangle, packed into one 64-byte cache line per triangle
// (issue 11). Scene::surface_point used to gather a hit's data from eight arrays (indices, three
// vertex positions, normal and uv flags, material, light): on the recorded rays of the default
// scene that cost 27% of the ray's own Embree time, mostly cache misses. One aligned record
// holds everything but the shading normals and uvs, which only triangles that have them read.
//
// The record's values are exactly those surface_point computed from the arrays before (the same
// float operations on the same vertices), so images are bit-identical. Cost: 64 bytes per
// triangle on top of the arrays (which stay: Scene::positions() and indices() serve the near
// field, the photon source and the bench).
#pragma once

#include <cstdint>

#include "nearfar/math/vec.h"

namespace nearfar {

struct alignas(64) TriangleRecord {
  Vec3f p0, p1, p2;  // world-space vertices, in the order of Scene::indices()
  Vec3f ng;          // normalize(cross(p1 - p0, p2 - p0)): unit, on the winding's front side
  int32_t material = 0;
  int32_t light = -1;  // index into Scene::lights() when the triangle emits
  uint8_t has_normals = 0, has_uvs = 0;  // read Scene's per-vertex normals / uvs at the indices
};
static_assert(sizeof(TriangleRecord) == 64, "one cache line per triangle");

// The record of triangle (p0, p1, p2); the flags and ids are the caller's to set.
inline TriangleRecord make_triangle_record(Vec3f p0, Vec3f p1, Vec3f p2) {
  TriangleRecord r;
  r.p0 = p0;
  r.p1 = p1;
  r.p2 = p2;
  r.ng = normalize(cross(p1 - p0, p2 - p0));
  return r;
}

}  // namespace nearfar
