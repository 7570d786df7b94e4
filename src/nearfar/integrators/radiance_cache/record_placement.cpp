#include "nearfar/integrators/radiance_cache/record_placement.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

std::vector<ShadingPoint> collect_shading_points(const Scene& scene, const ImageSampling& image,
                                                 double* pixel_footprint, std::vector<float>* footprints) {
  const Camera& camera = scene.camera();
  const std::array<int, 4>& window = image.window();
  const int w = image.window_width(), h = image.window_height();
  std::vector<ShadingPoint> per_pixel(size_t(w) * h);
  std::vector<uint8_t> valid(size_t(w) * h, 0);
  std::vector<float> footprint(size_t(w) * h, 0.0f);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& r) {
    RayCounters rays;
    for (int y = r.begin(); y != r.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const Ray ray = camera.generate_ray({window[0] + x + 0.5f, window[1] + y + 0.5f});
        SurfaceHit hit;
        if (!scene.intersect(ray, &hit, rays)) continue;
        const size_t i = size_t(y) * w + x;
        const FacingNormals facing = hit.facing(-ray.direction);
        per_pixel[i].n = facing.n;
        per_pixel[i].ng = facing.ng;
        per_pixel[i].p = hit.p;
        valid[i] = 1;
        const Ray next = camera.generate_ray({window[0] + x + 1.5f, window[1] + y + 0.5f});
        footprint[i] = hit.t * length(next.direction - ray.direction);
      }
  });
  std::vector<ShadingPoint> points;
  std::vector<float> sizes;
  for (size_t i = 0; i < per_pixel.size(); ++i)
    if (valid[i]) {
      points.push_back(per_pixel[i]);
      sizes.push_back(footprint[i]);
    }
  if (footprints) *footprints = sizes;
  if (!sizes.empty()) {
    std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
    *pixel_footprint = sizes[sizes.size() / 2];
  }
  return points;
}

Cluster describe_cluster(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids) {
  Cluster c;
  Vec3f sum(0.0f), nsum(0.0f);
  for (uint32_t i : ids) {
    sum += points[i].p;
    nsum += points[i].n;
  }
  c.centroid = sum / float(ids.size());
  const float nl = length(nsum);
  c.normal = nl > 0 ? nsum / nl : points[ids[0]].n;
  for (uint32_t i : ids) {
    c.radius = std::max(c.radius, length(points[i].p - c.centroid));
    c.min_cos = std::min(c.min_cos, dot(c.normal, points[i].n));
  }
  return c;
}

bool should_split(const Cluster& c, float max_radius, float cos_spread, SplitRule rule) {
  const bool large = c.radius > max_radius, spread = c.min_cos < cos_spread;
  return rule == SplitRule::kAnd ? (large && spread) : (large || spread);
}

void two_means(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids, float alpha,
               const Cluster& c, std::vector<uint32_t>* left, std::vector<uint32_t>* right) {
  auto distance = [&](uint32_t i, Vec3f p, Vec3f n) {
    return length(points[i].p - p) + alpha * (1.0f - dot(points[i].n, n));
  };
  // Seeds: the point farthest from the centroid, then the point farthest from that one.
  uint32_t a = ids[0], b = ids[0];
  float best = -1;
  for (uint32_t i : ids)
    if (const float d = distance(i, c.centroid, c.normal); d > best) { best = d; a = i; }
  best = -1;
  for (uint32_t i : ids)
    if (const float d = distance(i, points[a].p, points[a].n); d > best) { best = d; b = i; }
  Vec3f pa = points[a].p, na = points[a].n, pb = points[b].p, nb = points[b].n;
  for (int iteration = 0; iteration < 4; ++iteration) {
    left->clear();
    right->clear();
    Vec3f sa(0.0f), sb(0.0f), ma(0.0f), mb(0.0f);
    for (uint32_t i : ids) {
      if (distance(i, pa, na) <= distance(i, pb, nb)) {
        left->push_back(i); sa += points[i].p; ma += points[i].n;
      } else {
        right->push_back(i); sb += points[i].p; mb += points[i].n;
      }
    }
    if (left->empty() || right->empty()) break;
    pa = sa / float(left->size());
    pb = sb / float(right->size());
    if (length(ma) > 0) na = normalize(ma);
    if (length(mb) > 0) nb = normalize(mb);
  }
  if (left->empty() || right->empty()) {
    // Degenerate (identical points): split the id list in half.
    left->assign(ids.begin(), ids.begin() + ids.size() / 2);
    right->assign(ids.begin() + ids.size() / 2, ids.end());
  }
}

}  // namespace nearfar
