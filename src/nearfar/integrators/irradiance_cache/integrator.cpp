#include "nearfar/integrators/irradiance_cache/integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "nearfar/math/rng.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"

namespace nearfar {

IrradianceCacheSettings read_irradiance_cache_settings(Params& p) {
  IrradianceCacheSettings s;
  s.accuracy = p.get_float("accuracy", s.accuracy, 1e-3f, 10.0f);
  s.weight = p.get_choice("weight", s.weight, {"maxnorm", "ward"});
  s.max_angle_degrees = p.get_float("max_angle", s.max_angle_degrees, 0.1f, 90.0f);
  s.min_spacing = p.get_float("min_spacing", s.min_spacing, 0.01f, 1e4f);
  s.max_spacing = p.get_float("max_spacing", s.max_spacing, 0.01f, 1e5f);
  if (s.max_spacing < s.min_spacing) p.fail_at("max_spacing", "max_spacing must be >= min_spacing");
  s.rays = p.get_int("rays", s.rays, 1, 1 << 20);
  s.light_samples = p.get_int("light_samples", s.light_samples, 0, 4096);
  s.environment = read_environment_lighting(p, s.environment);
  s.prime_weight = p.get_float("prime_weight", s.prime_weight, 0.0f, 100.0f);
  s.prime_stride = p.get_int("prime_stride", s.prime_stride, 1, 1024);
  if (s.prime_stride & (s.prime_stride - 1)) p.fail_at("prime_stride", "prime_stride must be a power of 2");
  s.gradients = p.get_choice("gradients", s.gradients, {"both", "rotation", "translation", "none"});
  s.gradient_limit = p.get_bool("gradient_limit", s.gradient_limit);
  s.neighbour_clamp = p.get_bool("neighbour_clamp", s.neighbour_clamp);
  s.secondary = read_secondary_settings(p);
  return s;
}

Json irradiance_cache_settings_json(const IrradianceCacheSettings& s) {
  Json j{{"accuracy", s.accuracy},
         {"weight", s.weight},
         {"max_angle", s.max_angle_degrees},
         {"min_spacing", s.min_spacing},
         {"max_spacing", s.max_spacing},
         {"rays", s.rays},
         {"light_samples", s.light_samples},
         {"environment", environment_lighting_name(s.environment)},
         {"prime_weight", s.prime_weight},
         {"prime_stride", s.prime_stride},
         {"gradients", s.gradients},
         {"gradient_limit", s.gradient_limit},
         {"neighbour_clamp", s.neighbour_clamp}};
  j.update(secondary_settings_json(s.secondary));
  return j;
}

CacheOptions cache_options(const IrradianceCacheSettings& s) {
  CacheOptions o;
  o.weighting.kind = s.weight == "ward" ? WeightKind::kWard : WeightKind::kMaxNorm;
  o.weighting.accuracy = s.accuracy;
  o.weighting.inv_one_minus_cos_max = 1.0f / (1.0f - std::cos(s.max_angle_degrees * kPi / 180.0f));
  o.rotation_gradient = s.gradients == "both" || s.gradients == "rotation";
  o.translation_gradient = s.gradients == "both" || s.gradients == "translation";
  o.neighbour_clamp = s.neighbour_clamp;
  return o;
}

IrradianceCacheIntegrator::IrradianceCacheIntegrator(IrradianceCacheSettings settings)
    : settings_(std::move(settings)),
      strata_(choose_strata(settings_.rays)),
      source_(make_secondary(settings_.secondary)) {}

namespace {

// Points where a camera ray for film point `film` meets the plane (p, ng); false when it misses.
bool film_to_plane(const Camera& camera, Vec2f film, Vec3f p, Vec3f ng, Vec3f* out) {
  const Ray r = camera.generate_ray(film);
  const float denom = dot(r.direction, ng);
  if (std::abs(denom) < 1e-8f) return false;
  const float t = dot(p - r.origin, ng) / denom;
  if (!(t > 0)) return false;
  *out = r.origin + r.direction * t;
  return true;
}

// The priming passes: pass 2i takes the grid of stride s = prime_stride / 2^i, pass 2i + 1 the
// centres of its squares (s >= 2). Returns the pass of window pixel (x, y).
int prime_pass_of(int x, int y, int stride) {
  int pass = 0;
  for (int s = stride; s >= 1; s /= 2) {
    if (x % s == 0 && y % s == 0) return pass;
    ++pass;
    if (s >= 2) {
      if (x % s == s / 2 && y % s == s / 2) return pass;
      ++pass;
    }
  }
  return pass;  // not reached: stride 1 takes every pixel
}

}  // namespace

IrradianceRecord IrradianceCacheIntegrator::make_record(const Scene& scene, const PrimePoint& point,
                                                        uint64_t seed, int pass, RayCounters& rays) const {
  const GradientGather g = gather_with_gradients(scene, *source_, point.p, point.n, point.ng, strata_,
                                                 hash_combine(seed, point.x, point.y, 0x1cu),
                                                 settings_.environment, rays);
  IrradianceRecord r;
  r.p = point.p;
  r.n = point.n;
  r.e = g.e;
  for (int c = 0; c < 3; ++c) {
    r.grad_r[c] = g.grad_r[c];
    r.grad_t[c] = g.grad_t[c];
  }
  r.r_geometric = g.harmonic_distance;
  if (settings_.gradient_limit) {
    const Vec3f grad_lum = g.grad_t[0] * 0.2126f + g.grad_t[1] * 0.7152f + g.grad_t[2] * 0.0722f;
    const float slope = length(grad_lum);
    if (slope > 0 && luminance(g.e) / slope < r.r_geometric) {
      r.r_geometric = luminance(g.e) / slope;
      r.gradient_limited = true;
    }
  }
  r.footprint = point.footprint;
  r.r_min = settings_.min_spacing * point.footprint / settings_.accuracy;
  r.r_max = settings_.max_spacing * point.footprint / settings_.accuracy;
  r.r = std::clamp(r.r_geometric, r.r_min, r.r_max);
  if (settings_.gradient_limit) {
    // Where the pixel limit raised R past E / |grad_t E| (creases, corners), flatten the gradient
    // instead: the extrapolation then changes no channel by more than a fraction `accuracy`
    // within the record's reach.
    for (int c = 0; c < 3; ++c) {
      const float slope = length(r.grad_t[c]);
      if (slope * r.r > r.e[c]) {
        r.grad_t[c] = r.grad_t[c] * (r.e[c] / (slope * r.r));
        r.gradient_limited = true;
      }
    }
  }
  r.pixel_x = point.x;
  r.pixel_y = point.y;
  r.pass = pass;
  return r;
}

void IrradianceCacheIntegrator::prepare(const Scene& scene, PrepareContext& context) {
  prepare_gi_solution(scene, context);
  ScopedTimer timer(context.stats, "irradiance_cache.prime");
  const ImageSampling& image = context.image;
  begin_priming(scene);

  // 1. The shading point of every pixel's sample 0, as the image loop will trace it.
  const int w = image.window_width(), h = image.window_height();
  std::vector<PrimePoint> points(size_t(w) * h);
  std::vector<uint8_t> valid(points.size(), 0);
  RayCounters rays;
  find_prime_points(scene, image, 0, h, points.data(), valid.data(), context.cancel, &rays);

  // 2. Passes of decreasing spacing. Candidates of one pass, in pixel order.
  const std::vector<std::vector<uint32_t>> candidates = prime_candidates(image, 0, h, valid.data());
  size_t prime_points = 0;
  for (const auto& c : candidates) prime_points += c.size();

  for (int pass = 0; pass < int(candidates.size()) && !context.cancelled(); ++pass) {
    const std::vector<uint32_t> fresh = uncovered(points.data(), candidates[size_t(pass)]);
    const std::vector<IrradianceRecord> made =
        make_records(scene, points.data(), fresh, image.seed(), pass, context.cancel, &rays);
    if (context.cancelled()) break;
    add_pass_records(made);
  }
  set_prime_counters(prime_points, rays.closest, rays.shadow);
}

void IrradianceCacheIntegrator::prepare_gi_solution(const Scene& scene, PrepareContext& context) {
  // Every way of preparing (prepare(), the distributed phases) begins here.
  light_samples_ = resolve_light_samples(settings_.light_samples, context.spp);
  ScopedTimer timer(context.stats, "gi_solution");
  source_->prepare(scene, context);
}

void IrradianceCacheIntegrator::begin_priming(const Scene& scene) {
  cache_ = std::make_unique<IrradianceCache>(scene.bounds(), cache_options(settings_));
  records_per_pass_.clear();
  prime_points_ = clamped_min_ = clamped_max_ = gradient_limited_ = 0;
  prime_closest_ = prime_shadow_ = 0;
  counts_.clear();
  pixel_angle_ = scene.camera().pixel_angle();
}

void IrradianceCacheIntegrator::find_prime_points(const Scene& scene, const ImageSampling& image, int y0, int y1,
                                                  PrimePoint* points, uint8_t* valid,
                                                  const std::atomic<bool>* cancel, RayCounters* rays) const {
  const Camera& camera = scene.camera();
  const std::array<int, 4>& window = image.window();
  const int w = image.window_width();
  std::atomic<uint64_t> closest{0}, shadow{0};
  auto cancelled = [&] { return cancel && cancel->load(std::memory_order_relaxed); };
  tbb::parallel_for(tbb::blocked_range<int>(y0, y1), [&](const tbb::blocked_range<int>& rows) {
    RayCounters counters;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      if (cancelled()) break;
      for (int x = 0; x < w; ++x) {
        const uint32_t px = uint32_t(window[0] + x), py = uint32_t(window[1] + y);
        const CameraSample sample0 = image.sample(int(px), int(py), 0);
        const Vec2f film = sample0.film;
        const Ray& ray = sample0.ray;
        SurfaceHit hit;
        Rgb background;
        if (!first_diffuse_hit(ray, scene, counters, &hit, &background, nullptr)) continue;
        const Vec3f wo = -normalize(ray.direction);
        const size_t i = size_t(y - y0) * w + x;
        PrimePoint& pt = points[i];
        const FacingNormals facing = hit.facing(wo);
        pt.n = facing.n;
        pt.ng = facing.ng;
        pt.p = hit.p;
        pt.x = px;
        pt.y = py;
        const float unforeshortened = hit.t * length(ray.direction) * pixel_angle_;
        Vec3f dx, dy;
        float fp = 0;
        if (film_to_plane(camera, {film.x + 1, film.y}, hit.p, pt.ng, &dx) &&
            film_to_plane(camera, {film.x, film.y + 1}, hit.p, pt.ng, &dy))
          fp = std::sqrt(length(cross(dx - hit.p, dy - hit.p)));
        pt.footprint = std::isfinite(fp) && fp > 0 ? std::min(fp, 4 * unforeshortened) : 4 * unforeshortened;
        if (!(pt.footprint > 0)) continue;
        valid[i] = 1;
      }
    }
    closest += counters.closest;
    shadow += counters.shadow;
  });
  rays->closest += closest.load();
  rays->shadow += shadow.load();
}

