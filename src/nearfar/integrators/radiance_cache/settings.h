// Parameters of the radiance cache (method.md section 3), with their defaults.
//
//   alpha = 0 (auto)            near-field radius in scene units; 0 picks alpha_fraction times the
//                               bounding-box diagonal
//   alpha_fraction = 0.005      the automatic alpha, relative to the scene diagonal. 0.005 rather
//                               than 0.0075 (issue 14, measured on five scenes at 640x480):
//                               1.6-2x the records and 14-27% more time, FLIP against the path
//                               references 1-7% lower on every one (Breakfast Room 0.0897 ->
//                               0.0833); against path + OIDN at equal FLIP it gains on the
//                               Breakfast Room (1.5x -> 2.1x), the default scene (8.0x -> 8.8x)
//                               and the displaced floor, is about even on the dragon room and
//                               loses on Sponza (0.73x -> 0.63x) (docs/integrators.md)
//   rays_per_record = 2048      far-field rays per record
//   far_tnear = 0               far-field rays ignore hits nearer than far_tnear * alpha
//                               (0: Pixie, every hit; 1: the far field excludes the near field,
//                               so its rays pass through near walls and see what lies behind
//                               them, e.g. the sky outside a room, which the order-2 SH cannot
//                               then subtract cleanly: bright room corners; docs/integrators.md)
//   far_fill = 0.5              far-field rays that hit nearer than far_fill * alpha take the mean
//                               radiance of the record's other rays instead of their own: what
//                               they see, the near field supplies exactly, and left in the SH it
//                               is what the directional combination must subtract again through
//                               the SH's blur. Half of alpha leaves the other half for the
//                               distance from the record's points to the shading points that use
//                               it. 0: every ray keeps its hit (before). Own relMSE against the
//                               1024-ray gather, 320x240: default scene -5%, dragon room -6%,
//                               displaced floor -11% (docs/integrators.md)
//   fit = projection            SH fit: projection (Monte Carlo projection over the hemisphere)
//                               or least_squares (with antipodal zero dummies, as Pixie; it
//                               darkens the far field by 2-6%: far_field_test.cpp)
//   far_sampling = cosine       far-field ray directions over the hemisphere, stratified:
//                               cosine-weighted or uniform. The projection's weight 1/cos has a
//                               heavy tail at grazing angles, but cosine sampling puts the rays
//                               where the irradiance comes from: on the default scene it gave
//                               FLIP 0.048 vs 0.052 for uniform (relMSE 0.00205 vs 0.00210)
//   far_gradients = false       fit each record's translational SH gradient to its rays and
//                               extrapolate records to the query point (far_gradient.h)
//   far_interpolation = linear  how records are blended at a shading point: the Gaussian-weighted
//                               mean (constant, method.md 3.3) or that mean corrected to a local
//                               linear fit in the tangent plane (linear, far_interpolation.h),
//                               which removes the mean's bias at edges and borders, where every
//                               record lies on one side: dragon room 320x240, relMSE against the
//                               1024-ray gather 0.00038 -> 0.00033 (docs/integrators.md)
//   split_rule = or             split a cluster when r > alpha OR (and: AND, as Pixie) its
//                               normal spread exceeds max_normal_spread
//   record_max_radius = 2       clusters larger than this (times alpha) are split before any ray;
//                               between alpha and this, a cluster keeps one record unless a ray
//                               hits nearer than its radius (records sized by what they see).
//                               2 rather than 1: 40% of the far-field rays for 2% more relMSE
//                               (default scene, 640x480: FLIP 0.0500 vs 0.0476), the better
//                               trade against path + OIDN on every bench scene
//                               (docs/integrators.md)
//   max_normal_spread = 60      degrees
//   record_radius_scale = 3     influence radius R = scale * cluster radius
//   record_normal_power = 4     a record's Gaussian width R cos^p for a shading normal at cosine
//                               cos to the record's (p = 1 before): on curved surfaces a tilted
//                               point leans on the records that face as it does; smooth Sponza
//                               FLIP against path 0.0739 -> 0.0729 (docs/integrators.md)
//   far_range_sigma = 0.3       the interpolation's range kernel (far_range_weights.h): a covering
//                               record's weight times exp(-d^2 / 2), d its SH irradiance at the
//                               query's normal minus that of the records nearest to the query,
//                               over sigma times their mean, so that records across a change of
//                               the far field (a wall beside a picture, a corner beside a
//                               window) do not blur it; 0: off. FLIP against the path
//                               references, 640x480: Breakfast Room 0.0798 -> 0.0780, Sponza
//                               0.0724 -> 0.0715, the other three 0.2-0.3% lower, at no
//                               measurable cost; noisier records widen it (docs/integrators.md)
//   combine = directional       scalar (Pixie: E_far (1 - sum F) + sum pi L F) or directional
//                               (subtract each near triangle's own far-field radiance)
//   far_irradiance = map        the far-field irradiance at a shading point: each record's
//                               directional map of its rays (far_radiance.h), interpolated and
//                               integrated against the exact clamped cosine at the shading normal
//                               (map; far_irradiance.h), or the order-2 SH convolved with it
//                               (sh; Ramamoorthi-Hanrahan, method.md 3.3), whose kernel puts 9%
//                               of the zenith's weight at the horizon: FLIP against the path
//                               reference, 640x480, displaced floor 0.0539 -> 0.0484, dragon room
//                               0.0450 -> 0.0413, default scene unchanged (docs/integrators.md)
//   far_directions = map        what the directional combination subtracts towards a near piece:
//                               each record's directional map of its rays (map; far_radiance.h),
//                               or the far field's SH there (sh), whose value towards one
//                               direction is a blur over ~90 degrees. Map by default since
//                               far_irradiance keeps the maps anyway (relMSE 1-5% lower on the
//                               bench scenes at no measurable cost)
//   far_map_resolution = 8      cells per side of that map (equal-area octahedral, whole sphere)
//   far_map_blend = cells       how the records' maps are blended at a shading point: each cell
//                               by the record's weight times (the rays that saw the far field in
//                               that cell + far_cell_prior), so that a direction a record never
//                               saw (below its horizon, or filled near hits) comes from the
//                               records that did (cells; far_field_index.h), or every cell by the
//                               record's weight alone (records)
//   far_cell_prior = 1          rays: the weight of a record's cell beyond the rays that saw it
//   near_cell_budget = true     directional combination with the map: the near pieces' pi F,
//                               summed per map cell, may hide at most the cell's weight in the
//                               far irradiance, and stacked pieces share it (near_cell_budget.h):
//                               smooth Sponza own FLIP 0.0479 -> 0.0458 (docs/integrators.md)
//   near_visibility = assumed   how near pieces hide each other: assumed (Pixie: not at all),
//                               raster (a coverage buffer per query, nearest first;
//                               near_visibility.h) or rays (the reference: the near term with
//                               near_reference_rays rays against the pieces; slow)
//   near_resolution = 16        cells per side of the raster visibility buffer
//   near_reference_rays = 256   rays per query for near_visibility=rays
//   near_solid_angle = 0        > 0: a hierarchy over the pieces, and groups of pieces that
//                               subtend less than this (sr) drawn as one disk (near_hierarchy.h)
//   near_cluster_distance = 4   assumed visibility without disks: a group of pieces (a node of the
//                               hierarchy) at least this many of its radii away, wholly within
//                               alpha and above the tangent plane, which every piece faces,
//                               counts as one point, exact in the pieces' own cosines and
//                               radiances (near_field.h); 0: every piece on its own
//   near_piece_size = 0         > 0: pieces at most min(alpha, this x the scene diagonal) across,
//                               so that their radiance keeps its resolution at large alpha;
//                               0: alpha alone
//   near_split_form_factor = 0.02  a near piece of larger form factor hides the far field over
//                               its whole extent: its polygon, projected onto the unit sphere,
//                               is cut into parts (each at most a quarter of this, at most 4^3
//                               per fan triangle), each reading the far field towards itself;
//                               smaller pieces read it towards their centroid (near_piece_sum.h)
//   near_samples = 4            GI-solution samples averaged per near-field piece; fewer, in
//                               proportion to the area, for a piece (or a hierarchy leaf, which
//                               then shares one radiance) smaller than (0.001 x the scene
//                               diagonal)^2 (near_field.h, kFullSampleLengthFraction)
//   light_samples = 0           light samples per camera sample for the direct light at the
//                               shading point (delta lights once each, exactly:
//                               emitted_and_direct); 0: 32 a pixel over its samples, 1 to 8 each
//                               (8 up to 4 spp, 2 at 16: resolve_light_samples)
//   environment = gather        the sky is read by the far-field rays that escape (method.md 3.2:
//                               "a miss: the environment") and hidden by near pieces like the
//                               rest of the far field; `direct`: sampled at every camera sample
//   reuse_per_pixel = true      evaluate E_indirect once per pixel (at its first sample) and
//                               reuse it for the pixel's other samples that land within the
//                               pixel's footprint on a surface facing the same way (the footprint
//                               stretched along a slanted surface: pixel_reuse.h)
//   view = full                 full | far | near | sum_f | records (debug views)
//   secondary, direct, photons, photon_k, ... as for `gather`
#pragma once

