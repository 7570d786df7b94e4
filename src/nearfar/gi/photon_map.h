// A global photon map with precomputed irradiance (Jensen 1996; Christensen 1999, "Faster Photon
// Map Global Illumination").
//
// Photons leave the lights in proportion to their power (Light::sample_emission), in batches
// until the requested number is stored (a sunlit room seen through a window stores only the
// few percent of photons that enter it, so a fixed emission count would be scene-dependent),
// bounce off
// diffuse surfaces with Russian roulette by albedo, and are stored at every diffuse hit after the
// first bounce (indirect only, for use with exact direct light), or at every hit (the map then
// carries direct light too). Irradiance is then estimated at a fraction of the photon positions
// from their k nearest photons, and a look-up returns the irradiance of the nearest such point
// with a compatible normal, with the radius r of that estimate: the distance over which the map
// blurs light there (the photon source continues gather hits nearer than a multiple of it;
// secondary_sources.h).
//
// The estimate: E = (sum of the powers of the photons whose normals agree, the k-th, which lies
// on the disc's edge, at half weight) / A, where A is the area of the surfaces within r that
// face the query's way (SurfaceAreaSamples), at most pi r^2; Jensen's estimate divides by pi r^2
// (`photon_area=disc`). Near an edge or a corner, where the disc leaves the surface, pi r^2 reads
// dark by the part it leaves: 43% on a plane's edge, a 64-ray gather on Sponza's shaded arcades
// 3.4% below the path reference (-0.8% with the covered area), a 300-photon Cornell box 3.5x
// the error (photon_map_test.cpp; docs/integrators.md, "Photon estimates over the surface they
// cover"). The k-th photon at full weight makes an open plane's estimate bright by about 0.6/k
// (1.2% at k = 50), at half weight by 0.2%.
//
// Deterministic: photon i is traced with its own Sobol sample index, chunks are concatenated in
// order, so the map does not depend on the thread count. Thread-safe for look-ups once built.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "nearfar/math/vec.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Scene;
class Stats;
class SurfaceAreaSamples;
class Params;

// What an estimate divides pi r^2 by, given the share of the disc the compatible surface covers
// (SurfaceAreaSamples's count over pi r^2) and the points an open disc holds at the level read:
// the share where it is clearly below 1, 1 where the count's noise could explain it, at least one
// point's worth (1 / open_disc_points). Exposed for its test.
float covered_share_factor(float share, float open_disc_points);

struct PhotonMapSettings {
  int64_t photons = 200000;      // photons to store; paths are emitted in batches until
                                 // this many are stored (or 20x as many paths were emitted).
                                 // A target, not a cap: the first batch, sized for one photon
                                 // per path, keeps all it stores (Veach Ajar: 597,721 for
                                 // 200,000; `photon_map.photons_stored` says how many), and
                                 // stopping at the target cost that scene quality
                                 // (docs/integrators.md, "A texel's second side cached, ...")
  int k = 50;                    // photons per irradiance estimate
  // Of stored photons that get a precomputed irradiance. Every one (1) rather than Christensen's
  // 1/8: with sparse estimates a gather hit reads the nearest compatible one, often several
  // photon spacings away, and near small objects that one lies elsewhere (the Breakfast Room's
  // table read 4.7% bright, a saucer 23x its reference; docs/integrators.md, "Gather hits").
  float precompute_fraction = 1.0f;
  // What an estimate divides its photons' power by: the area of the surfaces within r that face
  // its way (`surface`, from SurfaceAreaSamples) or pi r^2 (`disc`, Jensen's estimate).
  bool surface_area = true;
  // surface_area: area points in a disc of the median estimate radius (at most 8 per photon).
  // 64 cost 0.3-0.5 s less on the bench's scenes and leave Sponza's FLIP at 0.0755 against 0.0739
  // (the default scene 0.0396 / 0.0401, the dragon room 0.0396 / 0.0398).
  float area_points = 128;
  float last_weight = 0.5f;      // weight of the k-th photon, which lies on the disc's edge
  bool store_direct = false;     // also store first hits (the map carries direct light)
  int max_bounces = 64;
  uint64_t seed = 0;
};