std::vector<std::vector<uint32_t>> IrradianceCacheIntegrator::prime_candidates(const ImageSampling& image, int y0,
                                                                               int y1, const uint8_t* valid) const {
  int stride = 1;
  while (stride < settings_.prime_stride) stride *= 2;
  int passes = 0;
  for (int s = stride; s >= 1; s /= 2) passes += s >= 2 ? 2 : 1;
  const int w = image.window_width();
  std::vector<std::vector<uint32_t>> candidates(static_cast<size_t>(passes));
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < w; ++x) {
      const uint32_t i = uint32_t((y - y0) * w + x);
      if (valid[i]) candidates[size_t(prime_pass_of(x, y, stride))].push_back(i);
    }
  return candidates;
}

std::vector<uint32_t> IrradianceCacheIntegrator::uncovered(const PrimePoint* points,
                                                           const std::vector<uint32_t>& cand) const {
  std::vector<uint8_t> needs(cand.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, cand.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const PrimePoint& pt = points[cand[i]];
      needs[i] = cache_->coverage(pt.p, pt.n) < settings_.prime_weight ? 1 : 0;
    }
  });
  std::vector<uint32_t> fresh;
  for (size_t i = 0; i < cand.size(); ++i)
    if (needs[i]) fresh.push_back(cand[i]);
  return fresh;
}

