// The sources of radiance leaving a surface hit by a gather ray (secondary_radiance.h), selected
// by name:
//   photon - the photon map: Le + rho/pi * E_map, where E_map is indirect irradiance when direct
//            light is exact (`direct=exact`, one shadow ray per look-up, added; `direct=texel`,
//            the same light sampled at the photon atlas texel's centre with
//            `direct_texel_samples` samples once per texel and read from there, photon_atlas.h)
//            or all irradiance when the map stores direct light too (`direct=photon`).
//            Jensen's rule (Jensen 1996, "Global Illumination using Photon Maps", section 3.3;
//            Realistic Image Synthesis Using Photon Mapping, 2001, 9.3): a gather hit nearer to
//            the gather point than `photon_continue` x the radius of the estimate it would read
//            does not read the map: the map blurs light over that radius, and seen from that
//            close the blur fills a large solid angle (the Breakfast Room's saucers glowed next
//            to the sunlit cups: 6.2 against the reference's 0.5 at 320x180; 1.6 with the rule,
//            as close as secondary=path's 2.1 at 2 spp; docs/integrators.md, "Gather hits").
//            Such a hit is continued as a path for one more bounce instead: exact direct light
//            at the hit (one light sample and shadow ray, both `direct` modes) plus its albedo
//            times the radiance one cosine-sampled ray reads from this source again, up to
//            `photon_continue_bounces` continued hits in a row (the last one reads the map). That
//            bounce is an unbiased one-sample estimate of the light the map's estimate blurred;
//            the bias left is the map's at the next hit, seen from farther away.
//   path   - a continued path (NEE + MIS, Russian roulette): final gathers then converge to `path`.
#pragma once

#include <memory>
#include <string>

#include "nearfar/gi/path_tracer.h"
#include "nearfar/gi/photon_atlas.h"
#include "nearfar/gi/photon_map.h"
#include "nearfar/gi/secondary_radiance.h"

namespace nearfar {

class Params;

struct SecondarySettings {
  std::string source = "photon";  // photon | path
  std::string direct = "texel";   // exact | texel | photon (photon source only)
  // direct=texel: samples per full-size atlas texel, each a light sample and, for the
  // environment, a cosine ray MIS-combined with it (8 of those cost about what 16 light samples
  // did, and leave less of the sky's noise in the texels: docs/integrators.md)
  int direct_texel_samples = 8;
  PhotonMapSettings photon;
  float photon_continue = 1.0f;     // photon source: continue hits nearer than this x the estimate's radius; 0: never
  int photon_continue_bounces = 1;  // continued hits in a row, at most
  std::string photon_lookup = "atlas";  // atlas (per triangle texel, gi/photon_atlas.h) | nearest
  float photon_atlas_texel = 1.0f;      // atlas texel edges, x the median estimate radius
  PathSettings path;
};

// Reads `secondary`, `direct`, the photon map's and the continued path's parameters.
SecondarySettings read_secondary_settings(Params& params);
Json secondary_settings_json(const SecondarySettings& settings);
std::unique_ptr<SecondaryRadiance> make_secondary(const SecondarySettings& settings);

class PhotonSecondary final : public SecondaryRadiance {
 public:
  // `atlas_texel` > 0: look-ups through a PhotonAtlas with texels this x the median estimate
  // radius; 0: PhotonMap::lookup at every hit. `texel_direct_samples` > 0 (with an atlas and
  // exact direct light): gather hits read direct light cached per texel from that many samples.
  PhotonSecondary(PhotonMapSettings settings, bool exact_direct, float continue_factor = 0,
                  int continue_bounces = 1, float atlas_texel = 0, int texel_direct_samples = 0);
  std::string name() const override { return "photon"; }
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
               RayCounters& rays, bool include_emission) const override;
  const PhotonMap* map() const { return map_.get(); }
  const PhotonAtlas* atlas() const { return atlas_.get(); }
  void prefetch(const RayHit& hit) const override {
    if (atlas_) atlas_->prefetch(hit.triangle, hit.b1, hit.b2);
  }
  void report(Stats& stats) const override;

 private:
  // Outgoing radiance at `hit` without emission; `continued` hits of this gather ray were
  // continued before this one.
  Rgb reflected(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler, RayCounters& rays,
                int continued) const;

  PhotonMapSettings settings_;
  bool exact_direct_;  // direct light by light samples (per hit, or per texel), not from the map
  float continue_factor_;
  int continue_bounces_;
  float atlas_texel_;
  int texel_direct_samples_;
  std::unique_ptr<PhotonMap> map_;
  std::unique_ptr<PhotonAtlas> atlas_;
};

class PathSecondary final : public SecondaryRadiance {
 public:
  explicit PathSecondary(PathSettings settings) : settings_(settings) {}
  std::string name() const override { return "path"; }
  Rgb outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
               RayCounters& rays, bool include_emission) const override;

 private:
  PathSettings settings_;
};

}  // namespace nearfar
