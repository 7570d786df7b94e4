#include "nearfar/gi/photon_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>


#include <atomic>
#include <cmath>

#include "nearfar/accel/ray.h"
#include "nearfar/gi/kd_point_cloud.h"
#include "nearfar/gi/surface_area_samples.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/sampler.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"
#include "nearfar/util/timing.h"

namespace nearfar {
namespace {

// Stores `points` in `tree`'s leaf order and points the tree at them one to one, so that a
// leaf's points are neighbours in memory and a search reads a few cache lines per leaf instead
// of one scattered point per visit. The tree's nodes, bounds and splits, and so every search's
// visits, distances and answers in order, are unchanged; only the indices it returns now count
// leaf slots. Returns the permutation: slot t holds what was points[result[t]]. (The tree's
// PointCloud refers to `points` itself, which keeps its address.)
template <typename T>
std::vector<uint32_t> store_in_leaf_order(KdTree<T>& tree, std::vector<T>& points) {
  std::vector<uint32_t> order = std::move(tree.vAcc);
  std::vector<T> in_leaf_order(points.size());
  for (size_t t = 0; t < order.size(); ++t) in_leaf_order[t] = points[order[t]];
  points = std::move(in_leaf_order);
  tree.vAcc.resize(order.size());
  for (size_t t = 0; t < order.size(); ++t) tree.vAcc[t] = uint32_t(t);
  return order;
}

// Photon paths use Sobol sample indices of their own "pixel", far from any image pixel.
constexpr uint32_t kPhotonStream = 0xF07F07u;
constexpr int64_t kChunk = 1024;      // photon paths per parallel task
constexpr int64_t kMaxBatch = 256 * kChunk;  // photon paths per emission round, at most
// The soft edge of the area an estimate divides by (SurfaceAreaSamples::compatible_area).
constexpr float kAreaEdge = 0.2f;
// Below 1 - kAreaRamp x the count's noise, an estimate's covered share is taken as it is.
constexpr float kAreaRamp = 4.0f;
// Area points, at most, per stored photon (the density is lowered to fit; 8 x 200,000 points
// take 38 MB and their tree).
constexpr size_t kMaxAreaPointsPerPhoton = 8;

}  // namespace

struct PhotonMap::Trees {
  PointCloud<Photon> photon_cloud;
  PointCloud<Estimate> estimate_cloud;
  KdTree<Photon> photons;
  KdTree<Estimate> estimates;
  Trees(const std::vector<Photon>& p, const std::vector<Estimate>& e)
      : photon_cloud{p}, estimate_cloud{e},
        photons(3, photon_cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)),
        estimates(3, estimate_cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16,
                  nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)) {}
};

PhotonMapSettings read_photon_map_settings(Params& p, const std::string& prefix, bool store_direct_default) {
  PhotonMapSettings s;
  s.photons = p.get_int(prefix + "photons", int(s.photons), 1, 1 << 30);
  s.k = p.get_int(prefix + "photon_k", s.k, 1, 4096);
  s.precompute_fraction = p.get_float(prefix + "photon_precompute_fraction", s.precompute_fraction, 1e-4f, 1.0f);
  s.max_bounces = p.get_int(prefix + "photon_max_bounces", s.max_bounces, 1, 100000);
  s.surface_area = p.get_choice(prefix + "photon_area", s.surface_area ? "surface" : "disc", {"surface", "disc"}) == "surface";
  s.area_points = p.get_float(prefix + "photon_area_points", s.area_points, 1.0f, 65536.0f);
  s.last_weight = p.get_float(prefix + "photon_last_weight", s.last_weight, 0.0f, 1.0f);
  s.store_direct = store_direct_default;
  return s;
}

Json photon_map_settings_json(const PhotonMapSettings& s) {
  return Json{{"photons", s.photons}, {"photon_k", s.k}, {"photon_precompute_fraction", s.precompute_fraction},
              {"photon_max_bounces", s.max_bounces}, {"photon_area", s.surface_area ? "surface" : "disc"},
              {"photon_area_points", s.area_points}, {"photon_last_weight", s.last_weight}};
}

