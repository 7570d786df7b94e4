// A hierarchy over the near-field pieces (issue 14; research note sections 1.2-1.3, 6): a binary
// BVH whose nodes aggregate their pieces (bounding sphere, area, area-weighted normal, normal
// cone). It is the near field's query: every piece within alpha of a receiver that the caller's
// culls accept. Cut by a solid-angle criterion as in point-based GI (Christensen 2008; Pixie's
// point hierarchy), groups of small, distant pieces come back as one disk instead, so that a
// query's cost follows the solid angle it must resolve, not the tessellation.
//
// What the cut takes whole is the caller's choice (`choose`): disks (disk_choice, below; only
// nodes wholly inside the alpha ball) or, with assumed visibility, points (NearField's clusters,
// which count a node that straddles the alpha sphere by its share within it). Nodes wholly
// beyond alpha, wholly below the tangent plane (their corners' box), or whose normal cone shows
// that every piece would fail the coplanar cull (the receiver's own surface) are skipped whole;
// the pieces of nodes wholly within alpha need no distance test. A leaf's other pieces get the
// exact point-triangle distance after the caller's culls (the cheaper test first). Immutable and
// thread-safe once built; the build is parallel and its tree does not depend on the thread count.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "nearfar/accel/embree_point_query.h"
#include "nearfar/math/vec.h"

namespace nearfar {

// The pieces' coplanar cull (cull 2 of method.md 3.4): a piece whose normal n_t has
// n_t . n >= this with the receiver's normal n is the receiver's own surface and is left out.
// Shared by NearField's culls, its ray-traced reference and the hierarchy's whole-node cull.
inline constexpr float kCoplanarCos = 0.99f;

class NearHierarchy {
 public:
  struct Node {
    Vec3f centre;           // bounding sphere of the pieces' corners (centred on their box; the
    float radius = 0;       // radius exact up to 64 pieces, bounded from the children above)
    Vec3f half_extent{0.0f};  // of the corners' box, which is centred on `centre` too
    Vec3f normal_sum{0.0f};  // sum of A_i n_i (the projected area towards -w is dot(normal_sum, -w))
    Vec3f normal{0.0f, 0.0f, 1.0f};  // normal_sum normalised
    Vec3f centroid{0.0f};             // area-weighted centroid of the pieces (where the disk is)
    float area = 0;          // sum of A_i
    // Every piece's normal n_i has n_i . N >= cone_cos (N = normal_sum normalised): the minimum
    // over the pieces, or a bound on it for large nodes; -1: no cone.
    float cone_cos = 1;
    float cone_sin = 0;      // sqrt(1 - cone_cos^2), for the coplanar cull
    uint32_t first = 0;      // leaf: first index into order(); inner: index of the left child
    uint32_t count = 0;      // leaf: number of pieces; inner: 0 (the right child is `second`)
    uint32_t second = 0;     // inner: index of the right child
  };

  // `positions`: three corners per piece; `normals`: one unit winding normal per piece. Both
  // are read at every cut and must outlive the hierarchy.
  NearHierarchy(const Vec3f* positions, const std::vector<Vec3f>& normals);

  // What the cut may do with a node it reaches that is not wholly beyond alpha, below the tangent
  // plane or coplanar: open it, take it whole (into `nodes`), or skip it (nothing of it counts).
  enum class Choice { kOpen, kTake, kSkip };
  // A node as the cut sees it from the receiver.
  struct View {
    uint32_t index;
    const Node& node;
    Vec3f to_centre;  // node.centre - x
    float distance;   // length(to_centre)
    float height;     // dot(to_centre, n): the centre's height above the tangent plane
    bool inside;      // wholly within alpha: its pieces need no distance test
  };

  // The cut for receiver x with unit normal n: `pieces` receives the pieces within alpha that
  // `accept(piece)` (the caller's culls) lets through, `nodes` the nodes `choose(View)` takes
  // whole, both in a fixed traversal order. Returns how many pieces the cut looked at in the
  // leaves it reached (a statistic). A `choose` that always opens gives exactly the pieces within
  // alpha.
  template <class Accept, class Choose>
  size_t cut(Vec3f x, Vec3f n, float alpha, Accept&& accept, Choose&& choose, std::vector<uint32_t>* pieces,
             std::vector<uint32_t>* nodes) const;

  // The disks' criterion (near_solid_angle > 0): a node wholly within alpha, above the tangent
  // plane, its normals within kNearMinConeCos, subtending less than max_solid_angle
  // (pi r^2 / d^2, with d > 1.5 r), may be drawn as one disk; one that, so placed, faces away as a
  // whole is skipped.
  static Choice disk_choice(const View& v, float max_solid_angle);