PhotonMapSettings read_photon_map_settings(Params& params, const std::string& prefix,
                                           bool store_direct_default);
Json photon_map_settings_json(const PhotonMapSettings& settings);

struct Photon {
  Vec3f position;
  Vec3f normal;   // geometric normal on the side the photon arrived from
  Rgb power;      // W
};

// An irradiance estimate of the map: E (W/m^2) and the radius (scene units) of the k nearest
// photons it was computed from (0 when no photon was found).
struct PhotonEstimate {
  Rgb irradiance{0.0f};
  float radius = 0;
};

class PhotonMap {
 public:
  // Traces and indexes the photons, in parallel in the caller's task arena. `cancel` may be null.
  PhotonMap(const Scene& scene, const PhotonMapSettings& settings, const std::atomic<bool>* cancel);
  ~PhotonMap();

  // Irradiance (W/m^2) at p on the side of unit normal n, from the precomputed estimates, with
  // the radius of the estimate used.
  PhotonEstimate lookup(Vec3f p, Vec3f n) const;
  Rgb irradiance(Vec3f p, Vec3f n) const { return lookup(p, n).irradiance; }
  // The same estimate computed directly from the k nearest photons (slower; for tests and for
  // points with no compatible precomputed estimate).
  PhotonEstimate estimate_from_photons(Vec3f p, Vec3f n) const;
  // What the precompute stores for a photon at (p, n), computed by a plain search (it reads a
  // finer level of area points than estimate_from_photons; for tests).
  PhotonEstimate precompute_estimate_at(Vec3f p, Vec3f n) const;
  Rgb irradiance_from_photons(Vec3f p, Vec3f n) const { return estimate_from_photons(p, n).irradiance; }
  // The precomputed estimate in slot e (e < estimate_count(), slots in the estimate tree's leaf
  // order): where it was computed (a photon's position and normal) and its answer (for tests).
  Vec3f estimate_position(size_t e) const { return estimates_[e].position; }
  Vec3f estimate_normal(size_t e) const { return estimates_[e].normal; }
  PhotonEstimate precomputed_estimate(size_t e) const {
    return {estimates_[e].irradiance, estimates_[e].radius};
  }

  // The median radius of the precomputed estimates (0 without any): the scale over which the
  // map resolves light (gi/photon_atlas.h sizes its texels by it).
  float median_estimate_radius() const { return 0.5f * max_estimate_distance_; }
  size_t photon_count() const { return photons_.size(); }
  size_t estimate_count() const { return estimates_.size(); }
  size_t memory_bytes() const;
  void report(Stats& stats, const std::string& prefix) const;
  const PhotonMapSettings& settings() const { return settings_; }

 private:
  struct Estimate {
    Vec3f position, normal;
    Rgb irradiance;
    float radius;  // of the k nearest photons the irradiance came from
  };
  struct Trees;
  // estimate_from_photons with a first search bounded by squared distance bound2 (0: none).
  PhotonEstimate estimate_from_photons(Vec3f p, Vec3f n, float bound2) const;
  // A squared distance within which a point at squared distance d2 from estimate e has its k
  // nearest photons (a bound for estimate_within's first search).
  float photon_bound2(uint32_t e, float d2) const;
  // estimate_from_photons with a first search bounded by squared distance bound2 (0: none); the
  // covered area from at least `area_points` points in an open disc (SurfaceAreaSamples).
  PhotonEstimate estimate_within(Vec3f p, Vec3f n, float bound2, float area_points) const;
  PhotonMapSettings settings_;
  std::vector<Photon> photons_;
  std::vector<Estimate> estimates_;
  std::unique_ptr<Trees> trees_;
  std::unique_ptr<SurfaceAreaSamples> area_;  // surface_area only
  double trace_seconds_ = 0, build_seconds_ = 0, precompute_seconds_ = 0, area_seconds_ = 0;
  int64_t emitted_ = 0;
  float max_estimate_distance_ = 0;
};

}  // namespace nearfar
