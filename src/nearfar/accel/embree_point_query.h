// Finding every triangle within a distance of a point (the near-field query of the radiance
// cache): an Embree BVH over a triangle set queried with rtcPointQuery, with the exact
// point-triangle distance (Ericson, "Real-Time Collision Detection", 5.1.5) in the callback.
// Each triangle's bounding sphere (centroid, farthest corner) settles most candidates before the
// exact distance: beyond radius + reach they are out, within radius - reach they are in. A
// BVH (any build quality) may report a triangle more than once: results are de-duplicated and sorted,
// so the answer does not depend on traversal order. It also answers ray queries against the same
// triangles (the near field's ray-traced reference). Thread-safe for queries once built; owns its
// own Embree device. The triangles are copied once, into Embree's buffers (the callback reads
// them there): the caller's arrays may go once it is built.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "nearfar/math/vec.h"

namespace nearfar {

class EmbreePointQuery {
 public:
  EmbreePointQuery(const std::vector<Vec3f>& positions, const std::vector<uint32_t>& indices);
  ~EmbreePointQuery();
  EmbreePointQuery(const EmbreePointQuery&) = delete;
  EmbreePointQuery& operator=(const EmbreePointQuery&) = delete;

  // Called for every triangle within the radius; returns false to leave it out of the answer
  // (the caller's culls, run inside the traversal so that culled triangles are never stored).
  using Filter = bool (*)(const void* context, uint32_t triangle);

  // Sets `out` to the ids of all triangles whose closest point lies within `radius` of p and
  // that `filter` (when given) accepts, sorted ascending without repeats. Returns how many
  // triangle reports lay within the radius before the filter (a triangle the BVH reports twice
  // counts twice: a statistic, not part of the answer).
  size_t triangles_within(Vec3f p, float radius, std::vector<uint32_t>* out, Filter filter = nullptr,
                          const void* context = nullptr) const;

  // The first triangle the ray origin + t direction (unit direction) hits with tnear < t < tfar,
  // either side: its id and distance, or false on a miss. Thread-safe.
  bool first_hit(Vec3f origin, Vec3f direction, float tnear, float tfar, uint32_t* triangle, float* t) const;

  // The vertices it was built from, in their order (Embree's buffer: valid while the query lives).
  const Vec3f* vertices() const;

  // Bytes held: the bounding spheres and everything Embree's device allocated (its buffers and
  // BVH, from its memory monitor).
  size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The point of triangle (a, b, c) closest to p.
Vec3f closest_point_on_triangle(Vec3f p, Vec3f a, Vec3f b, Vec3f c);

}  // namespace nearfar
