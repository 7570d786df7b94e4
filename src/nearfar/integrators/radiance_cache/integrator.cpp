#include "nearfar/integrators/radiance_cache/integrator.h"

#include <cmath>

#include "nearfar/integrators/gather.h"
#include "nearfar/integrators/radiance_cache/combine.h"
#include "nearfar/integrators/radiance_cache/debug_views.h"
#include "nearfar/integrators/radiance_cache/pixel_reuse.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/error.h"
#include "nearfar/util/stats.h"

namespace nearfar {
namespace {

void atomic_max(std::atomic<uint64_t>& a, uint64_t v) {
  uint64_t cur = a.load(std::memory_order_relaxed);
  while (v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

uint64_t micro(float value) { return uint64_t(std::llround(double(value) * 1e6)); }

}  // namespace

RadianceCacheIntegrator::RadianceCacheIntegrator(RadianceCacheSettings settings)
    : settings_(std::move(settings)), source_(make_secondary(settings_.secondary)) {
  if (settings_.far_irradiance == FarIrradiance::kMap)
    map_irradiance_ = std::make_unique<MapIrradiance>(settings_.far_map_resolution);
}

RadianceCacheIntegrator::~RadianceCacheIntegrator() = default;

Json RadianceCacheIntegrator::settings() const {
  Json j = radiance_cache_settings_json(settings_);
  if (alpha_ > 0) j["alpha_resolved"] = alpha_;
  if (settings_.light_samples == 0) j["light_samples_resolved"] = light_samples_;
  return j;
}

void RadianceCacheIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  prepare_gi_solution(scene, context);
  if (context.cancelled()) return;
  std::vector<ShadingPoint> points;
  double pixel_footprint = pixel_footprint_;
  {
    ScopedTimer timer(context.stats, "radiance_cache.collect");
    points = collect_shading_points(scene, context.image, &pixel_footprint);
  }
  {
    ScopedTimer timer(context.stats, "radiance_cache.far_field");
    FarFieldStats far_stats;
    std::vector<FarFieldRecord> records = build_far_field(scene, *source_, points, settings_, alpha_,
                                                          context.image.seed(), context.cancel, &far_stats);
    set_far_field(std::move(records), far_stats, points.size(), pixel_footprint, scene.camera().pixel_angle());
  }
  if (context.cancelled()) return;
  prepare_near_field(scene, context);
}

void RadianceCacheIntegrator::prepare_gi_solution(const Scene& scene, PrepareContext& context) {
  alpha_ = resolve_alpha(scene, settings_.alpha, settings_.alpha_fraction);
  // Every way of preparing (prepare(), the distributed phases) begins here.
  pixel_extent_ = 2.0f * context.image.filter().radius();
  light_samples_ = resolve_light_samples(settings_.light_samples, context.spp);
  ScopedTimer timer(context.stats, "gi_solution");
  source_->prepare(scene, context);
}

void RadianceCacheIntegrator::set_far_field(std::vector<FarFieldRecord> records, const FarFieldStats& far_stats,
                                            size_t shading_points, double pixel_footprint, float pixel_angle) {
  index_.reset();  // it refers to records_
  // The look-up reads every record's map as far_map_resolution^2 cells (records built elsewhere
  // come from the same settings; a mismatch is a bug, never a silent wrong image).
  const size_t cells = records_keep_maps(settings_) ? size_t(settings_.far_map_resolution) * settings_.far_map_resolution : 0;
  for (const FarFieldRecord& r : records)
    if (r.directions.size() != cells)
      throw Error(concat("radiance_cache: a far-field record holds ", r.directions.size(), " map cells, expected ",
                         cells, " (far_map_resolution ", settings_.far_map_resolution, ")"));
  const size_t coverage_cells = records_keep_coverage(settings_) ? cells : 0;
  for (const FarFieldRecord& r : records)
    if (r.coverage.size() != coverage_cells)
      throw Error(concat("radiance_cache: a far-field record holds ", r.coverage.size(), " coverage cells, expected ",
                         coverage_cells, " (records carry coverage with far_map_blend = cells and a map)"));
  records_ = std::move(records);
  index_ = std::make_unique<FarFieldIndex>(records_, settings_.far_interpolation, settings_.far_cell_prior,
                                          settings_.record_normal_power, settings_.far_range_sigma);
  far_stats_ = far_stats;
  shading_points_ = shading_points;
  pixel_footprint_ = pixel_footprint;
  pixel_angle_ = pixel_angle;
}

void RadianceCacheIntegrator::prepare_near_field(const Scene& scene, PrepareContext& context) {
  ScopedTimer timer(context.stats, "radiance_cache.near_mesh");
  near_ = std::make_unique<NearField>(scene, alpha_, source_.get(), PieceRadiance::kGiSolution,
                                      settings_.near_samples, context.image.seed(), settings_.near_field);
}

Rgb RadianceCacheIntegrator::indirect_irradiance(const SurfaceHit& hit, Vec3f n, RayCounters& rays) const {
  ++lookups_;
  bool fallback = false;
  thread_local std::vector<Rgb> directions;
  const bool with_map = records_keep_maps(settings_);
  const ShRgb far = index_->radiance(hit.p, n, &fallback, with_map ? &directions : nullptr);
  if (fallback) ++fallbacks_;
  // The interpolated map against the exact clamped cosine, or the SH's order-2 convolution
  // (far_irradiance.h).
  const bool map_irradiance = map_irradiance_ && !directions.empty();
  // The geometric normal on n's side (Scene keeps the shading normal on the winding's side).
  const Vec3f ng = dot(hit.ng, n) >= 0.0f ? hit.ng : -hit.ng;
  const bool directional = settings_.combine == NearCombine::kDirectional;
  FarRadiance far_radiance{&far};
  if (settings_.far_directions == FarDirections::kMap && !directions.empty()) {
    far_radiance.map = directions.data();
    far_radiance.resolution = settings_.far_map_resolution;
  }
  // With the cell budget, the far irradiance's cell weights are what the near pieces may hide of
  // each cell (near_cell_budget.h).
  const bool budget = directional && settings_.near_cell_budget && map_irradiance && far_radiance.map;
  thread_local std::vector<float> cell_budget;
  if (budget) {
    cell_budget.resize(directions.size());
    far_radiance.budget = cell_budget.data();
  }
  const Rgb e_far = max(Rgb(0.0f), map_irradiance ? map_irradiance_->irradiance(directions.data(), n, ng,
                                                                                 budget ? cell_budget.data() : nullptr)
                                                  : far.irradiance(n));
  const NearFieldContribution near = near_->evaluate(hit.p, n, directional ? &far_radiance : nullptr, rays);
  near_triangles_ += uint64_t(near.triangles);
  atomic_max(near_max_, uint64_t(near.triangles));
  near_contributing_ += uint64_t(near.contributing);
  near_nodes_ += uint64_t(near.nodes);
  atomic_max(near_contributing_max_, uint64_t(near.contributing));
  near_sum_f_micro_ += micro(near.sum_f);
  near_unoccluded_f_micro_ += micro(near.unoccluded_f);
  if (settings_.view != RadianceCacheView::kFull) return view_irradiance(settings_.view, e_far, near);
  return combine_far_and_near(settings_.combine, e_far, near);
}

Rgb RadianceCacheIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                      FirstHit* first_hit) const {
  // The samples of one pixel run in order on one thread (render_loop.h), so a memo filled by the
  // pixel's sample 0 makes the image independent of scheduling. Sample 0 always clears it first
  // (a memo left by another render or pixel is never read).
  struct PixelMemo {
    uint64_t key = 0;
    bool valid = false;
    PixelSample first;
    Rgb e;
  };
  thread_local PixelMemo memo;
  if (sampler.sample_index() == 0) memo.valid = false;
  ShadingContext shading;
  Rgb background;
  if (!shade_first_hit(ray, scene, rays, &shading, &background, first_hit)) return background;
  const SurfaceHit& hit = shading.hit;
  const Vec3f n = shading.n;
  const Rgb albedo = shading.albedo;

  if (settings_.view == RadianceCacheView::kRecords) return records_view(records_, hit.p, n, albedo, pixel_footprint_);

  Rgb e_indirect;
  const float ray_length = length(ray.direction);
  if (settings_.reuse_per_pixel && sampler.sample_index() > 0 && memo.valid && memo.key == sampler.pixel_key() &&
      in_one_pixel_footprint(memo.first, {hit.p, n}, ray.direction / ray_length, hit.ng, hit.t * ray_length,
                             pixel_angle_, pixel_extent_)) {
    e_indirect = memo.e;
    ++reused_;
  } else {
    e_indirect = indirect_irradiance(hit, n, rays);
    if (sampler.sample_index() == 0) memo = {sampler.pixel_key(), true, {hit.p, n}, e_indirect};
  }
  if (settings_.view != RadianceCacheView::kFull) return view_radiance(settings_.view, albedo, e_indirect);
  const bool sky_in_far_field = settings_.environment == EnvironmentLighting::kGather;
  return emitted_and_direct(scene, shading, sampler, rays, light_samples_, sky_in_far_field) +
         albedo * kInvPi * e_indirect;
}

void RadianceCacheIntegrator::report(Stats& stats) const {
  source_->report(stats);
  stats.add("radiance_cache.alpha", alpha_);
  stats.add("radiance_cache.shading_points", double(shading_points_));
  stats.add("radiance_cache.records", double(records_.size()));
  // The records with their directional maps (far_irradiance / far_directions = map), by their
  // sizes (not capacities), so that a distributed render reports what a local one does.
  size_t record_bytes = records_.size() * sizeof(FarFieldRecord);
  // Coverage: the record's count per cell, and the index's premultiplied (k L, k) copy of it.
  for (const FarFieldRecord& r : records_)
    record_bytes += r.directions.size() * sizeof(Rgb) + r.coverage.size() * 5 * sizeof(float);
  stats.add("radiance_cache.record_bytes", double(record_bytes));
  stats.add("radiance_cache.far_field_rays", double(far_stats_.rays));
  stats.add("radiance_cache.clusters_split_by_near_hits", double(far_stats_.aborted_clusters));
  stats.add("radiance_cache.lookups", double(lookups_.load()));
  stats.add("radiance_cache.fallback_lookups", double(fallbacks_.load()));
  stats.add("radiance_cache.reused_per_pixel", double(reused_.load()));
  if (near_) {
    stats.add("radiance_cache.near_pieces", double(near_->piece_count()));
    stats.add("radiance_cache.near_pieces_shaded", double(near_->pieces_computed()));
    // The piece mesh's own arrays, and its point query (Embree's buffers and BVH).
    stats.add("radiance_cache.near_mesh_bytes", double(near_->piece_count() * NearField::bytes_per_piece()));
    stats.add("radiance_cache.near_query_bytes", double(near_->query_bytes()));
    stats.add("radiance_cache.near_hierarchy_bytes", double(near_->hierarchy_bytes()));
  }
  const double q = double(std::max<uint64_t>(1, lookups_.load()));
  stats.add("radiance_cache.near_triangles_mean", double(near_triangles_.load()) / q);
  stats.add("radiance_cache.near_triangles_max", double(near_max_.load()));
  stats.add("radiance_cache.near_contributing_mean", double(near_contributing_.load()) / q);
  stats.add("radiance_cache.near_contributing_max", double(near_contributing_max_.load()));
  stats.add("radiance_cache.near_sum_f_mean", double(near_sum_f_micro_.load()) * 1e-6 / q);
  stats.add("radiance_cache.near_nodes_mean", double(near_nodes_.load()) / q);
  // What assumed visibility counts beyond what the pieces cover (0 for assumed visibility).
  stats.add("radiance_cache.near_double_counted_f_mean",
            double(near_unoccluded_f_micro_.load() - near_sum_f_micro_.load()) * 1e-6 / q);
  Json sample = Json::array();
  for (size_t i = 0; i < std::min<size_t>(records_.size(), 2000); ++i) {
    const auto& r = records_[i];
    sample.push_back({{"position", {r.position.x, r.position.y, r.position.z}},
                      {"normal", {r.normal.x, r.normal.y, r.normal.z}},
                      {"radius", r.radius}, {"points", r.point_count}, {"relative_error", r.relative_error}});
  }
  stats.set("radiance_cache.records_sample", sample);
  // Every record's centre, flat [x0, y0, z0, x1, ...] (the sample above is capped): what the
  // bench projects into the image to show where the records are.
  Json positions = Json::array();
  for (const auto& r : records_)
    for (const float c : {r.position.x, r.position.y, r.position.z}) positions.push_back(c);
  stats.set("radiance_cache.record_positions", std::move(positions));
}

}  // namespace nearfar
