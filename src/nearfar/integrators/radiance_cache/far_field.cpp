#include "nearfar/integrators/radiance_cache/far_field.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/path_tracer.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

struct Cluster {
  Vec3f centroid, normal;
  float radius = 0;
  float min_cos = 1;  // min N . n_i
};

Cluster describe(const std::vector<ShadingPoint>& points, const std::vector<uint32_t>& ids) {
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

// Top-down 2-means with the distance |P - Pc| + alpha (1 - N . Nc) and a few Lloyd iterations.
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

struct Builder {
  const Scene& scene;
  const SecondaryRadiance& source;
  const std::vector<ShadingPoint>& points;
  const RadianceCacheSettings& settings;
  float alpha;
  uint64_t seed;
  const std::atomic<bool>* cancel;
  float cos_spread;
  std::mutex mutex;
  std::vector<FarFieldRecord> records;
  std::atomic<uint64_t> rays{0}, aborted{0};

  bool should_split(const Cluster& c) const {
    const bool large = c.radius > alpha, spread = c.min_cos < cos_spread;
    return settings.split_rule == "and" ? (large && spread) : (large || spread);
  }

  // Traces the record's far-field rays and fits the SH. False when a ray hit nearer than the
  // cluster radius while the cluster is larger than alpha (the record must be split).
  bool fit(const std::vector<uint32_t>& ids, const Cluster& c, FarFieldRecord* record) {
    const uint32_t first = *std::min_element(ids.begin(), ids.end());
    const float tnear = settings.far_tnear * alpha;
    const bool may_abort = c.radius > alpha && ids.size() >= 2;
    ShLeastSquares least_squares;
    ShRgb projection;
    RayCounters counters;
    const int n = settings.rays_per_record;
    bool aborted_here = false;
    for (int j = 0; j < n; ++j) {
      Sampler sampler(seed, first, 0x5eedu, uint32_t(j));
      const float u = sampler.get_1d();
      const ShadingPoint& sp = points[ids[std::min(ids.size() - 1, size_t(u * float(ids.size())))]];
      const bool uniform = settings.far_sampling == "uniform";
      const Vec3f local = uniform ? sample_uniform_hemisphere(sampler.get_2d()) : sample_cosine_hemisphere(sampler.get_2d());
      const Vec3f w = normalize(Frame(sp.n).to_world(local));
      Rgb L(0.0f);
      if (dot(w, sp.ng) > 0) {
        Ray ray = spawn_ray(sp.p, sp.ng, w);
        ray.tnear = tnear;
        SurfaceHit hit;
        if (scene.intersect(ray, &hit, counters)) {
          if (may_abort && hit.t < c.radius) {
            aborted_here = true;
            break;
          }
          L = source.outgoing(hit, -w, scene, sampler, counters, /*include_emission=*/false);
        } else {
          L = escaped_gather_radiance(scene, w, settings.environment);
        }
      }
      if (settings.fit == "least_squares") {
        least_squares.add(w, L);
        least_squares.add(-w, Rgb(0.0f));  // keeps the lower hemisphere dark (Pixie)
      } else if (local.z > 0) {
        // Monte Carlo projection: c_k = E[L Y_k / pdf], pdf = 1 / (2 pi) or cos / pi.
        const ShBasis y = sh_basis(w);
        const float scale = (uniform ? 2 * kPi : kPi / local.z) / float(n);
        for (int k = 0; k < kShCoefficients; ++k) projection.c[k] += L * (y[k] * scale);
      }
    }
    rays += counters.closest;
    if (aborted_here) return false;
    record->position = c.centroid;
    record->normal = c.normal;
    record->cluster_radius = c.radius;
    // A single-point cluster has r = 0; give it a small but useful reach.
    record->radius = settings.record_radius_scale * std::max(c.radius, 0.05f * alpha);
    record->radiance = settings.fit == "least_squares" ? least_squares.solve() : projection;
    record->first_point = first;
    record->point_count = uint32_t(ids.size());
    return true;
  }

  void build(std::vector<uint32_t> ids) {
    if (ids.empty() || (cancel && cancel->load(std::memory_order_relaxed))) return;
    const Cluster c = describe(points, ids);
    if (ids.size() >= 2 && should_split(c)) {
      split(std::move(ids), c);
      return;
    }
    FarFieldRecord record;
    if (fit(ids, c, &record)) {
      std::lock_guard<std::mutex> lock(mutex);
      records.push_back(record);
      return;
    }
    ++aborted;
    split(std::move(ids), c);
  }

  void split(std::vector<uint32_t> ids, const Cluster& c) {
    std::vector<uint32_t> left, right;
    two_means(points, ids, alpha, c, &left, &right);
    std::vector<uint32_t>().swap(ids);
    if (left.size() + right.size() > 4096) {
      tbb::parallel_invoke([&] { build(std::move(left)); }, [&] { build(std::move(right)); });
    } else {
      build(std::move(left));
      build(std::move(right));
    }
  }
};

}  // namespace