std::vector<IrradianceRecord> IrradianceCacheIntegrator::make_records(const Scene& scene, const PrimePoint* points,
                                                                      const std::vector<uint32_t>& fresh,
                                                                      uint64_t seed, int pass,
                                                                      const std::atomic<bool>* cancel,
                                                                      RayCounters* rays) const {
  std::vector<IrradianceRecord> made(fresh.size());
  std::atomic<uint64_t> closest{0}, shadow{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, fresh.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    RayCounters counters;
    for (size_t i = r.begin(); i != r.end(); ++i) {
      if (cancel && cancel->load(std::memory_order_relaxed)) break;
      made[i] = make_record(scene, points[fresh[i]], seed, pass, counters);
    }
    closest += counters.closest;
    shadow += counters.shadow;
  });
  rays->closest += closest.load();
  rays->shadow += shadow.load();
  return made;
}

void IrradianceCacheIntegrator::add_pass_records(const std::vector<IrradianceRecord>& made) {
  for (const IrradianceRecord& r : made) {
    if (r.r_geometric < r.r_min) ++clamped_min_;
    if (r.r_geometric > r.r_max) ++clamped_max_;
    if (r.gradient_limited) ++gradient_limited_;
    cache_->add(r);
  }
  records_per_pass_.push_back(made.size());
}

