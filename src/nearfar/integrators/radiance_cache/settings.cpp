#include "nearfar/integrators/radiance_cache/settings.h"

#include <algorithm>
#include <array>
#include <utility>

#include "nearfar/scene/scene.h"
#include "nearfar/util/params.h"

namespace nearfar {
namespace {

// An enum parameter: its names, in the order they are listed in errors.
template <typename E, size_t N>
using EnumNames = std::array<std::pair<const char*, E>, N>;

template <typename E, size_t N>
E read_enum(Params& p, const std::string& key, E fallback, const EnumNames<E, N>& names) {
  std::vector<std::string> choices;
  std::string fallback_name;
  for (const auto& [name, value] : names) {
    choices.push_back(name);
    if (value == fallback) fallback_name = name;
  }
  const std::string chosen = p.get_choice(key, fallback_name, choices);
  for (const auto& [name, value] : names)
    if (chosen == name) return value;
  return fallback;
}

template <typename E, size_t N>
const char* enum_name(E value, const EnumNames<E, N>& names) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return "?";
}

constexpr EnumNames<FarFit, 2> kFits{{{"least_squares", FarFit::kLeastSquares}, {"projection", FarFit::kProjection}}};
constexpr EnumNames<FarSampling, 2> kSamplings{{{"uniform", FarSampling::kUniform}, {"cosine", FarSampling::kCosine}}};
constexpr EnumNames<SplitRule, 2> kSplitRules{{{"and", SplitRule::kAnd}, {"or", SplitRule::kOr}}};
constexpr EnumNames<NearCombine, 2> kCombines{{{"scalar", NearCombine::kScalar}, {"directional", NearCombine::kDirectional}}};
constexpr EnumNames<FarInterpolation, 2> kFarInterpolations{
    {{"constant", FarInterpolation::kConstant}, {"linear", FarInterpolation::kLinear}}};
constexpr EnumNames<FarIrradiance, 2> kFarIrradiances{{{"sh", FarIrradiance::kSh}, {"map", FarIrradiance::kMap}}};
constexpr EnumNames<FarDirections, 2> kFarDirections{{{"sh", FarDirections::kSh}, {"map", FarDirections::kMap}}};
constexpr EnumNames<FarMapBlend, 2> kFarMapBlend{{{"records", FarMapBlend::kRecords}, {"cells", FarMapBlend::kCells}}};
constexpr EnumNames<NearVisibility, 3> kVisibilities{
    {{"assumed", NearVisibility::kAssumed}, {"raster", NearVisibility::kRaster}, {"rays", NearVisibility::kRays}}};
constexpr EnumNames<RadianceCacheView, 5> kViews{{{"full", RadianceCacheView::kFull},
                                                  {"far", RadianceCacheView::kFar},
                                                  {"near", RadianceCacheView::kNear},
                                                  {"sum_f", RadianceCacheView::kSumF},
                                                  {"records", RadianceCacheView::kRecords}}};

}  // namespace

NearFieldSettings read_near_field_settings(Params& p) {
  NearFieldSettings s;
  s.mode = read_enum(p, "near_visibility", s.mode, kVisibilities);
  s.resolution = p.get_int("near_resolution", s.resolution, 2, 256);
  s.reference_rays = p.get_int("near_reference_rays", s.reference_rays, 1, 1 << 20);
  s.max_solid_angle = p.get_float("near_solid_angle", s.max_solid_angle, 0.0f, 1.0f);
  s.piece_size_fraction = p.get_float("near_piece_size", s.piece_size_fraction, 0.0f, 1.0f);
  s.cluster_distance = p.get_float("near_cluster_distance", s.cluster_distance, 0.0f, 1000.0f);
  return s;
}

Json near_field_settings_json(const NearFieldSettings& s) {
  return Json{{"near_visibility", enum_name(s.mode, kVisibilities)},
              {"near_resolution", s.resolution},
              {"near_reference_rays", s.reference_rays},
              {"near_solid_angle", s.max_solid_angle},
              {"near_piece_size", s.piece_size_fraction},
              {"near_cluster_distance", s.cluster_distance}};
}

float resolve_alpha(const Scene& scene, float alpha, float alpha_fraction) {
  if (alpha > 0) return alpha;
  return std::max(1e-6f, alpha_fraction * length(scene.bounds().diagonal()));
}

