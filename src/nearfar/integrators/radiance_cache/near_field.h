// The near field of the radiance cache (method.md 3.4): the scene's triangles split into pieces
// whose corners lie within alpha/2 of their centroid (a separate mesh, built once), found around a
// shading point within alpha through a hierarchy over the pieces (near_hierarchy.h; it replaced
// an Embree point query, which tested every piece its BVH leaves reported), culled by the
// visibility heuristic, clipped to the tangent plane, and weighted by their analytic form
// factors. Each piece's radiance comes from the GI solution at its centroid, computed lazily
// once and shared between threads; the value is a function of the piece alone (its own seed), so
// which thread computes it does not change the image.
//
// Visibility among the pieces (issue 14): `assumed` counts every piece that passes the culls
// whole (Pixie; overlapping layers make sum F exceed their real cover); `raster` composites
// them nearest first in a hemispherical coverage buffer (near_visibility.h), so that a piece
// counts only where nothing nearer covers it. `evaluate_with_rays` computes the same near term
// with rays against the pieces, as the reference for both.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "nearfar/accel/embree_point_query.h"
#include "nearfar/accel/ray.h"
#include "nearfar/integrators/radiance_cache/far_radiance.h"
#include "nearfar/integrators/radiance_cache/near_hierarchy.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class Scene;
class SecondaryRadiance;

// How a piece's radiance is computed: from the GI solution (reflected light, emission excluded),
// or from exact direct light only (near_field_only).
enum class PieceRadiance { kGiSolution, kDirectOnly };

// How the pieces hide each other: not at all (Pixie's assumed visibility), through the coverage
// buffer, or by rays against the pieces (the reference, evaluate_with_rays).
enum class NearVisibility { kAssumed, kRaster, kRays };

// A node is drawn as a disk only if every piece's radiance (luminance) is within this share of
// the node's area-weighted mean: that bounds the error of the disk's radiance, which the
// receiver would weigh by form factor, not by area (near_field.cpp, fill_node).
inline constexpr float kNodeRadianceSpread = 0.1f;

// With assumed visibility, pieces at least kThreePointDistance corner reaches (farthest corner
// from the centroid) away from the receiver, and wholly above its tangent plane, take the
// three-point rule of triangle_form_factor_three_point (form_factor.h) instead of the clip and
// Lambert's formula: 95% of random triangles at 3 reaches are within 0.4% of the exact value, the
// mean -0.02%. Beyond kCentroidRuleDistance reaches the centroid alone, A cos_t cos_r / (pi d^2),
// a third of the rule's cost, as before: 95% within 2%, the mean -0.13%, which a receiver's sum
// over many such pieces averages to its bias (the rule out to 16 reaches cost the 10M-triangle
// floor, whose pieces reach about 1.3 mm, 9-14% of its image phase). Before, every piece nearer
// than 8 reaches took the clip and Lambert's formula: nearly every piece of the 720k floor
// within alpha.
inline constexpr float kThreePointDistance = 3.0f;
inline constexpr float kCentroidRuleDistance = 8.0f;

// With assumed visibility, a hierarchy node at least this many of its radii from the receiver,
// within alpha (one that straddles the alpha sphere counts by its share, kStraddleShift) and
// above the tangent plane, whose normal cone shows that every piece faces the receiver and none
// is its own surface (so that every piece would pass the culls whole), counts as one point:
// F = (sum A_i n_i) . (-w) cos_r / (pi d^2) and
// pi sum L_i F_i = (sum A_i L_i n_i) . (-w) cos_r / d^2, towards the pieces' area-weighted
// centroid. Exact in each piece's own cosine and radiance; what it approximates is each piece's
// distance and receiver cosine by the centroid's, as the point form factor does for a piece.
inline constexpr float kClusterDistance = 4.0f;

