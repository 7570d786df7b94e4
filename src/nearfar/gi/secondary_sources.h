// The sources of radiance leaving a surface hit by a gather ray (secondary_radiance.h), selected
// by name:
//   photon - the photon map: Le + rho/pi * E_map, where E_map is indirect irradiance when direct
//            light is exact (`direct=exact`, one shadow ray per look-up, added) or all irradiance
//            when the map stores direct light too (`direct=photon`).
//   path   - a continued path (NEE + MIS, Russian roulette): final gathers then converge to `path`.
#pragma once

#include <memory>
#include <string>

#include "nearfar/gi/path_tracer.h"
#include "nearfar/gi/photon_map.h"
#include "nearfar/gi/secondary_radiance.h"

namespace nearfar {

class Params;

struct SecondarySettings {
  std::string source = "photon";  // photon | path
  std::string direct = "exact";   // exact | photon (photon source only)
  PhotonMapSettings photon;
  PathSettings path;
};

// Reads `secondary`, `direct`, the photon map's and the continued path's parameters.
SecondarySettings read_secondary_settings(Params& params);
Json secondary_settings_json(const SecondarySettings& settings);
std::unique_ptr<SecondaryRadiance> make_secondary(const SecondarySettings& settings);

class PhotonSecondary final : public SecondaryRadiance {
 public:
  PhotonSecondary(PhotonMapSettings settings, bool exact_direct);
  std::string name() const override { return "photon"; }
  void prepare(const Scene& scene, PrepareContext& context) override;
  Rgb outgoing(const SurfaceHit& hit, Vec3f wo, const Scene& scene, Sampler& sampler,
               RayCounters& rays, bool include_emission) const override;
  const PhotonMap* map() const { return map_.get(); }
  void report(Stats& stats) const override;

 private:
  PhotonMapSettings settings_;
  bool exact_direct_;
  std::unique_ptr<PhotonMap> map_;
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