RadianceCacheSettings read_radiance_cache_settings(Params& p) {
  RadianceCacheSettings s;
  s.alpha = p.get_float("alpha", s.alpha, 0.0f, 1e30f);
  s.alpha_fraction = p.get_float("alpha_fraction", s.alpha_fraction, 1e-5f, 1.0f);
  s.rays_per_record = p.get_int("rays_per_record", s.rays_per_record, 1, 1 << 20);
  s.far_tnear = p.get_float("far_tnear", s.far_tnear, 0.0f, 100.0f);
  s.far_fill = p.get_float("far_fill", s.far_fill, 0.0f, 100.0f);
  s.fit = read_enum(p, "fit", s.fit, kFits);
  s.far_sampling = read_enum(p, "far_sampling", s.far_sampling, kSamplings);
  s.far_gradients = p.get_bool("far_gradients", s.far_gradients);
  s.far_interpolation = read_enum(p, "far_interpolation", s.far_interpolation, kFarInterpolations);
  s.split_rule = read_enum(p, "split_rule", s.split_rule, kSplitRules);
  s.record_max_radius = p.get_float("record_max_radius", s.record_max_radius, 1.0f, 1000.0f);
  s.max_normal_spread_degrees = p.get_float("max_normal_spread", s.max_normal_spread_degrees, 0.0f, 180.0f);
  s.record_radius_scale = p.get_float("record_radius_scale", s.record_radius_scale, 0.1f, 100.0f);
  s.record_normal_power = p.get_float("record_normal_power", s.record_normal_power, 0.0f, 64.0f);
  s.far_range_sigma = p.get_float("far_range_sigma", s.far_range_sigma, 0.0f, 100.0f);
  s.combine = read_enum(p, "combine", s.combine, kCombines);
  s.far_irradiance = read_enum(p, "far_irradiance", s.far_irradiance, kFarIrradiances);
  s.far_directions = read_enum(p, "far_directions", s.far_directions, kFarDirections);
  s.far_map_resolution = p.get_int("far_map_resolution", s.far_map_resolution, 1, 256);
  s.far_map_blend = read_enum(p, "far_map_blend", s.far_map_blend, kFarMapBlend);
  // > 0: a cell no covering record saw takes the records' plain blend instead of 0 / 0.
  s.far_cell_prior = p.get_float("far_cell_prior", s.far_cell_prior, 1e-3f, 1e6f);
  s.near_cell_budget = p.get_bool("near_cell_budget", s.near_cell_budget);
  s.near_field = read_near_field_settings(p);
  // radiance_cache only (near_field_only subtracts no far field).
  s.near_field.split_form_factor = p.get_float("near_split_form_factor", s.near_field.split_form_factor, 0.0f, 1.0f);
  s.near_samples = p.get_int("near_samples", s.near_samples, 1, 4096);
  s.light_samples = p.get_int("light_samples", s.light_samples, 0, 4096);
  s.environment = read_environment_lighting(p, s.environment);
  s.reuse_per_pixel = p.get_bool("reuse_per_pixel", s.reuse_per_pixel);
  s.view = read_enum(p, "view", s.view, kViews);
  s.secondary = read_secondary_settings(p);
  return s;
}

Json radiance_cache_settings_json(const RadianceCacheSettings& s) {
  Json j{{"alpha", s.alpha},
         {"alpha_fraction", s.alpha_fraction},
         {"rays_per_record", s.rays_per_record},
         {"far_tnear", s.far_tnear},
         {"far_fill", s.far_fill},
         {"fit", enum_name(s.fit, kFits)},
         {"far_sampling", enum_name(s.far_sampling, kSamplings)},
         {"far_gradients", s.far_gradients},
         {"far_interpolation", enum_name(s.far_interpolation, kFarInterpolations)},
         {"split_rule", enum_name(s.split_rule, kSplitRules)},
         {"record_max_radius", s.record_max_radius},
         {"max_normal_spread", s.max_normal_spread_degrees},
         {"record_radius_scale", s.record_radius_scale},
         {"record_normal_power", s.record_normal_power},
         {"far_range_sigma", s.far_range_sigma},
         {"combine", enum_name(s.combine, kCombines)},
         {"far_irradiance", enum_name(s.far_irradiance, kFarIrradiances)},
         {"far_directions", enum_name(s.far_directions, kFarDirections)},
         {"far_map_resolution", s.far_map_resolution},
         {"far_map_blend", enum_name(s.far_map_blend, kFarMapBlend)},
         {"far_cell_prior", s.far_cell_prior},
         {"near_cell_budget", s.near_cell_budget},
         {"near_samples", s.near_samples},
         {"light_samples", s.light_samples},
         {"environment", environment_lighting_name(s.environment)},
         {"reuse_per_pixel", s.reuse_per_pixel},
         {"view", enum_name(s.view, kViews)}};
  j.update(near_field_settings_json(s.near_field));
  j["near_split_form_factor"] = s.near_field.split_form_factor;
  j.update(secondary_settings_json(s.secondary));
  return j;
}

}  // namespace nearfar