PhotonMap::PhotonMap(const Scene& scene, const PhotonMapSettings& settings, const std::atomic<bool>* cancel)
    : settings_(settings) {
  auto start = std::chrono::steady_clock::now();
  const int64_t target = settings.photons;
  // Scenes that store few photons per path (an open plane stores none after the first bounce) stop
  // at 20 paths per requested photon.
  const int64_t max_emitted = std::max<int64_t>(kChunk, 20 * target);
  const float tnear_scale = 2e-5f * (1.0f + max_component(max(-scene.bounds().lower, scene.bounds().upper)));
  int64_t emitted = 0;
  // Each batch is traced in parallel chunks and appended in chunk order: the photon list, and
  // when emission stops, depend only on the seed.
  while (int64_t(photons_.size()) < target && emitted < max_emitted) {
    if (cancel && cancel->load(std::memory_order_relaxed)) return;
    // The next batch: as many paths as the store rate so far says are still needed (the first
    // round assumes one stored photon per path), in whole chunks.
    const int64_t missing = target - int64_t(photons_.size());
    const int64_t wanted = photons_.empty() ? (emitted == 0 ? missing : 4 * emitted)
                                            : int64_t(double(missing) * double(emitted) / double(photons_.size())) + 1;
    const int64_t batch = std::clamp<int64_t>((wanted + kChunk - 1) / kChunk * kChunk, kChunk, kMaxBatch);
    const int64_t chunks = batch / kChunk;
    std::vector<std::vector<Photon>> per_chunk(static_cast<size_t>(chunks));
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, chunks, 1), [&](const tbb::blocked_range<int64_t>& r) {
      for (int64_t c = r.begin(); c != r.end(); ++c) {
        RayCounters rays;
        auto& out = per_chunk[size_t(c)];
        for (int64_t i = emitted + c * kChunk; i < emitted + (c + 1) * kChunk; ++i) {
          Sampler sampler(settings.seed, kPhotonStream, 0, uint32_t(i));
          float pmf = 0;
          const int li = scene.sample_light(sampler.get_1d(), &pmf);
          const Vec2f u_position = sampler.get_2d(), u_direction = sampler.get_2d();
          if (li < 0 || pmf <= 0) continue;
          EmissionSample es;
          if (!scene.lights()[li]->sample_emission(u_position, u_direction, scene.bounds(), &es)) continue;
          // Unnormalised: divided by the number of emitted paths once emission stops.
          Rgb power = es.power / pmf;
          Ray ray{es.origin, es.direction, tnear_scale};
          for (int bounce = 0; bounce < settings.max_bounces; ++bounce) {
            SurfaceHit hit;
            if (!scene.intersect(ray, &hit, rays)) break;
            const Vec3f wo = -ray.direction;
            const auto [n, ng] = hit.facing(wo);
            if (bounce > 0 || settings.store_direct) out.push_back({hit.p, ng, power});
            const Rgb albedo = scene.material(hit.material).albedo_at(hit.uv);
            const float q = std::min(1.0f, max_component(albedo));
            if (!(q > 0) || sampler.get_1d() >= q) break;
            power = power * albedo / q;
            const Vec3f local = sample_cosine_hemisphere(sampler.get_2d());
            const Vec3f wi = normalize(Frame(n).to_world(local));
            if (dot(wi, ng) <= 0) break;
            ray = spawn_ray(hit.p, ng, wi);
          }
        }
      }
    });
    for (auto& c : per_chunk) photons_.insert(photons_.end(), c.begin(), c.end());
    emitted += batch;
  }
  const float inv_emitted = 1.0f / float(emitted);
  for (Photon& ph : photons_) ph.power *= inv_emitted;
  emitted_ = emitted;
  trace_seconds_ = seconds_since(start);

  if (photons_.empty()) return;  // no light reached a surface: every look-up returns 0
  start = std::chrono::steady_clock::now();
  trees_ = std::make_unique<Trees>(photons_, estimates_);
  // `trace_index` keeps each slot's index in trace order, which numbers the estimates as before.
  const std::vector<uint32_t> trace_index = store_in_leaf_order(trees_->photons, photons_);
  build_seconds_ = seconds_since(start);

  if (settings.surface_area) {
    // The points' density: `area_points` in a disc of the median radius of k photons, from a
    // pilot of evenly strided estimates (disc areas; the points only need a scale).
    start = std::chrono::steady_clock::now();
    const size_t pilot = std::min<size_t>(photons_.size(), 1024), step = photons_.size() / pilot;
    std::vector<float> r2(pilot);
    tbb::parallel_for(size_t(0), pilot, [&](size_t i) {
      const size_t k = std::min<size_t>(size_t(settings.k), photons_.size());
      std::vector<uint32_t> id(k);
      std::vector<float> d2(k);
      const size_t found = trees_->photons.knnSearch(&photons_[i * step].position.x, k, id.data(), d2.data());
      r2[i] = found ? d2[found - 1] : 0;
    });
    std::nth_element(r2.begin(), r2.begin() + pilot / 2, r2.end());
    if (r2[pilot / 2] > 0) {
      const float density = settings.area_points / (kPi * r2[pilot / 2]);
      area_ = std::make_unique<SurfaceAreaSamples>(scene, density, kMaxAreaPointsPerPhoton * photons_.size() + 1024);
    }
    area_seconds_ = seconds_since(start);
  }

  // Precompute irradiance at every m-th photon (Christensen 1999), in parallel.
  start = std::chrono::steady_clock::now();
  {
    const size_t stride = std::max<size_t>(1, size_t(std::lround(1.0 / settings.precompute_fraction)));
    estimates_.resize((photons_.size() + stride - 1) / stride);
    // Visited in the tree's leaf order, so that neighbouring searches reuse the cache; each
    // estimate is a pure function of its photon and keeps its number in trace order, so the
    // order changes nothing else.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, trace_index.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      if (cancel && cancel->load(std::memory_order_relaxed)) return;
      // Neighbours in leaf order see about the same photon density: the last radius, 1.25x,
      // bounds the next search (estimate_within: the same answer, found with fewer visits).
      float last_radius = 0;
      for (size_t t = r.begin(); t != r.end(); ++t) {
        const size_t i = trace_index[t];
        if (i % stride != 0) continue;
        const Photon& ph = photons_[t];
        const float bound = 1.25f * last_radius;
        const PhotonEstimate est = estimate_within(ph.position, ph.normal, bound * bound, settings.area_points);
        last_radius = est.radius;
        estimates_[i / stride] = {ph.position, ph.normal, est.irradiance, est.radius};
      }
    });
    // Look-ups accept an estimate within a few typical gather radii; farther ones fall back to
    // the photons themselves (sparse regions).
    std::vector<float> sorted(estimates_.size());
    for (size_t e = 0; e < estimates_.size(); ++e) sorted[e] = estimates_[e].radius;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    max_estimate_distance_ = 2.0f * sorted[sorted.size() / 2];
    trees_->estimates.buildIndex();
    store_in_leaf_order(trees_->estimates, estimates_);  // texel fills search it
  }
  precompute_seconds_ = seconds_since(start);
}

