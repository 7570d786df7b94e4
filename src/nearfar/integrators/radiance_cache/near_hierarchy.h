// A hierarchy over the near-field pieces (issue 14; research note sections 1.2-1.3, 6): a binary
// BVH whose nodes aggregate their pieces (bounding sphere, area, area-weighted normal, normal
// cone), cut per query by a solid-angle criterion as in point-based GI (Christensen 2008;
// Pixie's point hierarchy), so that a query's cost follows the solid angle it must resolve, not
// the tessellation: pieces close to the receiver are evaluated exactly, groups of small, distant
// pieces as one disk.
//
// A node is drawn as a disk only when it lies wholly inside the alpha ball (so the near field
// keeps exactly the pieces within alpha), wholly above the receiver's tangent plane, its normals
// within a cone, and it subtends less than `max_solid_angle` (pi r^2 / d^2, with d > 1.5 r).
// Otherwise it is opened; a leaf's pieces are tested one by one with the exact point-triangle
// distance, as the flat point query does. Nodes whose normal cone shows that every piece would
// fail the coplanar cull (the receiver's own surface) are skipped whole. Immutable and
// thread-safe once built.
#pragma once

#include <cstdint>
#include <vector>

#include "nearfar/math/vec.h"

namespace nearfar {

// The pieces' coplanar cull (cull 2 of method.md 3.4): a piece whose normal n_t has
// n_t . n >= this with the receiver's normal n is the receiver's own surface and is left out.
// Shared by NearField's culls, its ray-traced reference and the hierarchy's whole-node cull.
inline constexpr float kCoplanarCos = 0.99f;

class NearHierarchy {
 public:
  struct Node {
    Vec3f centre;           // bounding sphere of the pieces' corners
    float radius = 0;
    Vec3f normal_sum{0.0f};  // sum of A_i n_i (the projected area towards -w is dot(normal_sum, -w))
    Vec3f normal{0.0f, 0.0f, 1.0f};  // normal_sum normalised
    Vec3f centroid{0.0f};             // area-weighted centroid of the pieces (where the disk is)
    float area = 0;          // sum of A_i
    float cone_cos = 1;      // min over pieces of n_i . N (N = normal_sum normalised)
    uint32_t first = 0;      // leaf: first index into order(); inner: index of the left child
    uint32_t count = 0;      // leaf: number of pieces; inner: 0 (the right child is first + 1)
  };

  // Called for each piece found within alpha: false leaves it out (the caller's culls).
  using Filter = bool (*)(const void* context, uint32_t piece);

  // `positions`: three corners per piece; `normals`: one unit winding normal per piece. Both
  // are read at every cut and must outlive the hierarchy.
  NearHierarchy(const Vec3f* positions, const std::vector<Vec3f>& normals);

  // The cut for receiver x with unit normal n: `pieces` receives the pieces within alpha that
  // `filter` accepts, `nodes` the nodes drawn as disks, both in a fixed traversal order. Returns how
  // many pieces were tested at the leaves. max_solid_angle 0 opens every node (the flat answer).
  size_t cut(Vec3f x, Vec3f n, float alpha, float max_solid_angle, Filter filter, const void* context,
             std::vector<uint32_t>* pieces, std::vector<uint32_t>* nodes) const;

  const Node& node(uint32_t i) const { return nodes_[i]; }
  size_t node_count() const { return nodes_.size(); }
  // The pieces below node i: order()[begin, end).
  void piece_range(uint32_t i, uint32_t* begin, uint32_t* end) const;
  const std::vector<uint32_t>& order() const { return order_; }
  size_t memory_bytes() const {
    return nodes_.size() * (sizeof(Node) + 2 * sizeof(uint32_t)) + order_.size() * sizeof(uint32_t);
  }

 private:
  void build(uint32_t node, const std::vector<Vec3f>& centroids);
  void finish(uint32_t node);

  const Vec3f* positions_;
  const std::vector<Vec3f>& normals_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;        // piece ids, each node's contiguous
  std::vector<uint32_t> begin_, end_;  // per node: its range in order_
};

}  // namespace nearfar