#include "nearfar/gi/secondary_sources.h"
#include "nearfar/integrators/gather.h"
#include "nearfar/integrators/radiance_cache/near_field.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Params;
class Scene;

enum class FarFit { kProjection, kLeastSquares };
enum class FarSampling { kCosine, kUniform };
enum class SplitRule { kOr, kAnd };
enum class NearCombine { kScalar, kDirectional };
enum class FarDirections { kSh, kMap };
enum class FarMapBlend { kRecords, kCells };
enum class FarIrradiance { kSh, kMap };
enum class FarInterpolation { kConstant, kLinear };
enum class RadianceCacheView { kFull, kFar, kNear, kSumF, kRecords };

struct RadianceCacheSettings {
  float alpha = 0;
  float alpha_fraction = 0.005f;
  int rays_per_record = 2048;
  float far_tnear = 0.0f;
  float far_fill = 0.5f;
  FarFit fit = FarFit::kProjection;
  FarSampling far_sampling = FarSampling::kCosine;
  bool far_gradients = false;
  FarInterpolation far_interpolation = FarInterpolation::kLinear;
  SplitRule split_rule = SplitRule::kOr;
  float record_max_radius = 2;
  float max_normal_spread_degrees = 60;
  float record_radius_scale = 3;
  float record_normal_power = 4;
  float far_range_sigma = 0.3f;
  NearCombine combine = NearCombine::kDirectional;
  FarIrradiance far_irradiance = FarIrradiance::kMap;
  FarDirections far_directions = FarDirections::kMap;
  int far_map_resolution = 8;
  FarMapBlend far_map_blend = FarMapBlend::kCells;
  float far_cell_prior = 1;
  bool near_cell_budget = true;
  NearFieldSettings near_field;
  int near_samples = 4;
  int light_samples = 0;  // 0: kLightSamplesPerPixel over the spp (resolve_light_samples)
  EnvironmentLighting environment = EnvironmentLighting::kGather;
  bool reuse_per_pixel = true;
  RadianceCacheView view = RadianceCacheView::kFull;
  SecondarySettings secondary;
};

RadianceCacheSettings read_radiance_cache_settings(Params& params);

// Whether the records keep a directional map of their rays (far_irradiance or far_directions map).
inline bool records_keep_maps(const RadianceCacheSettings& s) {
  return s.far_irradiance == FarIrradiance::kMap || s.far_directions == FarDirections::kMap;
}

// Whether the records keep, beside their maps, the rays that saw each cell (far_map_blend cells).
inline bool records_keep_coverage(const RadianceCacheSettings& s) {
  return records_keep_maps(s) && s.far_map_blend == FarMapBlend::kCells;
}

// The resolved alpha: `alpha` when > 0, else alpha_fraction times the scene's diagonal.
float resolve_alpha(const Scene& scene, float alpha, float alpha_fraction);
Json radiance_cache_settings_json(const RadianceCacheSettings& settings);

// The near-field parameters that near_field_only shares: near_visibility, near_resolution,
// near_reference_rays, near_solid_angle.
NearFieldSettings read_near_field_settings(Params& params);
Json near_field_settings_json(const NearFieldSettings& settings);

}  // namespace nearfar