  const Node& node(uint32_t i) const { return nodes_[i]; }
  size_t node_count() const { return nodes_.size(); }
  // The pieces below node i: order()[begin, end).
  void piece_range(uint32_t i, uint32_t* begin, uint32_t* end) const;
  const std::vector<uint32_t>& order() const { return order_; }
  // The leaf that holds a piece.
  uint32_t leaf_of(uint32_t piece) const { return leaf_of_[piece]; }
  size_t memory_bytes() const {
    return nodes_.capacity() * (sizeof(Node) + 2 * sizeof(uint32_t)) +
           (order_.capacity() + leaf_of_.capacity()) * sizeof(uint32_t);
  }

 private:
  struct Build;
  void build(uint32_t index, uint32_t begin, uint32_t end, Build& b);
  void finish_leaf(uint32_t index, const Bounds3f& bounds);
  void finish_inner(uint32_t index, const Bounds3f& bounds);
  void exact_radius(uint32_t index);  // from the pieces' corners, about the node's centre
  void exact_cone(uint32_t index);    // from the pieces' normals, about the node's normal

  const Vec3f* positions_;
  const std::vector<Vec3f>& normals_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;        // piece ids, each node's contiguous
  std::vector<uint32_t> begin_, end_;  // per node: its range in order_
  std::vector<uint32_t> leaf_of_;      // per piece: its leaf
};

// How far above the receiver's tangent plane a node's centre must lie, in node radii, to be drawn
// as a disk: a small node that straddles the plane is drawn whole (its part below the horizon
// has cosines near 0 at the receiver).
inline constexpr float kNearMinHeight = 0.0f;
// Nodes whose normals spread wider than this (cos, about 25 degrees) are opened: one disk with
// one mean normal and one mean radiance would misstate what the receiver sees of them (a
// sphere's lit top and dark underside; an order-2 SH of the pieces' power leaks the top into the
// underside by 6% of its weight, which a sunlit top 20x brighter turns into 100%).
inline constexpr float kNearMinConeCos = 0.9f;

template <class Accept, class Choose>
size_t NearHierarchy::cut(Vec3f x, Vec3f n, float alpha, Accept&& accept, Choose&& choose,
                          std::vector<uint32_t>* pieces, std::vector<uint32_t>* nodes) const {
  pieces->clear();
  nodes->clear();
  if (nodes_.empty()) return 0;
  size_t tested = 0;
  // A node wholly within alpha by a margin (1e-5 of alpha, which absorbs the rounding of d and
  // the radius) passes that on to its pieces: they need no distance test.
  const float inside_limit = alpha * (1 - 1e-5f);
  struct Entry {
    uint32_t node;
    bool inside;
  };
  thread_local std::vector<Entry> stack;
  stack.assign(1, Entry{0, false});
  while (!stack.empty()) {
    const Entry entry = stack.back();
    stack.pop_back();
    const Node& node = nodes_[entry.node];
    const Vec3f to_centre = node.centre - x;
    const float d = length(to_centre);
    if (d - node.radius > alpha) continue;  // wholly beyond alpha
    const float height = dot(to_centre, n);
    // The corners' box reaches this far along n from the centre (a floor's nodes are thin).
    const Vec3f& e = node.half_extent;
    const float reach_along_n = std::abs(n.x) * e.x + std::abs(n.y) * e.y + std::abs(n.z) * e.z;
    if (height < -reach_along_n) continue;  // wholly below the tangent plane
    if (node.cone_cos > 0) {
      // Every normal within the cone is within the cone's angle plus the mean normal's angle of
      // n: when even that sum passes the pieces' coplanar cull (n_t . n >= 0.99, the receiver's
      // own surface), none of the node's pieces would be kept.
      const float cos_n = dot(node.normal, n);
      const float sin_n = std::sqrt(std::max(0.0f, 1.0f - cos_n * cos_n));
      if (cos_n * node.cone_cos - sin_n * node.cone_sin >= kCoplanarCos) continue;
    }
    const bool inside = entry.inside || d + node.radius <= inside_limit;
    const Choice choice = choose(View{entry.node, node, to_centre, d, height, inside});
    if (choice == Choice::kSkip) continue;
    if (choice == Choice::kTake) {
      nodes->push_back(entry.node);
      continue;
    }
    if (node.count > 0) {
      tested += node.count;
      for (uint32_t k = node.first; k < node.first + node.count; ++k) {
        const uint32_t p = order_[k];
        if (!accept(p)) continue;
        if (!inside) {
          const Vec3f q = closest_point_on_triangle(x, positions_[3 * p], positions_[3 * p + 1], positions_[3 * p + 2]);
          if (length_squared(q - x) > alpha * alpha) continue;
        }
        pieces->push_back(p);
      }
      continue;
    }
    // Right child first on the stack, so that the left one (lower ids) is visited first.
    stack.push_back(Entry{node.second, inside});
    stack.push_back(Entry{node.first, inside});
  }
  return tested;
}

}  // namespace nearfar