void IrradianceCacheIntegrator::set_prime_counters(size_t prime_points, uint64_t closest, uint64_t shadow) {
  prime_points_ = prime_points;
  prime_closest_ = closest;
  prime_shadow_ = shadow;
}

Rgb IrradianceCacheIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                        FirstHit* first_hit) const {
  ShadingContext s;
  Rgb background;
  if (!shade_first_hit(ray, scene, rays, &s, &background, first_hit)) return background;
  // Exactly as `gather`: the same sampler dimensions give the same direct light.
  const EnvironmentLighting env = settings_.environment;
  Rgb L = emitted_and_direct(scene, s, sampler, rays, light_samples_, env == EnvironmentLighting::kGather);
  const uint64_t seed = gather_seed(sampler);
  const SurfaceHit& hit = s.hit;
  const Vec3f n = s.n, ng = s.ng;
  const Rgb albedo = s.albedo;
  LookupCounts& counts = counts_.local();
  ++counts.lookups;
  CacheLookup found;
  Rgb E;
  if (cache_ && cache_->lookup(hit.p, n, &found)) {
    E = found.e;
    counts.used += uint64_t(found.used);
  } else {
    ++counts.uncovered;
    E = gather_indirect_irradiance(scene, *source_, hit.p, n, ng, settings_.rays, seed, env, rays);
  }
  return L + albedo * kInvPi * E;
}