// A node at least kClusterDistance radii away that fails those tests (it reaches below the
// tangent plane, or some piece may face away) is still taken as one point when it is grazing:
// the largest receiver cosine over it (its box's top over the nearest distance) times the
// largest cosine of any piece towards x (the normal cone) is at most this, so that no piece
// sees more than this share of the weight a full-on view of the node would get. The point's
// sums are then clamped as a whole. These are the floor around a receiver on a finely
// tessellated surface, seen edge-on from both sides: on the 10M-triangle displaced floor
// the cut then tests 662 pieces per query instead of 1078, and the image moves by relMSE 4e-10
// (the near term's error there is mostly cancelled by the hidden far field removed with the
// same F). In the bumpy height field of the unit test the near term's worst query moves
// 0.73% -> 1.2% at 0.05, 5% at 0.1.
inline constexpr float kGrazingClusterBound = 0.05f;

// A point group that straddles the alpha sphere counts with the share of it within alpha: a
// ramp over its box's extent along the direction to it, moved beyond alpha by this x
// sqrt(2 A / count) (A / count its mean piece area; for a right isosceles piece sqrt(2 A) is the
// leg, and the reach from the centroid 0.75 of it). A piece is near when its closest point lies
// within alpha, about half its reach nearer than its centroid. On the 10M-triangle displaced
// floor the near term's mean sum F is 2% low without the shift and 0.2% low with it (against
// the groups wholly within alpha only); in the unit test's height field the worst query moves
// 1.2% -> 1.5% (budget 2%), the mean sum F +0.02% -> -0.08%.
inline constexpr float kStraddleShift = 0.375f;

// A piece's radiance averages up to `samples_per_piece` GI-solution samples, fewer for a small
// piece: ceil(samples x area / full_area), at least 1, with full_area the square of this x the
// scene's diagonal. The noise a receiver sees from its pieces' radiance goes with
// sum A_i^2 / s_i, so below that area it is what pieces of that area with the full count would
// give: on finely tessellated surfaces (the 10M-triangle displaced floor: pieces of 1/24 of it)
// the samples no longer grow with the triangle density. A length fixed in the scene, not alpha:
// the near term's noise would grow with alpha^2 otherwise. (At the default alpha, 0.005 of the
// diagonal, it is about alpha / 5; pieces cut to alpha are larger and keep every sample.) A
// hierarchy leaf smaller than that area shares one radiance among its pieces, from
// piece_sample_count(its area) samples: the same noise per area, and the pieces shaded no
// longer grow with the density either (radiance resolved to the leaf, under alpha / 8 across).
inline constexpr float kFullSampleLengthFraction = 1e-3f;
int piece_sample_count(float area, float full_area, int samples_per_piece);

struct NearFieldSettings {
  NearVisibility mode = NearVisibility::kAssumed;
  int resolution = 16;         // cells per side of the coverage buffer (raster)
  int reference_rays = 256;    // rays per query (rays)
  float max_solid_angle = 0;   // > 0: the piece hierarchy, nodes below this solid angle drawn as disks
  // > 0: pieces are at most min(alpha, this x the scene's diagonal) across (corners within half
  // of it of their centroid), so that a larger alpha does not blur the pieces' radiance (sunlit
  // patch edges); 0: alpha alone (corners within alpha / 2).
  float piece_size_fraction = 0;
  // Assumed visibility without disks: nodes this many radii away taken as one point (above);
  // 0: every piece on its own.
  float cluster_distance = kClusterDistance;
  // What the far field holds behind a piece of form factor above this is read towards the parts
  // of its polygon, not its centroid alone (near_piece_sum.h, hidden_parts); >= 1: never.
  float split_form_factor = 0.02f;
};

struct NearFieldContribution {
  float sum_f = 0;         // sum F_t v_t: the cosine-weighted share of the hemisphere the pieces cover
  float unoccluded_f = 0;  // sum F_t: what assumed visibility counts (>= sum_f)
  Rgb irradiance{0.0f};    // sum pi L_t F_t v_t
  Rgb hidden{0.0f};        // sum pi F_t v_t L_far(w_t): the far-field irradiance the pieces hide
  int triangles = 0;       // pieces found by the query (before culling)
  int contributing = 0;    // pieces (and nodes) that passed the culls with a positive form factor
  int nodes = 0;           // hierarchy nodes drawn as disks (near_solid_angle > 0) or taken as points
};

