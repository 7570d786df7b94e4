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
// centres, so cell boundaries move by at most a texel (texel edges default to the median estimate
// radius, `photon_atlas_texel` 1: the image moves by ~1e-6 relMSE against the tree look-up;
// finer texels cost more fills, coarser ones move it more; docs/integrators.md). Small triangles
// (most of a detailed mesh) get one texel: their whole area reads the answer at their centroid.
//
// Determinism: a texel's value is a pure function of (triangle, texel, side), whichever thread
// computes it first, so images do not depend on the thread count or the order of look-ups. A
// texel's slot caches the first side asked for; the other side goes to a second slot, in blocks
// of kSecondSideBlock texels allocated at the first look-up that needs one: a closed mesh is
// seen from one side, but thin sheets are not (Bitterli's Living Room: 674k of 1.04M look-ups
// were second sides, each a k-d tree search, often the photons' own, and the texel's shadow
// rays, when the second side was computed afresh every time; docs/integrators.md).
//
// Slivers: a triangle too thin for square texels (n x n texels would exceed 8x the texels its
// area needs) is cut into a strip grid instead: n cells along its longest edge AB by `rows`
// across it, each at most h long and, across, h plus what the triangle's sides rise over h (the
// cell of a point is (t, s), t its position along AB, s its position across the triangle at t;
// texel_strip_index): small for a needle, up to the triangle's height at an end of AB whose apex
// lies near it. Architectural models are full of slivers: on Sponza 31% of the radiance cache's
// gather hits fell on them, and each cost a k-d tree search and a shadow ray before the strips
// (docs/integrators.md). Triangles longer than 2048 texels and those past the texel budget are
// answered by PhotonMap::lookup at the hit point itself, as without the atlas.
//
// Direct light per texel (`direct=texel`, the default; secondary_sources.h): with
// `direct_samples` > 0 a texel also holds the direct light reflected at its centre per unit
// albedo (E_direct / pi), from samples drawn when the texel is filled (each a light sample and,
// for the environment, a cosine ray MIS-combined with it: sample_direct_light_for_gather): that
// many for a full texel (h^2 / 2), fewer in proportion to a smaller texel's area, at least one
// (gather rays hit texels about in proportion to their area, so a detailed mesh's many small
// triangles cost no more shadow rays than hits). One Sobol stream per texel and side keeps the
// value a pure function of (seed, triangle, texel, side). A gather hit then needs no shadow ray
// of its own, and the records' rays lose that ray's noise. What it changes: shadow edges at
// gather hits move by up to a texel, as the indirect estimate's Voronoi cells do; the hits where
// that could show, those nearer than the estimate's radius, are continued as paths with their
// own light sample (Jensen's rule) and never read the texel. Hits the atlas leaves to the map
// (slivers, past the budget, not made by the scene) get no cached direct light: the caller
// samples it at the hit.
//
// Memory: 6 bytes per triangle plus 32 bytes per texel (estimate, direct light and state in one
// aligned slot), allocated up front; texels are at most triangles + 64 x the map's estimates.
// Second sides: 8 bytes per block of texels up front, 32 bytes per texel of a block in use.
// Thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "nearfar/accel/ray.h"
#include "nearfar/gi/photon_map.h"

namespace nearfar {

class Scene;
struct SurfaceHit;

// What the atlas knows at a hit.
struct AtlasAnswer {
  PhotonEstimate estimate;
  Rgb direct{0.0f};         // with has_direct: direct light reflected per unit albedo, E_direct / pi
  bool has_direct = false;  // false: no direct light cached here (off, or the map answered the hit)
};

class PhotonAtlas {
 public:
  // `texel_fraction`: texel edges at most this x the map's median estimate radius.
  // `direct_samples` > 0: texels cache direct light from up to that many samples, drawn
  // from streams seeded by `seed` (delta lights once each, exactly: exact_delta_lights); 0:
  // estimates only.
  PhotonAtlas(const Scene& scene, const PhotonMap& map, float texel_fraction, int direct_samples = 0,
              uint64_t seed = 0);
  ~PhotonAtlas();

  // PhotonMap::lookup for a point the scene made (SurfaceHit::barycentric set), on the side of
  // the triangle that `ng` (its geometric normal, turned towards the viewer) faces, and the
  // texel's direct light if cached. Shadow rays of texel fills count in `rays`.
  AtlasAnswer lookup(const SurfaceHit& hit, Vec3f ng, RayCounters& rays) const;
  // Asks for the texel a look-up at barycentrics (b1, b2) of triangle t will read (a hint).
  void prefetch(uint32_t triangle, float b1, float b2) const;
  // The estimate alone.
  PhotonEstimate lookup(const SurfaceHit& hit, Vec3f ng) const;
  // Texels on triangle t; 0: left to PhotonMap::lookup.
  uint32_t texels_on(uint32_t triangle) const { return first_[triangle + 1] - first_[triangle]; }
  // Whether triangle t has a sliver's strip grid rather than a square one.
  bool has_strips(uint32_t triangle) const { return rows_[triangle] > 0; }
  // The barycentrics (b1, b2) of the centre of the texel that holds point (b1, b2) of triangle
  // t: the point whose answer a look-up there returns. Only for t with texels_on(t) > 0.
  Vec2f texel_centre_at(uint32_t triangle, Vec2f barycentric) const;

