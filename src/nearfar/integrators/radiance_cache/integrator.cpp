#include "nearfar/integrators/radiance_cache/integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "nearfar/integrators/gather.h"
#include "nearfar/integrators/path_tracer.h"
#include "nearfar/math/equirect.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/stats.h"

namespace nearfar {
namespace {

void atomic_max(std::atomic<uint64_t>& a, uint64_t v) {
  uint64_t cur = a.load(std::memory_order_relaxed);
  while (v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

// Facing shading and geometric normals at a hit seen from wo.
void facing(const SurfaceHit& hit, Vec3f wo, Vec3f* n, Vec3f* ng) {
  *ng = hit.ng;
  *n = hit.ns;
  if (dot(*ng, wo) < 0) {
    *ng = -*ng;
    *n = -*n;
  }
}

// One shading point per pixel centre of the render window (method.md 3.1: "one per pixel is
// enough"), in pixel order; pixels that see no surface are skipped. Also returns the median
// world-space pixel footprint.
std::vector<ShadingPoint> collect_shading_points(const Scene& scene, const RenderSettings& settings,
                                                 double* pixel_footprint) {
  const Camera& camera = scene.camera();
  const int W = camera.width(), H = camera.height();
  const std::array<int, 4> window = settings.crop.value_or(std::array<int, 4>{0, 0, W, H});
  const int w = window[2] - window[0], h = window[3] - window[1];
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
        facing(hit, -ray.direction, &per_pixel[i].n, &per_pixel[i].ng);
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
  if (!sizes.empty()) {
    std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
    *pixel_footprint = sizes[sizes.size() / 2];
  }
  return points;
}

}  // namespace

float resolve_alpha(const Scene& scene, float alpha, float alpha_fraction) {
  if (alpha > 0) return alpha;
  return std::max(1e-6f, alpha_fraction * length(scene.bounds().diagonal()));
}

// ---- radiance_cache -------------------------------------------------------------------------

RadianceCacheIntegrator::RadianceCacheIntegrator(RadianceCacheSettings settings)
    : settings_(std::move(settings)), source_(make_secondary(settings_.secondary)) {}

RadianceCacheIntegrator::~RadianceCacheIntegrator() = default;

Json RadianceCacheIntegrator::settings() const {
  Json j = radiance_cache_settings_json(settings_);
  if (alpha_ > 0) j["alpha_resolved"] = alpha_;
  return j;
}

void RadianceCacheIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  alpha_ = resolve_alpha(scene, settings_.alpha, settings_.alpha_fraction);
  {
    ScopedTimer timer(context.stats, "gi_solution");
    source_->prepare(scene, context);
  }
  if (context.cancelled()) return;
  std::vector<ShadingPoint> points;
  {
    ScopedTimer timer(context.stats, "radiance_cache.collect");
    points = collect_shading_points(scene, context.settings, &pixel_footprint_);
  }
  shading_points_ = points.size();
  {
    const Camera& camera = scene.camera();
    const Vec2f c{camera.width() * 0.5f, camera.height() * 0.5f};
    pixel_angle_ = length(camera.generate_ray({c.x + 1, c.y}).direction - camera.generate_ray(c).direction);
  }
  {
    ScopedTimer timer(context.stats, "radiance_cache.far_field");
    records_ = build_far_field(scene, *source_, points, settings_, alpha_, context.settings.seed,
                               context.cancel, &far_stats_);
    index_ = std::make_unique<FarFieldIndex>(records_);
  }
  if (context.cancelled()) return;
  {
    ScopedTimer timer(context.stats, "radiance_cache.near_mesh");
    near_ = std::make_unique<NearField>(scene, alpha_, source_.get(), PieceRadiance::kGiSolution,
                                        settings_.near_samples, context.settings.seed);
  }
}

Rgb RadianceCacheIntegrator::indirect_irradiance(const SurfaceHit& hit, Vec3f n, RayCounters& rays) const {
  ++lookups_;
  bool fallback = false;
  const ShRgb far = index_->radiance(hit.p, n, &fallback);
  if (fallback) ++fallbacks_;
  const Rgb e_far = max(Rgb(0.0f), far.irradiance(n));
  thread_local std::vector<uint32_t> scratch;
  Rgb hidden(0.0f);
  auto far_towards = [&far](Vec3f w) { return far.radiance(w); };
  const bool directional = settings_.combine == "directional";
  const NearFieldContribution near = near_->evaluate(hit.p, n, directional ? &far_towards : nullptr,
                                                     directional ? &hidden : nullptr, scratch, rays);
  near_triangles_ += uint64_t(near.triangles);
  atomic_max(near_max_, uint64_t(near.triangles));
  near_contributing_ += uint64_t(near.contributing);
  atomic_max(near_contributing_max_, uint64_t(near.contributing));
  const std::string& view = settings_.view;
  if (view == "far") return e_far;
  if (view == "near") return near.irradiance;
  if (view == "sum_f") return Rgb(near.sum_f);
  // Directional: remove what each near piece hides of the far field in its own direction, add
  // its light. Scalar (Pixie): the near pieces hide a cosine-weighted fraction sum F of a
  // uniform far field.
  if (directional) return max(Rgb(0.0f), e_far - hidden + near.irradiance);
  return e_far * std::max(1.0f - near.sum_f, 0.0f) + near.irradiance;
}

Rgb RadianceCacheIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                      FirstHit* first_hit) const {
  // The samples of one pixel run in order on one thread (render_loop.h), so a memo filled by the
  // pixel's sample 0 makes the image independent of scheduling. Sample 0 always clears it first
  // (a memo left by another render or pixel is never read).
  struct PixelMemo {
    uint64_t key = 0;
    bool valid = false;
    Vec3f p, n;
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

  if (settings_.view == "records") {
    // Dimmed albedo, record centres as bright dots, influence spheres as thin rings.
    Rgb L = albedo * 0.25f;
    const float dot_size = float(0.75 * pixel_footprint_ + 1e-6);
    for (const auto& r : records_) {
      const float d = length(hit.p - r.position);
      if (d < dot_size) return Rgb(1.0f, 0.2f, 0.1f);
      if (std::fabs(d - r.radius) < 0.35f * float(pixel_footprint_) && dot(n, r.normal) > 0.5f) L = Rgb(0.1f, 0.6f, 1.0f);
    }
    return L;
  }

  Rgb e_indirect;
  const float reach = hit.t * pixel_angle_;
  if (settings_.reuse_per_pixel && sampler.sample_index() > 0 && memo.valid && memo.key == sampler.pixel_key() &&
      length(hit.p - memo.p) < reach && dot(n, memo.n) > 0.95f) {
    e_indirect = memo.e;
    ++reused_;
  } else {
    e_indirect = indirect_irradiance(hit, n, rays);
    if (sampler.sample_index() == 0) memo = {sampler.pixel_key(), true, hit.p, n, e_indirect};
  }
  const std::string& view = settings_.view;
  if (view == "far" || view == "near") return albedo * kInvPi * e_indirect;
  if (view == "sum_f") return e_indirect;
  const bool sky_in_far_field = settings_.environment == EnvironmentLighting::kGather;
  return emitted_and_direct(scene, shading, sampler, rays, settings_.light_samples, sky_in_far_field) +
         albedo * kInvPi * e_indirect;
}

void RadianceCacheIntegrator::report(Stats& stats) const {
  source_->report(stats);
  stats.add("radiance_cache.alpha", alpha_);
  stats.add("radiance_cache.shading_points", double(shading_points_));
  stats.add("radiance_cache.records", double(records_.size()));
  stats.add("radiance_cache.far_field_rays", double(far_stats_.rays));
  stats.add("radiance_cache.clusters_split_by_near_hits", double(far_stats_.aborted_clusters));
  stats.add("radiance_cache.lookups", double(lookups_.load()));
  stats.add("radiance_cache.fallback_lookups", double(fallbacks_.load()));
  stats.add("radiance_cache.reused_per_pixel", double(reused_.load()));
  if (near_) {
    stats.add("radiance_cache.near_pieces", double(near_->piece_count()));
    stats.add("radiance_cache.near_pieces_shaded", double(near_->pieces_computed()));
  }
  const double q = double(std::max<uint64_t>(1, lookups_.load()));
  stats.add("radiance_cache.near_triangles_mean", double(near_triangles_.load()) / q);
  stats.add("radiance_cache.near_triangles_max", double(near_max_.load()));
  stats.add("radiance_cache.near_contributing_mean", double(near_contributing_.load()) / q);
  stats.add("radiance_cache.near_contributing_max", double(near_contributing_max_.load()));
  Json sample = Json::array();
  for (size_t i = 0; i < std::min<size_t>(records_.size(), 2000); ++i) {
    const auto& r = records_[i];
    sample.push_back({{"position", {r.position.x, r.position.y, r.position.z}},
                      {"normal", {r.normal.x, r.normal.y, r.normal.z}},
                      {"radius", r.radius}, {"points", r.point_count}});
  }
  stats.set("radiance_cache.records_sample", sample);
  // Every record's centre, flat [x0, y0, z0, x1, ...] (the sample above is capped): what the
  // bench projects into the image to show where the records are.
  Json positions = Json::array();
  for (const auto& r : records_)
    for (const float c : {r.position.x, r.position.y, r.position.z}) positions.push_back(c);
  stats.set("radiance_cache.record_positions", std::move(positions));
}

// ---- near_field_only ------------------------------------------------------------------------

NearFieldOnlyIntegrator::NearFieldOnlyIntegrator(float alpha, float alpha_fraction, int near_samples,
                                                 int light_samples, std::optional<Rgb> ambient)
    : alpha_setting_(alpha), alpha_fraction_(alpha_fraction), near_samples_(near_samples),
      light_samples_(light_samples), ambient_setting_(ambient) {}

Json NearFieldOnlyIntegrator::settings() const {
  Json j{{"alpha", alpha_setting_}, {"alpha_fraction", alpha_fraction_}, {"near_samples", near_samples_},
         {"light_samples", light_samples_}};
  if (ambient_setting_) j["ambient"] = {ambient_setting_->x, ambient_setting_->y, ambient_setting_->z};
  if (alpha_ > 0) j["alpha_resolved"] = alpha_;
  return j;
}

void NearFieldOnlyIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  alpha_ = resolve_alpha(scene, alpha_setting_, alpha_fraction_);
  environment_light_ = scene.environment_light();
  if (ambient_setting_) {
    ambient_ = *ambient_setting_;
  } else {
    // The environment's mean radiance over the sphere.
    Rgb sum(0.0f);
    const int n = 64;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const Vec2f uv{(j + 0.5f) / (2 * n), (i + 0.5f) / n};
        const Vec3f w = equirect_to_direction(uv);
        const Rgb L = environment_light_ >= 0 ? scene.lights()[environment_light_]->escaped_radiance(w) : Rgb(0.0f);
        sum += L * std::sin(kPi * uv.y);
      }
    ambient_ = sum * (kPi / n) * (kPi / n) / (4 * kPi);  // (integral over the sphere) / 4 pi
  }
  ScopedTimer timer(context.stats, "near_field_only.near_mesh");
  near_ = std::make_unique<NearField>(scene, alpha_, nullptr, PieceRadiance::kDirectOnly, near_samples_,
                                      context.settings.seed);
}

Rgb NearFieldOnlyIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                      FirstHit* first_hit) const {
  ShadingContext shading;
  Rgb background;
  if (!shade_first_hit(ray, scene, rays, &shading, &background, first_hit)) return background;
  thread_local std::vector<uint32_t> scratch;
  const auto near = near_->evaluate<NoFarField>(shading.hit.p, shading.n, nullptr, nullptr, scratch, rays);
  // Ambient irradiance pi L_amb, occluded analytically by the near geometry.
  const Rgb e = ambient_ * (kPi * std::max(1.0f - near.sum_f, 0.0f)) + near.irradiance;
  // The environment is the ambient term here; every other light is exact direct light.
  return emitted_and_direct(scene, shading, sampler, rays, light_samples_, /*skip_environment=*/true) +
         shading.albedo * kInvPi * e;
}

void NearFieldOnlyIntegrator::report(Stats& stats) const {
  stats.add("near_field_only.alpha", alpha_);
  if (near_) stats.add("near_field_only.near_pieces", double(near_->piece_count()));
}

}  // namespace nearfar
