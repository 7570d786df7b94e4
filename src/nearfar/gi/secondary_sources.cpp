#include "nearfar/gi/secondary_sources.h"

#include "nearfar/gi/direct_light.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"

namespace nearfar {

SecondarySettings read_secondary_settings(Params& p) {
  SecondarySettings s;
  s.source = p.get_choice("secondary", s.source, {"photon", "path"});
  s.direct = p.get_choice("direct", s.direct, {"exact", "photon"});
  s.photon = read_photon_map_settings(p, "", s.direct == "photon");
  s.path = read_path_settings(p);
  if (s.source == "path" && p.has("direct") && s.direct != "exact")
    p.fail_at("direct", "direct=photon needs secondary=photon");
  return s;
}

Json secondary_settings_json(const SecondarySettings& s) {
  Json j{{"secondary", s.source}};
  if (s.source == "photon") {
    j["direct"] = s.direct;
    j.update(photon_map_settings_json(s.photon));
  } else {
    j.update(path_settings_json(s.path));
  }
  return j;
}

std::unique_ptr<SecondaryRadiance> make_secondary(const SecondarySettings& s) {
  if (s.source == "path") return std::make_unique<PathSecondary>(s.path);
  return std::make_unique<PhotonSecondary>(s.photon, s.direct == "exact");
}

PhotonSecondary::PhotonSecondary(PhotonMapSettings settings, bool exact_direct)
    : settings_(settings), exact_direct_(exact_direct) {
  settings_.store_direct = !exact_direct;
}

void PhotonSecondary::prepare(const Scene& scene, PrepareContext& context) {
  PhotonMapSettings s = settings_;
  s.seed = context.image.seed();
  map_ = std::make_unique<PhotonMap>(scene, s, context.cancel);
}

Rgb PhotonSecondary::outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
                              RayCounters& rays, bool include_emission) const {
  const auto [n, ng] = hit.facing(wo);
  const Rgb albedo = scene.material(hit.material).albedo_at(hit.uv);
  Rgb L = albedo * kInvPi * map_->irradiance(hit.p, ng);
  if (exact_direct_) L += sample_direct_light(scene, hit, n, ng, albedo, sampler, rays, /*use_mis=*/false);
  if (include_emission) L += scene.emitted_radiance(hit, wo);
  return L;
}

void PhotonSecondary::report(Stats& stats) const {
  if (map_) map_->report(stats, "photon_map.");
}

Rgb PathSecondary::outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
                            RayCounters& rays, bool include_emission) const {
  // The gather point was bounce 1; this hit is bounce 2 of the path.
  Rgb L = reflected_radiance(scene, hit, wo, sampler, rays, settings_, 2);
  if (include_emission) L += scene.emitted_radiance(hit, wo);
  return L;
}

}  // namespace nearfar