PhotonMap::~PhotonMap() = default;

namespace {

// Whether q lies near the tangent plane at (p, n): within asin(max_sin) of it as seen from p.
bool near_tangent_plane(Vec3f q, Vec3f p, Vec3f n, float max_sin) {
  const Vec3f d = q - p;
  const float offset = dot(d, n);
  return offset * offset <= max_sin * max_sin * length_squared(d);
}

}  // namespace

float covered_share_factor(float share, float open_disc_points) {
  // The points' count has a relative noise of up to 1/sqrt(m) (m the points an open disc holds;
  // less on coherent meshes), and min(c, 1) as it is would turn every open disc's noise into a
  // bright bias (the default scene's FLIP 0.0403 -> 0.0418). So 1 from 1 - sd up, c below
  // 1 - 4 sd, linear in between; and never above 1, where the ball holds stacked surfaces (a
  // slab's top and the inside of its bottom) or bumps. A count cannot resolve less than one
  // point's worth of the disc: below it (a point or two at the ball's soft edge, on a sliver the
  // points all but missed) the share is floored there, or the estimate turns into an outlier
  // (Sponza: c = 0.0002 at 19 points a disc, 141x its neighbours' irradiance, a ten-pixel blob
  // through the near field).
  const float points = std::max(1.0f, open_disc_points);
  const float c = std::max(share, 1.0f / points);
  const float sd = 1.0f / std::sqrt(points);
  const float lo = 1 - kAreaRamp * sd, hi = 1 - sd;
  return c >= hi ? 1.0f : c <= lo ? c : lo + (c - lo) * (1 - lo) / (hi - lo);
}