std::vector<FarFieldRecord> build_far_field(const Scene& scene, const SecondaryRadiance& source,
                                            const std::vector<ShadingPoint>& points,
                                            const RadianceCacheSettings& settings, float alpha,
                                            uint64_t seed, const std::atomic<bool>* cancel,
                                            FarFieldStats* stats) {
  Builder builder{scene, source, points, settings, alpha, seed, cancel,
                  std::cos(settings.max_normal_spread_degrees * kPi / 180.0f), {}, {}, {}, {}};
  std::vector<uint32_t> all(points.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  builder.build(std::move(all));
  std::sort(builder.records.begin(), builder.records.end(),
            [](const FarFieldRecord& a, const FarFieldRecord& b) { return a.first_point < b.first_point; });
  if (stats) {
    stats->rays = builder.rays.load();
    stats->aborted_clusters = builder.aborted.load();
  }
  return std::move(builder.records);
}

// ---- FarFieldIndex --------------------------------------------------------------------------

namespace {
constexpr size_t kMaxCellsPerRecord = 4096;

float gaussian_weight(const FarFieldRecord& r, Vec3f x, Vec3f n) {
  const float d2 = length_squared(x - r.position);
  if (d2 >= r.radius * r.radius) return 0.0f;
  const float s = r.radius * std::max(dot(n, r.normal), 0.01f);
  return std::exp(-3.0f * d2 / (s * s));
}
}  // namespace

uint64_t FarFieldIndex::key(int64_t x, int64_t y, int64_t z) const {
  return hash_combine(x, y, z);
}

FarFieldIndex::FarFieldIndex(const std::vector<FarFieldRecord>& records) : records_(records) {
  if (records.empty()) return;
  std::vector<float> radii;
  for (const auto& r : records) radii.push_back(r.radius);
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  cell_ = std::max(1e-6f, radii[radii.size() / 2]);
  for (uint32_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const Vec3f lo = (r.position - Vec3f(r.radius)) / cell_, hi = (r.position + Vec3f(r.radius)) / cell_;
    const int64_t x0 = int64_t(std::floor(lo.x)), y0 = int64_t(std::floor(lo.y)), z0 = int64_t(std::floor(lo.z));
    const int64_t x1 = int64_t(std::floor(hi.x)), y1 = int64_t(std::floor(hi.y)), z1 = int64_t(std::floor(hi.z));
    const double cells = double(x1 - x0 + 1) * double(y1 - y0 + 1) * double(z1 - z0 + 1);
    if (cells > double(kMaxCellsPerRecord)) {
      large_.push_back(i);
      continue;
    }
    for (int64_t x = x0; x <= x1; ++x)
      for (int64_t y = y0; y <= y1; ++y)
        for (int64_t z = z0; z <= z1; ++z) grid_[key(x, y, z)].push_back(i);
  }
}

template <typename Visit>
bool FarFieldIndex::for_each_covering(Vec3f x, Vec3f n, Visit&& visit) const {
  bool any = false;
  auto consider = [&](uint32_t i) {
    const float w = gaussian_weight(records_[i], x, n);
    if (w > 0) {
      visit(records_[i], w);
      any = true;
    }
  };
  const Vec3f c = x / cell_;
  auto it = grid_.find(key(int64_t(std::floor(c.x)), int64_t(std::floor(c.y)), int64_t(std::floor(c.z))));
  if (it != grid_.end())
    for (uint32_t i : it->second) consider(i);
  for (uint32_t i : large_) consider(i);
  return any;
}

size_t FarFieldIndex::nearest(Vec3f x) const {
  size_t best = 0;
  float best_d = INFINITY;
  // Rare (points that no influence sphere covers): a linear scan keeps the index simple.
  for (size_t i = 0; i < records_.size(); ++i) {
    const float d = length_squared(records_[i].position - x) / (records_[i].radius * records_[i].radius);
    if (d < best_d) { best_d = d; best = i; }
  }
  return best;
}

Rgb FarFieldIndex::irradiance(Vec3f x, Vec3f n, bool* fallback) const {
  *fallback = false;
  if (records_.empty()) return Rgb(0.0f);
  Rgb sum(0.0f);
  float wsum = 0;
  const bool any = for_each_covering(x, n, [&](const FarFieldRecord& r, float w) {
    sum += r.radiance.irradiance(n) * w;
    wsum += w;
  });
  if (!any) {
    *fallback = true;
    return max(Rgb(0.0f), records_[nearest(x)].radiance.irradiance(n));
  }
  return max(Rgb(0.0f), sum / wsum);
}

ShRgb FarFieldIndex::radiance(Vec3f x, Vec3f n, bool* fallback) const {
  *fallback = false;
  ShRgb out;
  if (records_.empty()) return out;
  float wsum = 0;
  const bool any = for_each_covering(x, n, [&](const FarFieldRecord& r, float w) {
    for (int k = 0; k < kShCoefficients; ++k) out.c[k] += r.radiance.c[k] * w;
    wsum += w;
  });
  if (!any) {
    *fallback = true;
    return records_[nearest(x)].radiance;
  }
  for (int k = 0; k < kShCoefficients; ++k) out.c[k] /= wsum;
  return out;
}

}  // namespace nearfar
