// The photon map's look-up per triangle texel instead of per k-d tree search (issue 11, "the
// hit"): every triangle is cut into n x n barycentric sub-triangles ("texels", n from the
// triangle's longest edge and the map's median estimate radius), and a texel holds the answer of
// PhotonMap::lookup at its centre, computed the first time a gather hit lands in it and read
// from memory after that. A gather hit then costs an index computation and one read instead of
// a nearest-neighbour search over the estimates (on the default scene the search was 22% of the
// radiance cache's CPU time; docs/integrators.md, "Gather hits").
//
// What it changes: PhotonMap::lookup returns the nearest compatible estimate, a function that is
// constant over each estimate's Voronoi cell; the atlas returns that function sampled at texel
// centres, so cell boundaries move by at most a texel (texel edges default to 1/4 of the median
// estimate radius: a fraction of the spacing of estimates). Small triangles (most of a detailed
// mesh) get one texel: their whole area reads the answer at their centroid.
//
// Determinism: a texel's value is a pure function of (triangle, texel, side), whichever thread
// computes it first, so images do not depend on the thread count or the order of look-ups. A
// texel caches one side of its triangle (the first side asked for); the other side, rarely hit
// in closed scenes, is answered by PhotonMap::lookup at the texel centre every time (the same
// value the cache would hold). Triangles too thin for square texels (slivers whose n x n texels
// would exceed 8x the texels their area needs) and triangles past the texel budget are answered
// by PhotonMap::lookup at the hit point itself, as without the atlas.
//
// Memory: 4 bytes per triangle plus 17 bytes per texel (value and state), allocated up front;
// texels are at most triangles + 64 x the map's estimates. Thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "nearfar/gi/photon_map.h"

namespace nearfar {

class Scene;
struct SurfaceHit;

class PhotonAtlas {
 public:
  // `texel_fraction`: texel edges at most this x the map's median estimate radius.
  PhotonAtlas(const Scene& scene, const PhotonMap& map, float texel_fraction);
  ~PhotonAtlas();

  // PhotonMap::lookup for a point the scene made (SurfaceHit::barycentric set), on the side of
  // the triangle that `ng` (its geometric normal, turned towards the viewer) faces.
  PhotonEstimate lookup(const SurfaceHit& hit, Vec3f ng) const;

  size_t texel_count() const { return texels_; }
  size_t triangles_in_atlas() const { return triangles_in_atlas_; }
  size_t memory_bytes() const;
  // Texels that hold a value (a pass over the states; call after rendering).
  size_t filled_texels() const;

  // The texel of barycentrics (b1, b2) in an n x n barycentric grid: 0 .. n^2 - 1, row by row in
  // b2, lower (b1 + b2 below the cell's diagonal) and upper sub-triangles interleaved.
  static uint32_t texel_index(int n, float b1, float b2);
  // The barycentrics (b1, b2) of the centroid of texel `index` of an n x n grid.
  static Vec2f texel_centre(int n, uint32_t index);

 private:
  const Scene& scene_;
  const PhotonMap& map_;
  std::vector<uint32_t> first_;  // per triangle: its first texel; first_[t + 1] - first_[t] = n^2
                                 // (0 for triangles left to PhotonMap::lookup); size triangles + 1
  size_t texels_ = 0, triangles_in_atlas_ = 0;
  // Per texel: 0 empty, 1 being written, 2 holds the front side (the winding's), 3 the back.
  std::unique_ptr<std::atomic<uint8_t>[]> state_;
  std::unique_ptr<PhotonEstimate[]> value_;
};

}  // namespace nearfar