class NearField {
 public:
  // The pieces are found through a hierarchy over them (near_hierarchy.h). settings.max_solid_angle
  // > 0: groups of pieces subtending less than it are drawn as one disk; 0: every piece is
  // evaluated.
  NearField(const Scene& scene, float alpha, const SecondaryRadiance* source, PieceRadiance mode,
            int samples_per_piece, uint64_t seed, NearFieldSettings settings);
  ~NearField();

  // The near-field term at x with unit normal n (facing the viewer). With `far` (the far-field
  // radiance at x), `hidden` is what the visible parts of the pieces hide of it, each in
  // its own direction (towards the clipped polygon's centroid, or, for an assumed-visibility piece
  // of form factor above settings.split_form_factor, towards each part of it); without, it is
  // zero. With assumed visibility and a far map with its cell budget (far->budget), the pieces'
  // pi F, light and hidden far field are summed per map cell and each cell's clamped to its
  // budget (near_cell_budget.h): sum_f, irradiance and hidden are then the clamped sums.
  // With visibility `rays` this is evaluate_with_rays, keyed by x and n.
  NearFieldContribution evaluate(Vec3f x, Vec3f n, const FarRadiance* far, RayCounters& rays) const;

  // The same term with `ray_count` cosine-distributed rays against the pieces: a ray counts the
  // first piece it hits that faces it, passes the coplanar cull and is near (within alpha of x);
  // hits on back faces and on the receiver's own surface are passed through. `key` seeds the
  // rays. A reference for the visibility approximations, not a fast path (its first call builds
  // an Embree BVH over the pieces).
  NearFieldContribution evaluate_with_rays(Vec3f x, Vec3f n, const FarRadiance* far, int ray_count, uint64_t key,
                                           RayCounters& rays) const;

  size_t piece_count() const { return parent_.size(); }
  // Bytes of the per-node radiance and state: the small leaves' shared radiance, and that of
  // disks or clusters (the hierarchy itself is in query_bytes).
  size_t hierarchy_bytes() const;
  // Pieces whose radiance has been computed, on their own or through their leaf's.
  size_t pieces_computed() const { return computed_.load(); }
  // Bytes held per piece by the near-field mesh (corners, parent, centroid, normal, state,
  // radiance), its query structure excluded.
  static constexpr size_t bytes_per_piece() {
    return 3 * sizeof(Vec3f) + sizeof(uint32_t) + sizeof(Vec2f) + sizeof(Vec3f) + sizeof(std::atomic<uint8_t>) +
           sizeof(Rgb);
  }
  // Bytes of the query structure over the pieces: the hierarchy's nodes and order, and with
  // visibility `rays` the Embree BVH that traces the reference's rays.
  size_t query_bytes() const;

 private:
  // The visibility heuristic's three culls (method.md 3.4) for receiver x with normal n, run
  // inside the hierarchy's cut: the coplanar test first, which reads the normal alone.
  bool passes_culls(uint32_t piece, Vec3f x, Vec3f n, float plane_eps) const {
    const Vec3f nt = normal_[piece];
    // Cull 2: nearly coplanar and facing the same way: the receiver's own surface.
    if (dot(nt, n) >= kCoplanarCos) return false;
    const Vec3f a = corners_[3 * piece], b = corners_[3 * piece + 1], c = corners_[3 * piece + 2];
    // Cull 1: x behind (or on) the piece's plane: the piece faces away (one-sided test).
    if (dot(x - a, nt) <= plane_eps) return false;
    // Cull 3: every corner below the tangent plane at x.
    return dot(a - x, n) > 0 || dot(b - x, n) > 0 || dot(c - x, n) > 0;
  }

  // The form factor of a piece wholly above the tangent plane whose centroid lies at least
  // kThreePointDistance corner reaches from x, by the three-point rule (the centroid alone beyond
  // kCentroidRuleDistance reaches), and the direction to its centroid. False (nothing set) for
  // any other piece: the clip and Lambert's exact formula are needed there.
  bool small_piece_form_factor(uint32_t piece, Vec3f x, Vec3f n, float* f, Vec3f* w) const;

