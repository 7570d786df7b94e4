// A nanoflann k-d tree over a vector of points that have a `position` member (photons,
// irradiance estimates, area points). The tree refers to the vector, which must outlive it and
// keep its address.
#pragma once

#include <nanoflann.hpp>

#include <cstdint>
#include <vector>

namespace nearfar {

template <typename T>
struct PointCloud {
  const std::vector<T>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(size_t i, size_t d) const { return points[i].position[int(d)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

template <typename T>
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud<T>>,
                                                   PointCloud<T>, 3, uint32_t>;

}  // namespace nearfar
