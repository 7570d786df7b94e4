#include "nearfar/integrators/radiance_cache/near_hierarchy.h"

#include <algorithm>
#include <cmath>

#include "nearfar/accel/embree_point_query.h"

namespace nearfar {
namespace {

constexpr uint32_t kLeafSize = 8;
// Nodes whose normals spread wider than this (cos, about 25 degrees) are opened: one disk with
// one mean normal and one mean radiance would misstate what the receiver sees of them (a
// sphere's lit top and dark underside; an order-2 SH of the pieces' power leaks the top into the
// underside by 6% of its weight, which a sunlit top 20x brighter turns into 100%).
constexpr float kMinConeCos = 0.9f;
// How far above the receiver's tangent plane a node's centre must lie, in node radii, to be drawn
// as a disk: a small node that straddles the plane is drawn whole (its part below the horizon
// has cosines near 0 at the receiver).
constexpr float kMinHeight = 0.0f;

}  // namespace

NearHierarchy::NearHierarchy(const Vec3f* positions, const std::vector<Vec3f>& normals)
    : positions_(positions), normals_(normals) {
  const uint32_t n = uint32_t(normals.size());
  order_.resize(n);
  std::vector<Vec3f> centroids(n);
  for (uint32_t i = 0; i < n; ++i) {
    order_[i] = i;
    centroids[i] = (positions[3 * i] + positions[3 * i + 1] + positions[3 * i + 2]) / 3.0f;
  }
  if (n == 0) return;
  nodes_.reserve(2 * (n / kLeafSize + 1));
  nodes_.emplace_back();
  begin_.push_back(0);
  end_.push_back(n);
  build(0, centroids);
}

void NearHierarchy::build(uint32_t index, const std::vector<Vec3f>& centroids) {
  const uint32_t begin = begin_[index], end = end_[index];
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    finish(index);
    return;
  }
  Bounds3f bounds;
  for (uint32_t i = begin; i < end; ++i) bounds.extend(centroids[order_[i]]);
  const Vec3f extent = bounds.diagonal();
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const uint32_t mid = begin + (end - begin) / 2;
  // Median split; ties broken by piece id, so that the tree does not depend on the sort.
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](uint32_t a, uint32_t b) {
    const float ca = centroids[a][axis], cb = centroids[b][axis];
    return ca != cb ? ca < cb : a < b;
  });
  const uint32_t left = uint32_t(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  begin_.push_back(begin);
  end_.push_back(mid);
  begin_.push_back(mid);
  end_.push_back(end);
  nodes_[index].first = left;
  nodes_[index].count = 0;
  build(left, centroids);
  build(left + 1, centroids);
  finish(index);
}

void NearHierarchy::finish(uint32_t index) {
  Node& node = nodes_[index];
  Bounds3f bounds;
  for (uint32_t i = begin_[index]; i < end_[index]; ++i)
    for (int k = 0; k < 3; ++k) bounds.extend(positions_[3 * order_[i] + k]);
  node.centre = bounds.center();
  node.radius = 0;
  node.area = 0;
  node.normal_sum = Vec3f(0.0f);
  node.centroid = Vec3f(0.0f);
  for (uint32_t i = begin_[index]; i < end_[index]; ++i) {
    const uint32_t p = order_[i];
    const Vec3f a = positions_[3 * p], b = positions_[3 * p + 1], c = positions_[3 * p + 2];
    for (const Vec3f& v : {a, b, c}) node.radius = std::max(node.radius, length(v - node.centre));
    const float area = 0.5f * length(cross(b - a, c - a));
    node.area += area;
    node.normal_sum += normals_[p] * area;
    node.centroid += (a + b + c) * (area / 3.0f);
  }
  node.centroid = node.area > 0 ? node.centroid / node.area : node.centre;
  const float len = length(node.normal_sum);
  const Vec3f mean = len > 0 ? node.normal_sum / len : Vec3f(0, 0, 1);
  node.normal = mean;
  node.cone_cos = len > 0 ? 1.0f : -1.0f;
  for (uint32_t i = begin_[index]; i < end_[index]; ++i) node.cone_cos = std::min(node.cone_cos, dot(normals_[order_[i]], mean));
}

void NearHierarchy::piece_range(uint32_t i, uint32_t* begin, uint32_t* end) const {
  *begin = begin_[i];
  *end = end_[i];
}

size_t NearHierarchy::cut(Vec3f x, Vec3f n, float alpha, float max_solid_angle, Filter filter, const void* context,
                          std::vector<uint32_t>* pieces, std::vector<uint32_t>* nodes) const {
  pieces->clear();
  nodes->clear();
  if (nodes_.empty()) return 0;
  size_t tested = 0;
  thread_local std::vector<uint32_t> stack;
  stack.assign(1, 0);
  while (!stack.empty()) {
    const uint32_t i = stack.back();
    stack.pop_back();
    const Node& node = nodes_[i];
    const Vec3f to_centre = node.centre - x;
    const float d = length(to_centre);
    if (d - node.radius > alpha) continue;               // wholly beyond alpha
    const float height = dot(to_centre, n);
    if (height < -node.radius) continue;                 // wholly below the tangent plane
    if (node.cone_cos > 0) {
      // Every normal within the cone is within the cone's angle plus the mean normal's angle of
      // n: when even that sum passes the pieces' coplanar cull (n_t . n >= 0.99, the receiver's
      // own surface), none of the node's pieces would be kept.
      const float cos_n = dot(node.normal, n);
      const float sin_n = std::sqrt(std::max(0.0f, 1.0f - cos_n * cos_n));
      const float sin_c = std::sqrt(std::max(0.0f, 1.0f - node.cone_cos * node.cone_cos));
      if (cos_n * node.cone_cos - sin_n * sin_c >= kCoplanarCos) continue;
    }
    if (node.count > 0) {
      for (uint32_t k = node.first; k < node.first + node.count; ++k) {
        const uint32_t p = order_[k];
        ++tested;
        const Vec3f q = closest_point_on_triangle(x, positions_[3 * p], positions_[3 * p + 1], positions_[3 * p + 2]);
        if (length(q - x) > alpha) continue;
        if (filter && !filter(context, p)) continue;
        pieces->push_back(p);
      }
      continue;
    }
    const bool drawable = max_solid_angle > 0 && d + node.radius <= alpha && height > kMinHeight * node.radius &&
                          d > 1.5f * node.radius && kPi * node.radius * node.radius < max_solid_angle * d * d &&
                          node.cone_cos >= kMinConeCos;
    if (drawable) {
      // Facing away as a whole (the one-sided cull of the pieces): nothing to draw.
      if (dot(node.normal_sum, -to_centre) > 0) nodes->push_back(i);
      continue;
    }
    // Right child first on the stack, so that the left one (lower ids) is visited first.
    stack.push_back(node.first + 1);
    stack.push_back(node.first);
  }
  return tested;
}

}  // namespace nearfar
