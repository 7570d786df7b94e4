#include "nearfar/integrators/radiance_cache/far_field.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <optional>

#include "nearfar/accel/ray.h"
#include "nearfar/gi/secondary_radiance.h"
#include "nearfar/integrators/radiance_cache/ray_density.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/rng.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

// One far-field ray of a record, traced and not yet shaded (Builder::trace_batch).
struct RecordRay {
  explicit RecordRay(Sampler s) : sampler(s) {}
  Sampler sampler;  // the ray's stream, after its origin and direction; shading reads on
  const ShadingPoint* origin = nullptr;
  Vec3f local, w;      // the direction in the origin's frame and in the world
  bool above = false;  // w leaves above the origin's geometric surface (else no ray)
  bool hit = false;
  RayHit h;
};
// Rays traced before any is shaded: enough to overlap their shading's cache misses; a ray past
// an aborting one in its batch is traced for nothing.
constexpr int kRayBatch = 16;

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
  // Set by cluster_shading_points: collect the clusters that would get a record instead of
  // fitting them (what a distributed render spreads over its workers, phases.h).
  std::vector<std::vector<uint32_t>>* leaves = nullptr;

  // Rays j0 .. j0 + m - 1 of the record whose cluster's lowest point id is `first`: drawn and
  // traced, then the memory their hits' shading will read is requested for all of them at once
  // (Scene::prefetch_hit, SecondaryRadiance::prefetch), so that the misses of a batch overlap
  // instead of following one another (on the default scene the atlas look-up's read of its texel
  // was 9.4% of the CPU time; now the look-up and the request take 2.2%). The caller shades
  // them in order, as one ray at a time did: the same sums in the same order, the same image.
  void trace_batch(const std::vector<uint32_t>& ids, uint32_t first, uint32_t j0, int m, float tnear,
                   float fill_limit, RayCounters& counters, std::optional<RecordRay>* out) const {
    const bool uniform = settings.far_sampling == FarSampling::kUniform;
    for (int k = 0; k < m; ++k) {
      RecordRay& r = out[k].emplace(Sampler(seed, first, 0x5eedu, j0 + uint32_t(k)));
      const float u = r.sampler.get_1d();
      r.origin = &points[ids[std::min(ids.size() - 1, size_t(u * float(ids.size())))]];
      r.local = uniform ? sample_uniform_hemisphere(r.sampler.get_2d()) : sample_cosine_hemisphere(r.sampler.get_2d());
      r.w = normalize(Frame(r.origin->n).to_world(r.local));
      r.above = dot(r.w, r.origin->ng) > 0;
      if (!r.above) continue;
      Ray ray = spawn_ray(r.origin->p, r.origin->ng, r.w);
      ray.tnear = tnear;
      r.hit = scene.intersect(ray, &r.h, counters);  // the distance first: filled rays need no more
    }
    for (int k = 0; k < m; ++k) {
      const RecordRay& r = *out[k];
      if (!r.hit || r.h.t < fill_limit) continue;
      scene.prefetch_hit(r.h);
      source.prefetch(r.h);
    }
  }

  // Traces the record's far-field rays and fits the SH. False when a ray hit nearer than the
  // cluster radius while the cluster is larger than alpha (the record must be split).
  bool fit(const std::vector<uint32_t>& ids, const Cluster& c, FarFieldRecord* record) {
    const uint32_t first = *std::min_element(ids.begin(), ids.end());
    const float tnear = settings.far_tnear * alpha;
    const bool may_abort = c.radius > alpha && ids.size() >= 2;
    const RecordRayDensity density(points, ids, c, settings.far_sampling == FarSampling::kCosine);
    ShLeastSquares least_squares;
    ShRgb projection;
    const bool with_map = records_keep_maps(settings);
    DirectionalMapBuilder map(with_map ? settings.far_map_resolution : 1);
    const bool with_gradient = settings.far_gradients;
    ShGradientFit gradient;
    RayCounters counters;
    const int n = settings.rays_per_record;
    // Rays that hit nearer than far_fill * alpha see what the near field will supply at the
    // record's shading points; they take the mean of the record's other rays instead of their own
    // radiance, so that the SH holds the far field alone (settings.h).
    const float fill_limit = settings.far_fill * alpha;
    std::vector<std::pair<Vec3f, float>> near_rays;  // direction, projection scale (0: none)
    Rgb far_sum(0.0f);
    int far_count = 0;
    double luminance_sum = 0, luminance_squares = 0;  // over the far rays: the record's noise
    // One ray's radiance into the SH fit; `scale` is its projection weight (0: not projected).
    auto fit_ray = [&](Vec3f w, Rgb L, float scale) {
      if (settings.fit == FarFit::kLeastSquares) {
        least_squares.add(w, L);
        least_squares.add(-w, Rgb(0.0f));  // keeps the lower hemisphere dark (Pixie)
      } else if (scale > 0) {
        const ShBasis y = sh_basis(w);
        for (int k = 0; k < kShCoefficients; ++k) projection.c[k] += L * (y[k] * scale);
      }
    };
    bool aborted_here = false;
    std::array<std::optional<RecordRay>, kRayBatch> batch;
    for (int j0 = 0; j0 < n && !aborted_here; j0 += kRayBatch) {
      const int m = std::min(kRayBatch, n - j0);
      trace_batch(ids, first, uint32_t(j0), m, tnear, fill_limit, counters, batch.data());
      for (int k = 0; k < m; ++k) {
        RecordRay& r = *batch[k];
        const Vec3f w = r.w, local = r.local;
        Rgb L(0.0f);
        bool near = false;
        if (r.above) {
          if (r.hit) {
            if (may_abort && r.h.t < c.radius) {
              aborted_here = true;
              break;
            }
            if (r.h.t < fill_limit) {
              near = true;
            } else {
              L = source.outgoing(scene.surface_hit(r.h), -w, scene, r.sampler, counters,
                                  /*include_emission=*/false);
            }
          } else {
            L = escaped_gather_radiance(scene, w, settings.environment);
          }
          if (!near) {
            far_sum += L;
            ++far_count;
            const double l = luminance(L);
            luminance_sum += l;
            luminance_squares += l * l;
            if (with_map) map.add(w, L);
          }
        }
        float scale = 0;
        if (settings.fit == FarFit::kProjection && local.z > 0) {
          // Monte Carlo projection: c_k = E[L Y_k / p(w)], p the mixture over the cluster's points
          // (ray_density.h); never below the origin's own share of it, 1/(2 pi m) or cos/(pi m).
          const bool uniform = settings.far_sampling == FarSampling::kUniform;
          const float own = (uniform ? 0.5f * kInvPi : local.z * kInvPi) / float(ids.size());
          scale = 1.0f / (std::max(density.pdf(w), own) * float(n));
        }
        if (near) {
          near_rays.emplace_back(w, scale);
          continue;
        }
        fit_ray(w, L, scale);
        if (with_gradient && local.z > 0) gradient.add(w, r.origin->p - c.centroid, L);
      }
    }
    const Rgb fill = far_count > 0 ? far_sum / float(far_count) : Rgb(0.0f);
    for (const auto& [w, scale] : near_rays) {
      fit_ray(w, fill, scale);
      if (with_map) map.add(w, fill, /*seen=*/false);
    }
    rays += counters.closest;
    if (aborted_here) return false;
    record->position = c.centroid;
    record->normal = c.normal;
    record->cluster_radius = c.radius;
    // A single-point cluster has r = 0; give it a small but useful reach.
    record->radius = settings.record_radius_scale * std::max(c.radius, 0.05f * alpha);
    if (far_count > 1 && luminance_sum > 0) {
      const double mean = luminance_sum / far_count;
      const double variance = std::max(0.0, luminance_squares / far_count - mean * mean);
      record->relative_error = float(std::sqrt(variance / far_count) / mean);
    }
    record->radiance = settings.fit == FarFit::kLeastSquares ? least_squares.solve() : projection;
    if (with_map) record->directions = map.finish(fill);
    if (records_keep_coverage(settings)) record->coverage = map.coverage();
    if (with_gradient) record->gradient = gradient.solve(record->radiance, c.radius);
    record->first_point = first;
    record->point_count = uint32_t(ids.size());
    return true;
  }

  void build(std::vector<uint32_t> ids) {
    if (ids.empty() || (cancel && cancel->load(std::memory_order_relaxed))) return;
    const Cluster c = describe_cluster(points, ids);
    if (ids.size() >= 2 && should_split(c, settings.record_max_radius * alpha, cos_spread, settings.split_rule)) {
      split(std::move(ids), c);
      return;
    }
    if (leaves) {
      std::lock_guard<std::mutex> lock(mutex);
      leaves->push_back(std::move(ids));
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

std::vector<std::vector<uint32_t>> cluster_shading_points(const Scene& scene, const SecondaryRadiance& source,
                                                          const std::vector<ShadingPoint>& points,
                                                          const RadianceCacheSettings& settings, float alpha) {
  std::vector<std::vector<uint32_t>> leaves;
  Builder builder{scene, source, points, settings, alpha, 0, nullptr,
                  std::cos(settings.max_normal_spread_degrees * kPi / 180.0f), {}, {}, {}, {}, &leaves};
  std::vector<uint32_t> all(points.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  builder.build(std::move(all));
  // Clusters are disjoint: their smallest ids order them whatever thread found them first.
  std::vector<std::pair<uint32_t, size_t>> order(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) order[i] = {*std::min_element(leaves[i].begin(), leaves[i].end()), i};
  std::sort(order.begin(), order.end());
  std::vector<std::vector<uint32_t>> sorted(leaves.size());
  for (size_t i = 0; i < order.size(); ++i) sorted[i] = std::move(leaves[order[i].second]);
  return sorted;
}

std::vector<FarFieldRecord> build_far_field_records(const Scene& scene, const SecondaryRadiance& source,
                                                    const std::vector<ShadingPoint>& points,
                                                    const std::vector<std::vector<uint32_t>>& clusters,
                                                    const RadianceCacheSettings& settings, float alpha,
                                                    uint64_t seed, const std::atomic<bool>* cancel,
                                                    FarFieldStats* stats) {
  Builder builder{scene, source, points, settings, alpha, seed, cancel,
                  std::cos(settings.max_normal_spread_degrees * kPi / 180.0f), {}, {}, {}, {}};
  tbb::parallel_for(size_t(0), clusters.size(), [&](size_t i) { builder.build(clusters[i]); });
  std::sort(builder.records.begin(), builder.records.end(),
            [](const FarFieldRecord& a, const FarFieldRecord& b) { return a.first_point < b.first_point; });
  if (stats) {
    stats->rays = builder.rays.load();
    stats->aborted_clusters = builder.aborted.load();
  }
  return std::move(builder.records);
}

}  // namespace nearfar
