#include "nearfar/gi/surface_area_samples.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "nearfar/gi/kd_point_cloud.h"
#include "nearfar/math/rng.h"
#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

using Point = SurfaceAreaSamples::Point;

// A nanoflann result set that sums the points within the soft ball whose normal is compatible
// with n, each weighted by the ball's edge (nothing is stored: a search allocates nothing).
class CompatibleCount {
 public:
  CompatibleCount(const std::vector<Point>& points, Vec3f n, float r, float edge)
      : points_(points), n_(n), inner2_(sq(r * (1 - edge))), outer_(r * (1 + edge)), outer2_(sq(outer_)),
        inv_band_(edge > 0 ? 1 / (2 * edge * r) : 0) {}
  size_t size() const { return 1; }
  bool full() const { return true; }
  float worstDist() const { return outer2_; }
  bool addPoint(float d2, uint32_t index) {
    if (d2 >= outer2_ || !(std::abs(dot(points_[index].normal, n_)) > 0.5f)) return true;
    sum_ += d2 <= inner2_ ? 1.0 : double((outer_ - std::sqrt(d2)) * inv_band_);
    return true;
  }
  double sum() const { return sum_; }

 private:
  static float sq(float x) { return x * x; }
  const std::vector<Point>& points_;
  Vec3f n_;
  float inner2_, outer_, outer2_, inv_band_;
  double sum_ = 0;
};

float unit_float(uint64_t h) { return float(h >> 40) * 0x1p-24f; }

// The R2 sequence's increments (Roberts 2018: 1/g and 1/g^2 for the plastic number g).
constexpr float kR2a = 0.75487766624669276f, kR2b = 0.56984029099805327f;
constexpr uint64_t kAreaSeed = 0xA4EA5A3Bull;

}  // namespace

struct SurfaceAreaSamples::Level {
  std::vector<Point> points;
  float density = 0;
  PointCloud<Point> cloud{points};
  KdTree<Point> tree{3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)};
};

namespace {

// The points of one level: counts by systematic sampling along the triangles' order (triangle t
// gets floor(S_{t+1} density + o) - floor(S_t density + o) points, S_t the area of the triangles
// before it, o a hashed offset), so that every triangle, and every run of consecutive triangles,
// gets its area's worth within one: meshes store neighbours near each other, so a disc over
// thousands of small triangles holds its area's worth within a few points, where independent
// rounding per triangle would leave it 1/sqrt(count) off. In each triangle, the R2 sequence.
std::vector<Point> place_points(const Scene& scene, const std::vector<float>& area, float density, uint64_t level) {
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  const size_t triangles = area.size();
  std::vector<uint64_t> first(triangles + 1, 0);
  const double offset = double(unit_float(hash_combine(kAreaSeed, level)));
  double before = 0;
  for (size_t t = 0; t < triangles; ++t) {
    before += double(area[t]);
    first[t + 1] = uint64_t(std::floor(before * double(density) + offset));
  }
  std::vector<Point> points(first[triangles]);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, triangles, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t) {
      if (first[t + 1] == first[t]) continue;
      const Vec3f a = pos[idx[3 * t]], b = pos[idx[3 * t + 1]], c = pos[idx[3 * t + 2]];
      const Vec3f ng = normalize(cross(b - a, c - a));
      const uint64_t h = hash_combine(kAreaSeed, level, t);
      float u = unit_float(h), v = unit_float(mix_bits(h));
      for (uint64_t s = first[t]; s < first[t + 1]; ++s) {
        u += kR2a;
        v += kR2b;
        u -= std::floor(u);
        v -= std::floor(v);
        // The unit square folded onto the triangle (area-preserving, keeps the points even).
        const float fu = u + v > 1 ? 1 - u : u, fv = u + v > 1 ? 1 - v : v;
        points[s] = {a + fu * (b - a) + fv * (c - a), ng};
      }
    }
  });
  return points;
}

}  // namespace

SurfaceAreaSamples::SurfaceAreaSamples(const Scene& scene, float density, size_t max_points) {
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  const size_t triangles = scene.triangle_count();
  std::vector<float> area(triangles);
  double total = 0;
  for (size_t t = 0; t < triangles; ++t) {
    const Vec3f a = pos[idx[3 * t]], b = pos[idx[3 * t + 1]], c = pos[idx[3 * t + 2]];
    area[t] = 0.5f * length(cross(b - a, c - a));
    if (std::isfinite(area[t])) total += area[t]; else area[t] = 0;
  }
  total_area_ = float(total);
  if (!(density > 0) || !(total > 0)) return;
  // All levels together hold 1 + 1/8 + 1/64 + ... < 8/7 of the finest one's points.
  const double finest = double(max_points) * 7.0 / 8.0;
  if (total * double(density) > finest) density = float(finest / total);
  density_ = density;
  for (int l = 0; l < kLevels; ++l) {
    auto level = std::make_unique<Level>();
    level->density = density / float(1 << (3 * l));
    level->points = place_points(scene, area, level->density, uint64_t(l));
    if (level->points.empty()) break;
    level->tree.buildIndex();
    levels_.push_back(std::move(level));
  }
}

SurfaceAreaSamples::~SurfaceAreaSamples() = default;

size_t SurfaceAreaSamples::point_count() const {
  size_t n = 0;
  for (const auto& l : levels_) n += l->points.size();
  return n;
}

CoveredArea SurfaceAreaSamples::compatible_area(Vec3f p, Vec3f n, float r2, float edge, float min_points) const {
  if (levels_.empty()) return {};
  // The coarsest level whose open disc still holds min_points (a sparse region's large radius
  // would otherwise visit thousands of the finest points).
  const float disc = kPi * r2;
  size_t l = 0;
  while (l + 1 < levels_.size() && levels_[l + 1]->density * disc >= min_points) ++l;
  const Level& level = *levels_[l];
  CompatibleCount count(level.points, n, std::sqrt(r2), edge);
  level.tree.findNeighbors(count, &p.x, nanoflann::SearchParams());
  // On an open plane the soft ball holds pi r^2 (1 + edge^2 / 3) of area: divided out.
  return {float(count.sum() / (1.0 + edge * edge / 3.0) / double(level.density)), level.density * disc};
}

size_t SurfaceAreaSamples::memory_bytes() const {
  size_t bytes = 0;
  for (const auto& l : levels_) bytes += l->points.capacity() * sizeof(Point) + l->tree.usedMemory(l->tree);
  return bytes;
}

}  // namespace nearfar
