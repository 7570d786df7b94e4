#include "nearfar/integrators/radiance_cache/near_hierarchy.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace nearfar {
namespace {

// Pieces per leaf. On the displaced floor at 640x480 (two interleaved rounds) 16 took the image
// phase as fast as 8 at 720k triangles (4.86 / 4.83 s) and 2-4% faster at 3M (8.8 / 9.1 s), for
// half the hierarchy's memory (18 / 31 bytes a piece) and a faster build; 4 and 32 were slower.
constexpr uint32_t kLeafSize = 16;
// Ranges at least this large build their two halves in parallel.
constexpr uint32_t kParallelRange = 1u << 14;
// Inner nodes over at most this many pieces get their sphere's radius and their normal cone
// exactly, from the pieces; larger ones bound them from their children's (one pass over the
// pieces per level would make the build O(n log n) in corner reads; the bounds are looser only
// where the cut rarely stops).
constexpr uint32_t kExactRange = 64;

// Nodes in the subtree over m pieces: median splits (m / 2 to the left) down to leaves of at
// most kLeafSize. The sizes at one depth are the floor and the ceiling of one quotient, so the
// memo stays at about two entries per level.
uint32_t subtree_nodes(uint32_t m, std::map<uint32_t, uint32_t>& memo) {
  if (m <= kLeafSize) return 1;
  const auto it = memo.find(m);
  if (it != memo.end()) return it->second;
  const uint32_t count = 1 + subtree_nodes(m / 2, memo) + subtree_nodes(m - m / 2, memo);
  memo.emplace(m, count);
  return count;
}

}  // namespace

// What the build shares between its tasks: read-only once made.
struct NearHierarchy::Build {
  // The pieces' centroids with their ids, partitioned in place by the median splits: each
  // split streams through its own contiguous range instead of reading centroids scattered by
  // id (docs/integrators.md, "The near field at 10M triangles").
  struct Item {
    Vec3f centroid;
    uint32_t piece;
  };
  std::vector<Item> items;
  std::map<uint32_t, uint32_t> subtree;  // subtree_nodes, filled before the parallel part
  std::vector<Bounds3f> corner_bounds;   // per node: the box of its pieces' corners
};

NearHierarchy::NearHierarchy(const Vec3f* positions, const std::vector<Vec3f>& normals)
    : positions_(positions), normals_(normals) {
  const uint32_t n = uint32_t(normals.size());
  if (n == 0) return;
  Build b;
  b.items.resize(n);
  order_.resize(n);
  leaf_of_.resize(n);
  for (uint32_t i = 0; i < n; ++i)
    b.items[i] = Build::Item{(positions[3 * i] + positions[3 * i + 1] + positions[3 * i + 2]) / 3.0f, i};
  // Depth-first layout fixed by the sizes alone (left child next, right child after the left
  // subtree), so that the tasks can fill their nodes in any order.
  const uint32_t count = subtree_nodes(n, b.subtree);
  nodes_.resize(count);
  begin_.resize(count);
  end_.resize(count);
  b.corner_bounds.resize(count);
  build(0, 0, n, b);
}

void NearHierarchy::build(uint32_t index, uint32_t begin, uint32_t end, Build& b) {
  begin_[index] = begin;
  end_[index] = end;
  if (end - begin <= kLeafSize) {
    // In id order: the leaf's order (and its floating-point sums) is then a function of its set
    // of pieces alone, which the median splits fix, not of how nth_element left them.
    for (uint32_t i = begin; i < end; ++i) order_[i] = b.items[i].piece;
    std::sort(order_.begin() + begin, order_.begin() + end);
    for (uint32_t i = begin; i < end; ++i) leaf_of_[order_[i]] = index;
    Bounds3f bounds;
    for (uint32_t i = begin; i < end; ++i)
      for (int k = 0; k < 3; ++k) bounds.extend(positions_[3 * order_[i] + k]);
    b.corner_bounds[index] = bounds;
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    finish_leaf(index, bounds);
    return;
  }
  Bounds3f centroid_bounds;
  for (uint32_t i = begin; i < end; ++i) centroid_bounds.extend(b.items[i].centroid);
  const Vec3f extent = centroid_bounds.diagonal();
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const uint32_t mid = begin + (end - begin) / 2;
  // Median split; ties broken by piece id, so that the tree does not depend on the sort.
  std::nth_element(b.items.begin() + begin, b.items.begin() + mid, b.items.begin() + end,
                   [axis](const Build::Item& p, const Build::Item& q) {
                     const float cp = p.centroid[axis], cq = q.centroid[axis];
                     return cp != cq ? cp < cq : p.piece < q.piece;
                   });
  const uint32_t left = index + 1;
  const uint32_t right = left + (mid - begin <= kLeafSize ? 1 : b.subtree.at(mid - begin));
  nodes_[index].first = left;
  nodes_[index].second = right;
  nodes_[index].count = 0;
  if (end - begin >= kParallelRange) {
    tbb::parallel_invoke([&] { build(left, begin, mid, b); }, [&] { build(right, mid, end, b); });
  } else {
    build(left, begin, mid, b);
    build(right, mid, end, b);
  }
  Bounds3f bounds = b.corner_bounds[left];
  bounds.extend(b.corner_bounds[right]);
  b.corner_bounds[index] = bounds;
  finish_inner(index, bounds);
}

