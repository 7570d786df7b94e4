#include "nearfar/gi/secondary_sources.h"

#include "nearfar/gi/direct_light.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"

namespace nearfar {

SecondarySettings read_secondary_settings(Params& p) {
  SecondarySettings s;
  s.source = p.get_choice("secondary", s.source, {"photon", "path"});
  s.direct = p.get_choice("direct", s.direct, {"exact", "texel", "photon"});
  s.direct_texel_samples = p.get_int("direct_texel_samples", s.direct_texel_samples, 1, 1024);
  s.photon = read_photon_map_settings(p, "", s.direct == "photon");
  s.photon_continue = p.get_float("photon_continue", s.photon_continue, 0.0f, 1e6f);
  s.photon_continue_bounces = p.get_int("photon_continue_bounces", s.photon_continue_bounces, 1, 64);
  s.photon_lookup = p.get_choice("photon_lookup", s.photon_lookup, {"atlas", "nearest"});
  s.photon_atlas_texel = p.get_float("photon_atlas_texel", s.photon_atlas_texel, 0.01f, 100.0f);
  s.path = read_path_settings(p);
  if (s.source == "path" && p.has("direct") && s.direct != "exact")
    p.fail_at("direct", "direct=" + s.direct + " needs secondary=photon");
  if (s.source == "photon" && s.direct == "texel" && s.photon_lookup != "atlas") {
    if (p.has("direct"))
      p.fail_at("direct", "direct=texel needs photon_lookup=atlas (the texels hold the direct light)");
    s.direct = "exact";  // the default follows the look-up
  }
  return s;
}

Json secondary_settings_json(const SecondarySettings& s) {
  Json j{{"secondary", s.source}};
  if (s.source == "photon") {
    j["direct"] = s.direct;
    if (s.direct == "texel") j["direct_texel_samples"] = s.direct_texel_samples;
    j.update(photon_map_settings_json(s.photon));
    j["photon_continue"] = s.photon_continue;
    j["photon_continue_bounces"] = s.photon_continue_bounces;
    j["photon_lookup"] = s.photon_lookup;
    if (s.photon_lookup == "atlas") j["photon_atlas_texel"] = s.photon_atlas_texel;
  } else {
    j.update(path_settings_json(s.path));
  }
  return j;
}

std::unique_ptr<SecondaryRadiance> make_secondary(const SecondarySettings& s) {
  if (s.source == "path") return std::make_unique<PathSecondary>(s.path);
  const bool atlas = s.photon_lookup == "atlas";
  return std::make_unique<PhotonSecondary>(s.photon, s.direct != "photon", s.photon_continue,
                                           s.photon_continue_bounces, atlas ? s.photon_atlas_texel : 0.0f,
                                           atlas && s.direct == "texel" ? s.direct_texel_samples : 0);
}

PhotonSecondary::PhotonSecondary(PhotonMapSettings settings, bool exact_direct, float continue_factor,
                                 int continue_bounces, float atlas_texel, int texel_direct_samples)
    : settings_(settings), exact_direct_(exact_direct), continue_factor_(continue_factor),
      continue_bounces_(continue_bounces), atlas_texel_(atlas_texel),
      texel_direct_samples_(exact_direct ? texel_direct_samples : 0) {
  settings_.store_direct = !exact_direct;
}

void PhotonSecondary::prepare(const Scene& scene, PrepareContext& context) {
  PhotonMapSettings s = settings_;
  s.seed = context.image.seed();
  atlas_.reset();
  map_ = std::make_unique<PhotonMap>(scene, s, context.cancel);
  if (atlas_texel_ > 0 && map_->estimate_count() > 0)
    atlas_ = std::make_unique<PhotonAtlas>(scene, *map_, atlas_texel_, texel_direct_samples_, s.seed);
}

Rgb PhotonSecondary::outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
                              RayCounters& rays, bool include_emission) const {
  Rgb L = reflected(hit, wo, scene, sampler, rays, 0);
  if (include_emission) L += scene.emitted_radiance(hit, wo);
  return L;
}

Rgb PhotonSecondary::reflected(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
                               RayCounters& rays, int continued) const {
  const auto [n, ng] = hit.facing(wo);
  const Rgb albedo = scene.material(hit.material).albedo_at(hit.uv);
  const AtlasAnswer a = atlas_ ? atlas_->lookup(hit, ng, rays) : AtlasAnswer{map_->lookup(hit.p, ng)};
  // hit.t is the gather ray's length (unit directions; secondary_radiance.h); 0 is no ray.
  const bool near = hit.t > 0 && hit.t < continue_factor_ * a.estimate.radius && continued < continue_bounces_;
  if (!near) {
    Rgb L = albedo * kInvPi * a.estimate.irradiance;
    if (!exact_direct_) return L;
    // A texel's direct light serves gather hits only; points that are no ray's hit (near-field
    // pieces, debug views) sample it where they are, so that their shadow edges stay sharp.
    if (a.has_direct && hit.t > 0) return L + albedo * a.direct;
    return L + sample_direct_light(scene, hit, n, ng, albedo, sampler, rays, /*use_mis=*/false);
  }
  // Jensen's rule: direct light by a light sample (the map's direct light, if it has any, is not
  // read here), indirect by one cosine-sampled ray, f cos / pdf = albedo. The ray's hit counts
  // no emission (the light sample did) and an escaping ray adds nothing: every light, the
  // environment too, is in the light sample.
  Rgb L = sample_direct_light(scene, hit, n, ng, albedo, sampler, rays, /*use_mis=*/false);
  const Vec3f local = sample_cosine_hemisphere(sampler.get_2d());
  const Vec3f wi = normalize(Frame(n).to_world(local));
  if (local.z <= 0 || dot(wi, ng) <= 0 || is_black(albedo)) return L;
  SurfaceHit next;
  if (!scene.intersect(spawn_ray(hit.p, ng, wi), &next, rays)) return L;
  return L + albedo * reflected(next, -wi, scene, sampler, rays, continued + 1);
}

void PhotonSecondary::report(Stats& stats) const {
  if (map_) map_->report(stats, "photon_map.");
  if (atlas_) {
    stats.add("photon_map.atlas_texels", double(atlas_->texel_count()));
    stats.add("photon_map.atlas_texels_filled", double(atlas_->filled_texels()));
    stats.add("photon_map.atlas_triangles", double(atlas_->triangles_in_atlas()));
    stats.add("photon_map.atlas_bytes", double(atlas_->memory_bytes()));
  }
}

Rgb PathSecondary::outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
                            RayCounters& rays, bool include_emission) const {
  // The gather point was bounce 1; this hit is bounce 2 of the path.
  Rgb L = reflected_radiance(scene, hit, wo, sampler, rays, settings_, 2);
  if (include_emission) L += scene.emitted_radiance(hit, wo);
  return L;
}

}  // namespace nearfar