void IrradianceCacheIntegrator::report(Stats& stats) const {
  source_->report(stats);
  if (!cache_) return;
  LookupCounts total;
  for (const LookupCounts& c : counts_) {
    total.lookups += c.lookups;
    total.uncovered += c.uncovered;
    total.used += c.used;
  }
  const auto& records = cache_->records();
  const double n = double(records.size());
  stats.add("irradiance_cache.records", n);
  stats.add("irradiance_cache.prime_points", double(prime_points_));
  stats.add("irradiance_cache.gather_rays", n * strata_.cells());
  stats.add("irradiance_cache.prime_rays", double(prime_closest_ + prime_shadow_));
  stats.add("irradiance_cache.lookups", double(total.lookups));
  stats.add("irradiance_cache.uncovered_lookups", double(total.uncovered));
  stats.add("irradiance_cache.lookups_per_record", n > 0 ? double(total.lookups) / n : 0.0);
  const double covered = double(total.lookups - total.uncovered);
  stats.add("irradiance_cache.records_per_lookup", covered > 0 ? double(total.used) / covered : 0.0);
  stats.add("irradiance_cache.clamped_min", double(clamped_min_));
  stats.add("irradiance_cache.clamped_max", double(clamped_max_));
  stats.add("irradiance_cache.neighbour_clamps", double(cache_->neighbour_clamps()));
  stats.add("irradiance_cache.gradient_limited", double(gradient_limited_));
  stats.add("irradiance_cache.octree_nodes", double(cache_->octree_nodes()));
  stats.add("memory.irradiance_cache_bytes", double(cache_->memory_bytes()));
  stats.set("irradiance_cache.records_per_pass", Json(records_per_pass_));
  stats.set("irradiance_cache.cells", Json::array({strata_.m, strata_.n}));
  Json sample = Json::array();
  const float a = settings_.accuracy;
  for (size_t i = 0; i < records.size() && i < 2000; ++i) {
    const IrradianceRecord& r = records[i];
    sample.push_back(Json{{"p", {r.p.x, r.p.y, r.p.z}},
                          {"n", {r.n.x, r.n.y, r.n.z}},
                          {"R", r.r},
                          {"radius", a * r.r},
                          {"e", {r.e.x, r.e.y, r.e.z}},
                          {"pixel", {r.pixel_x, r.pixel_y}}});
  }
  stats.set("irradiance_cache.records_sample", std::move(sample));
  // Every record's position, flat [x0, y0, z0, x1, ...] (the sample above is capped): what the
  // bench projects into the image to show where the records are.
  Json positions = Json::array();
  for (const IrradianceRecord& r : records)
    for (const float c : {r.p.x, r.p.y, r.p.z}) positions.push_back(c);
  stats.set("irradiance_cache.record_positions", std::move(positions));
}

Rgb IrradianceCacheRecordsIntegrator::radiance(const Ray& ray, const Scene& scene, Sampler& sampler, RayCounters& rays,
                                               FirstHit* first_hit) const {
  (void)sampler;
  SurfaceHit hit;
  Rgb background;
  if (!first_diffuse_hit(ray, scene, rays, &hit, &background, first_hit)) return background * 0.3f;
  const Vec3f wo = -normalize(ray.direction);
  const Vec3f n = hit.facing(wo).n;
  const float cos_o = std::abs(dot(n, wo));
  const Rgb base = scene.material(hit.material).albedo_at(hit.uv) * (0.35f * (0.3f + 0.7f * cos_o));
  const IrradianceCache* cache = cache_.cache();
  if (!cache) return base;
  const float footprint = hit.t * length(ray.direction) * cache_.pixel_angle() / std::max(cos_o, 0.25f);
  const RecordWeighting& wt = cache->options().weighting;
  bool dot_hit = false, ring = false;
  cache->visit(hit.p, footprint, [&](const IrradianceRecord& r) {
    const float d = length(hit.p - r.p);
    if (d < 0.75f * r.footprint && dot(n, r.n) > 0) dot_hit = true;
    const float reach = wt.reach(r);
    if (std::abs(d - reach) < 0.5f * footprint && wt.accepts_normal(r, n) && !wt.behind(r, hit.p, n)) ring = true;
  });
  if (dot_hit) return {1.0f, 0.08f, 0.05f};
  if (ring) return {0.9f, 0.8f, 0.1f};
  return base;
}

}  // namespace nearfar