PhotonEstimate PhotonMap::estimate_from_photons(Vec3f p, Vec3f n) const { return estimate_from_photons(p, n, 0); }

PhotonEstimate PhotonMap::estimate_from_photons(Vec3f p, Vec3f n, float bound2) const {
  // At hits with no compatible estimate near (2% of the Breakfast Room's far-field rays, in
  // sparse regions, where the radius is large): a coarser level of area points, 1/8 of the
  // precompute's, whose larger noise the ramp below discounts. With the precompute's level these
  // searches took 12% of that render.
  return estimate_within(p, n, bound2, settings_.area_points / 8);
}

float PhotonMap::photon_bound2(uint32_t e, float d2) const {
  // Estimate e's k photons lie within its radius of its position, so within sqrt(d2) + radius of
  // p: the k-th nearest photon of p is no farther (a little more for the searches' rounding).
  const float bound = std::sqrt(d2) + estimates_[e].radius;
  return 1.0001f * bound * bound;
}

PhotonEstimate PhotonMap::precompute_estimate_at(Vec3f p, Vec3f n) const {
  return estimate_within(p, n, 0, settings_.area_points);
}

// A k-NN search that starts with `bound2` as its worst distance prunes from its first leaf on;
// when it still finds k photons (all nearer than the bound), they are exactly the unbounded
// search's answer in the same order: the nodes it skips hold only photons farther than its worst
// distance at the time, which is never below the final k-th distance, and it visits the others
// in the same order. Otherwise it searches again without the bound.
PhotonEstimate PhotonMap::estimate_within(Vec3f p, Vec3f n, float bound2, float area_points) const {
  if (photons_.empty()) return {};
  const size_t k = size_t(settings_.k);
  uint32_t idx_small[256];
  float d2_small[256];
  std::vector<uint32_t> idx_big;
  std::vector<float> d2_big;
  uint32_t* idx = idx_small;
  float* d2 = d2_small;
  if (k > 256) {
    idx_big.resize(k);
    d2_big.resize(k);
    idx = idx_big.data();
    d2 = d2_big.data();
  }
  size_t found = 0;
  if (bound2 > 0) {
    nanoflann::KNNResultSet<float, uint32_t> result(k);
    result.init(idx, d2);
    d2[k - 1] = bound2;  // KNNResultSet's worstDist() until it holds k photons
    trees_->photons.findNeighbors(result, &p.x, nanoflann::SearchParams());
    found = result.size();
  }
  if (found < k) found = trees_->photons.knnSearch(&p.x, k, idx, d2);
  if (found == 0) return {};
  const float r2 = d2[found - 1];
  if (!(r2 > 0)) return {};
  Rgb sum(0.0f);
  for (size_t i = 0; i < found; ++i) {
    const Photon& ph = photons_[idx[i]];
    // Only photons that arrived on this side of a surface facing the same way. (A tangent-plane
    // test here as well darkened bumpy surfaces: the displaced floor's FLIP rose 0.069 -> 0.087.)
    if (!(dot(ph.normal, n) > 0.5f)) continue;
    sum += (i + 1 == found && found == k ? settings_.last_weight : 1.0f) * ph.power;
  }
  float area = kPi * r2;
  if (area_) {
    const CoveredArea covered = area_->compatible_area(p, n, r2, kAreaEdge, area_points);
    if (covered.area > 0) area *= covered_share_factor(covered.area / area, covered.open_disc_points);
  }
  return {sum / area, std::sqrt(r2)};
}