void NearHierarchy::finish_leaf(uint32_t index, const Bounds3f& bounds) {
  Node& node = nodes_[index];
  node.centre = bounds.center();
  node.half_extent = bounds.diagonal() * 0.5f;
  exact_radius(index);
  node.area = 0;
  node.normal_sum = Vec3f(0.0f);
  node.centroid = Vec3f(0.0f);
  for (uint32_t i = begin_[index]; i < end_[index]; ++i) {
    const uint32_t p = order_[i];
    const Vec3f a = positions_[3 * p], b = positions_[3 * p + 1], c = positions_[3 * p + 2];
    const float area = 0.5f * length(cross(b - a, c - a));
    node.area += area;
    node.normal_sum += normals_[p] * area;
    node.centroid += (a + b + c) * (area / 3.0f);
  }
  node.centroid = node.area > 0 ? node.centroid / node.area : node.centre;
  const float len = length(node.normal_sum);
  node.normal = len > 0 ? node.normal_sum / len : Vec3f(0, 0, 1);
  exact_cone(index);
}

void NearHierarchy::exact_radius(uint32_t index) {
  Node& node = nodes_[index];
  node.radius = 0;
  for (uint32_t i = begin_[index]; i < end_[index]; ++i)
    for (int k = 0; k < 3; ++k) node.radius = std::max(node.radius, length(positions_[3 * order_[i] + k] - node.centre));
}

void NearHierarchy::exact_cone(uint32_t index) {
  Node& node = nodes_[index];
  node.cone_cos = length(node.normal_sum) > 0 ? 1.0f : -1.0f;
  for (uint32_t i = begin_[index]; i < end_[index]; ++i)
    node.cone_cos = std::min(node.cone_cos, dot(normals_[order_[i]], node.normal));
  node.cone_sin = std::sqrt(std::max(0.0f, 1.0f - node.cone_cos * node.cone_cos));
}

void NearHierarchy::finish_inner(uint32_t index, const Bounds3f& bounds) {
  Node& node = nodes_[index];
  const Node& l = nodes_[node.first];
  const Node& r = nodes_[node.second];
  node.centre = bounds.center();
  node.half_extent = bounds.diagonal() * 0.5f;
  node.area = l.area + r.area;
  node.normal_sum = l.normal_sum + r.normal_sum;
  node.centroid = node.area > 0 ? (l.centroid * l.area + r.centroid * r.area) / node.area : node.centre;
  const float len = length(node.normal_sum);
  node.normal = len > 0 ? node.normal_sum / len : Vec3f(0, 0, 1);
  if (end_[index] - begin_[index] <= kExactRange) {
    exact_radius(index);
    exact_cone(index);
    return;
  }
  // Bounds from the children: every corner lies in a child's sphere, every normal in a child's
  // cone, and a child's cone about N is at most its own angle plus the angle between the axes.
  node.radius = std::max(length(l.centre - node.centre) + l.radius, length(r.centre - node.centre) + r.radius);
  node.cone_cos = 1;
  if (!(len > 0)) node.cone_cos = -1;
  for (const Node* child : {&l, &r}) {
    if (node.cone_cos <= -1) break;
    if (child->cone_cos <= -1) {
      node.cone_cos = -1;
      break;
    }
    const float axis_cos = std::clamp(dot(child->normal, node.normal), -1.0f, 1.0f);
    const float angle = std::acos(axis_cos) + std::acos(std::clamp(child->cone_cos, -1.0f, 1.0f));
    node.cone_cos = std::min(node.cone_cos, angle >= kPi ? -1.0f : std::cos(angle));
  }
  node.cone_sin = std::sqrt(std::max(0.0f, 1.0f - node.cone_cos * node.cone_cos));
}

NearHierarchy::Choice NearHierarchy::disk_choice(const View& v, float max_solid_angle) {
  const Node& node = v.node;
  const bool drawable = max_solid_angle > 0 && v.inside && v.height > kNearMinHeight * node.radius &&
                        v.distance > 1.5f * node.radius &&
                        kPi * node.radius * node.radius < max_solid_angle * v.distance * v.distance &&
                        node.cone_cos >= kNearMinConeCos;
  if (!drawable) return Choice::kOpen;
  // Facing away as a whole (the one-sided cull of the pieces): nothing to draw.
  return dot(node.normal_sum, -v.to_centre) > 0 ? Choice::kTake : Choice::kSkip;
}

void NearHierarchy::piece_range(uint32_t i, uint32_t* begin, uint32_t* end) const {
  *begin = begin_[i];
  *end = end_[i];
}

}  // namespace nearfar
