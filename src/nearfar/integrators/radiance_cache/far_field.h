// The far field's build (method.md 3.1-3.2): the clusters of record_placement.h, split further
// while a cluster is larger than alpha and one of its rays hits nearer than its radius, each
// given a record: order-2 SH of the radiance its far-field rays saw. far_field_index.h looks
// them up.
//
// Record building runs in parallel and is deterministic: a cluster's rays are seeded by its
// smallest shading-point index, and records are sorted by that index at the end.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "nearfar/integrators/radiance_cache/record_placement.h"
#include "nearfar/integrators/radiance_cache/settings.h"
#include "nearfar/integrators/radiance_cache/far_gradient.h"
#include "nearfar/integrators/radiance_cache/far_radiance.h"
#include "nearfar/math/sh.h"

namespace nearfar {

class Scene;
class SecondaryRadiance;

struct FarFieldRecord {
  Vec3f position;     // cluster centroid P
  Vec3f normal;       // mean normal N (unit)
  float cluster_radius = 0;  // r = max |P_i - P|
  float radius = 0;          // influence radius R
  // The relative standard error of the record's irradiance, sd(L) / (sqrt(n) mean(L)) over the
  // luminance of its far-field rays (fills excluded; Monte Carlo's formula, so an upper bound for
  // its Sobol rays); 0 for a dark record. The range kernel widens by it (far_range_weights.h).
  float relative_error = 0;
  ShRgb radiance;            // far-field radiance, world-space SH
  ShGradient gradient;       // far_gradients: its translational gradient (far_gradient.h), else zero
  std::vector<Rgb> directions;  // far_directions = map: the directional map (far_radiance.h), else empty
  std::vector<float> coverage;  // far_map_blend = cells: the rays that saw the far field per map cell, else empty
  uint32_t first_point = 0;  // smallest shading-point index (the deterministic key)
  uint32_t point_count = 0;
};

struct FarFieldStats {
  uint64_t rays = 0;
  uint64_t aborted_clusters = 0;  // split because a ray hit nearer than the cluster radius
};

// Builds the records for `points`. alpha is the resolved near-field radius.
std::vector<FarFieldRecord> build_far_field(const Scene& scene, const SecondaryRadiance& source,
                                            const std::vector<ShadingPoint>& points,
                                            const RadianceCacheSettings& settings, float alpha,
                                            uint64_t seed, const std::atomic<bool>* cancel,
                                            FarFieldStats* stats);

// build_far_field in two steps, for a render that spreads the fits over processes (phases.h):
// the clusters that get a record fit, found by size and normal spread alone (no ray traced;
// `scene` and `source` are not read), sorted by their smallest shading-point index; then the
// records of any subset of them (clusters whose rays hit nearer than their radius are split
// further there, as in build_far_field). The records of all clusters, sorted by first_point, are
// exactly build_far_field's, however the clusters are grouped.
std::vector<std::vector<uint32_t>> cluster_shading_points(const Scene& scene, const SecondaryRadiance& source,
                                                          const std::vector<ShadingPoint>& points,
                                                          const RadianceCacheSettings& settings, float alpha);
std::vector<FarFieldRecord> build_far_field_records(const Scene& scene, const SecondaryRadiance& source,
                                                    const std::vector<ShadingPoint>& points,
                                                    const std::vector<std::vector<uint32_t>>& clusters,
                                                    const RadianceCacheSettings& settings, float alpha,
                                                    uint64_t seed, const std::atomic<bool>* cancel,
                                                    FarFieldStats* stats);

}  // namespace nearfar