PhotonEstimate PhotonMap::lookup(Vec3f p, Vec3f n) const {
  if (estimates_.empty()) return estimate_from_photons(p, n);
  const float max_d2 = max_estimate_distance_ * max_estimate_distance_;
  // The nearest estimate alone first: it is the answer at most points, and a 1-nearest search
  // prunes more of the tree than an 8-nearest one (docs/integrators.md, "Gather hits", has the
  // instruction counts). The 8-candidate search below returns the same estimate when the
  // nearest is compatible (up to exactly equal distances, which both searches order by tree
  // traversal), so the answer does not change (images bit-identical on the default scene).
  {
    uint32_t i0;
    float d0;
    if (trees_->estimates.knnSearch(&p.x, 1, &i0, &d0) == 1) {
      if (d0 > max_d2) return estimate_from_photons(p, n, photon_bound2(i0, d0));
      const Estimate& e = estimates_[i0];
      if (dot(e.normal, n) > 0.9f && near_tangent_plane(e.position, p, n, 0.1f)) return {e.irradiance, e.radius};
    }
  }
  constexpr size_t kCandidates = 8;
  uint32_t idx[kCandidates];
  float d2[kCandidates];
  const size_t found = trees_->estimates.knnSearch(&p.x, kCandidates, idx, d2);
  float bound2 = 0;  // the photons' search bound (photon_bound2) from the candidates seen
  for (size_t i = 0; i < found; ++i) {
    const float b2 = photon_bound2(idx[i], d2[i]);
    bound2 = bound2 > 0 ? std::min(bound2, b2) : b2;
    if (d2[i] > max_d2) break;
    const Estimate& e = estimates_[idx[i]];
    // A compatible estimate faces the same way and lies in the tangent plane (within 6 degrees):
    // estimates are accepted out to max_estimate_distance_, far beyond small objects, and one on
    // a plate 1 cm above a table top, 7.5 cm away, gave the table 100x its irradiance (Breakfast
    // Room: relMSE 0.056 -> 0.045 for every final gather).
    if (dot(e.normal, n) > 0.9f && near_tangent_plane(e.position, p, n, 0.1f)) return {e.irradiance, e.radius};
  }
  return estimate_from_photons(p, n, bound2);
}

size_t PhotonMap::memory_bytes() const {
  return photons_.capacity() * sizeof(Photon) + estimates_.capacity() * sizeof(Estimate) +
         (photons_.size() + estimates_.size()) * 2 * sizeof(uint32_t) +  // trees: index + nodes, approx.
         (area_ ? area_->memory_bytes() : 0);
}

void PhotonMap::report(Stats& stats, const std::string& prefix) const {
  stats.add(prefix + "photons_emitted", double(emitted_));
  stats.add(prefix + "photons_stored", double(photons_.size()));
  stats.add(prefix + "irradiance_estimates", double(estimates_.size()));
  stats.add(prefix + "memory_bytes", double(memory_bytes()));
  stats.add_time(prefix + "trace", trace_seconds_);
  stats.add_time(prefix + "kd_tree", build_seconds_);
  stats.add_time(prefix + "precompute", precompute_seconds_);
  if (area_) {
    stats.add(prefix + "area_points", double(area_->point_count()));
    stats.add(prefix + "area_points_per_unit_area", double(area_->density()));
    stats.add_time(prefix + "area_points_build", area_seconds_);
  }
}

}  // namespace nearfar