  // Whether the cut may take node v as one point (kClusterDistance): the cheap test, inline
  // in the cut (far enough in node radii; one that straddles the alpha sphere counts with its
  // alpha_share), then either the sphere above the tangent plane and those of the normal cone
  // (every piece faces x, none is its own surface), or grazing_cluster (kGrazingClusterBound).
  bool cluster_candidate(const NearHierarchy::View& v) const {
    return v.distance >= settings_.cluster_distance * v.node.radius;
  }
  bool cone_allows_cluster(const NearHierarchy::View& v, Vec3f n, float plane_eps) const;
  bool grazing_cluster(const NearHierarchy::View& v, Vec3f n) const;
  // The share of node i that counts as near from x, towards the unit direction w to its
  // centroid (kStraddleShift): 1 for a node wholly within alpha.
  float alpha_share(uint32_t i, Vec3f x, Vec3f w) const;
  // sum A_i L_i n_i over a node's pieces, one vector per colour channel, filled lazily (a leaf
  // from its pieces, an inner node from its children: a function of the pieces alone).
  struct ClusterSum {
    Vec3f r{0.0f}, g{0.0f}, b{0.0f};
  };
  ClusterSum cluster_sum(uint32_t node, RayCounters& rays) const;

  float piece_area(uint32_t piece) const {
    const Vec3f* v = &corners_[3 * piece];
    return 0.5f * length(cross(v[1] - v[0], v[2] - v[0]));
  }
  Rgb piece_radiance(uint32_t piece, RayCounters& rays) const;
  // One GI-solution sample (index s) of the radiance leaving a piece's centroid.
  Rgb piece_sample(uint32_t piece, int s, RayCounters& rays) const;
  // The radiance of a leaf smaller than full_sample_area_, shared by its pieces
  // (kFullSampleLengthFraction): piece_sample_count(its area) samples, each at the centroid of
  // the piece that a stratified point of the leaf's area falls in.
  Rgb leaf_radiance(uint32_t leaf, RayCounters& rays) const;
  Rgb node_radiance(uint32_t node, RayCounters& rays) const;
  // Whether a node's pieces are uniform enough in radiance to be drawn as one disk.
  bool node_is_uniform(uint32_t node, RayCounters& rays) const;
  struct NodeValue {
    Rgb radiance{0.0f};
    bool uniform = false;
  };
  NodeValue fill_node(uint32_t node, RayCounters& rays) const;
  Rgb compute_piece_radiance(uint32_t piece, RayCounters& rays) const;

  const Scene& scene_;
  float alpha_;
  const SecondaryRadiance* source_;
  PieceRadiance mode_;
  int samples_;
  uint64_t seed_;
  NearFieldSettings settings_;
  float full_sample_area_ = 0;  // piece_sample_count's full_area
  std::vector<Vec3f> corners_;          // three per piece
  std::vector<uint32_t> parent_;        // scene triangle of each piece
  std::vector<Vec2f> centroid_bary_;    // (b1, b2) of the piece centroid in its parent
  std::vector<Vec3f> normal_;           // winding normal (unit)
  // The reference's rays (evaluate_with_rays) only: built on first use, or with the field for
  // visibility `rays`.
  mutable std::unique_ptr<EmbreePointQuery> query_;
  mutable std::once_flag query_once_;
  const EmbreePointQuery& ray_query() const;
  mutable std::unique_ptr<std::atomic<uint8_t>[]> state_;  // 0 empty, 1 being written, 2 ready
  mutable std::vector<Rgb> radiance_;
  mutable std::atomic<size_t> computed_{0};
  mutable std::unique_ptr<std::atomic<uint8_t>[]> leaf_state_;  // as state_, per node (leaves only)
  mutable std::vector<Rgb> leaf_radiance_;                      // per node, filled lazily
  std::unique_ptr<NearHierarchy> hierarchy_;                    // the query (every setting)
  mutable std::unique_ptr<std::atomic<uint8_t>[]> node_state_;  // as state_, per node (max_solid_angle > 0)
  mutable std::vector<Rgb> node_radiance_;                      // per node, filled lazily
  mutable std::vector<uint8_t> node_uniform_;                   // per node: 1 if node_is_uniform
  mutable std::unique_ptr<std::atomic<uint8_t>[]> cluster_state_;  // as state_, per node (clusters)
  mutable std::vector<ClusterSum> cluster_sum_;                     // per node, filled lazily
  bool clusters() const { return cluster_state_ != nullptr; }
};

}  // namespace nearfar