  size_t texel_count() const { return texels_; }
  size_t triangles_in_atlas() const { return triangles_in_atlas_; }
  // The up-front allocation and the second sides' blocks allocated so far.
  size_t memory_bytes() const;
  // Texel slots that hold a value, first and second sides (a pass over the states; call after
  // rendering). Like the second sides' blocks, a per-process cache's occupancy: the values, and
  // so the image, do not depend on it.
  size_t filled_texels() const;
  size_t second_side_blocks() const { return second_blocks_.load(std::memory_order_relaxed); }

  // Texels per block of second-side slots.
  static constexpr uint32_t kSecondSideBlock = 64;

  // The texel of barycentrics (b1, b2) in an n x n barycentric grid: 0 .. n^2 - 1, row by row in
  // b2, lower (b1 + b2 below the cell's diagonal) and upper sub-triangles interleaved.
  static uint32_t texel_index(int n, float b1, float b2);
  // The barycentrics (b1, b2) of the centroid of texel `index` of an n x n grid.
  static Vec2f texel_centre(int n, uint32_t index);

  // A sliver's strip grid: AB its longest edge, C the apex. `a`, `b`, `c`: the vertex slots
  // (0, 1, 2) of A, B and C; `tc`: the apex's position along AB, in (0, 1) (both angles at the
  // longest edge are acute, so the apex projects inside it).
  struct Strips {
    int a = 0, b = 1, c = 2;
    float tc = 0.5f;
  };
  static Strips strips_of(Vec3f p0, Vec3f p1, Vec3f p2);
  // The texel of barycentrics (b1, b2) in an n (along AB) x `rows` (across) strip grid: 0 ..
  // n rows - 1, row-major in the cell along AB. Its inverse: texel_strip_centre.
  static uint32_t texel_strip_index(const Strips& strips, int n, int rows, float b1, float b2);
  static Vec2f texel_strip_centre(const Strips& strips, int n, int rows, uint32_t index);
  // The fraction of the triangle's area in cells along AB from t0 to t1 (all rows).
  static float strip_area_fraction(const Strips& strips, float t0, float t1);

 private:
  // Triangle t's grid: n along each side (square), or n along the longest edge (strips).
  int grid_n(uint32_t t) const;
  Strips strips_of(uint32_t t) const;
  // The number, in triangle t's grid, of the texel holding barycentrics b (texels_on(t) > 0).
  uint32_t local_texel(uint32_t t, Vec2f b) const;
  // Texel number `local` of triangle t: its centre (barycentrics) and its share of the area.
  void texel_geometry(uint32_t t, uint32_t local, Vec2f* centre, double* area_fraction) const;
  // The value texel `i` (number `local` of triangle t's grid) holds for side 2 or 3.
  AtlasAnswer texel_value(uint32_t t, uint32_t local, uint32_t i, uint8_t side, Vec3f ng, RayCounters& rays) const;

  const Scene& scene_;
  const PhotonMap& map_;
  int direct_samples_;
  uint64_t seed_;
  float texel_edge_ = 0;  // h: texel edges at most this
  std::vector<uint32_t> first_;  // per triangle: its first texel; first_[t + 1] - first_[t] = n^2
                                 // or n rows (0 for triangles left to PhotonMap::lookup); size triangles + 1
  std::vector<uint16_t> rows_;   // per triangle: 0 for a square grid, else a sliver's rows across
  size_t texels_ = 0, triangles_in_atlas_ = 0;
  // One texel in one 32-byte slot (a gather hit's read touches one cache line, not three).
  struct alignas(32) Texel {
    PhotonEstimate estimate;
    Rgb direct{0.0f};  // with direct_samples_ > 0
    // 0 empty, 1 being written, 2 holds the front side (the winding's), 3 the back.
    std::atomic<uint8_t> state{0};
  };
  // Blocks of second-side slots that cover every texel (allocated or not).
  size_t second_side_block_count() const { return (texels_ + kSecondSideBlock - 1) / kSecondSideBlock; }
  // The slot for texel i's second side (its block allocated if it is the first to need it).
  Texel& second_side(uint32_t i) const;
  // An answer from a slot that holds `side`, or the value computed and stored in an empty slot.
  AtlasAnswer read_or_fill(Texel& texel, uint8_t state, uint32_t t, uint32_t local, uint32_t i, uint8_t side,
                           Vec3f ng, RayCounters& rays) const;

  std::unique_ptr<Texel[]> texel_;
  // Per block of kSecondSideBlock texels: its second-side slots, or null until one is needed.
  std::unique_ptr<std::atomic<Texel*>[]> second_;
  mutable std::atomic<size_t> second_blocks_{0};
};

}  // namespace nearfar
