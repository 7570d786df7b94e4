#include "nearfar/integrators/radiance_cache/settings.h"

#include "nearfar/util/params.h"

namespace nearfar {

RadianceCacheSettings read_radiance_cache_settings(Params& p) {
  RadianceCacheSettings s;
  s.alpha = p.get_float("alpha", s.alpha, 0.0f, 1e30f);
  s.alpha_fraction = p.get_float("alpha_fraction", s.alpha_fraction, 1e-5f, 1.0f);
  s.rays_per_record = p.get_int("rays_per_record", s.rays_per_record, 1, 1 << 20);
  s.far_tnear = p.get_float("far_tnear", s.far_tnear, 0.0f, 100.0f);
  s.fit = p.get_choice("fit", s.fit, {"least_squares", "projection"});
  s.far_sampling = p.get_choice("far_sampling", s.far_sampling, {"uniform", "cosine"});
  s.split_rule = p.get_choice("split_rule", s.split_rule, {"and", "or"});
  s.max_normal_spread_degrees = p.get_float("max_normal_spread", s.max_normal_spread_degrees, 0.0f, 180.0f);
  s.record_radius_scale = p.get_float("record_radius_scale", s.record_radius_scale, 0.1f, 100.0f);
  s.combine = p.get_choice("combine", s.combine, {"scalar", "directional"});
  s.near_samples = p.get_int("near_samples", s.near_samples, 1, 4096);
  s.light_samples = p.get_int("light_samples", s.light_samples, 1, 4096);
  s.environment = read_environment_lighting(p, s.environment);
  s.reuse_per_pixel = p.get_bool("reuse_per_pixel", s.reuse_per_pixel);
  s.view = p.get_choice("view", s.view, {"full", "far", "near", "sum_f", "records"});
  s.secondary = read_secondary_settings(p);
  return s;
}

Json radiance_cache_settings_json(const RadianceCacheSettings& s) {
  Json j{{"alpha", s.alpha},           {"alpha_fraction", s.alpha_fraction},
         {"rays_per_record", s.rays_per_record}, {"far_tnear", s.far_tnear},
         {"fit", s.fit},               {"far_sampling", s.far_sampling},               {"split_rule", s.split_rule},
         {"max_normal_spread", s.max_normal_spread_degrees},
         {"record_radius_scale", s.record_radius_scale},
         {"combine", s.combine},       {"near_samples", s.near_samples}, {"light_samples", s.light_samples},
         {"environment", environment_lighting_name(s.environment)},
         {"reuse_per_pixel", s.reuse_per_pixel}, {"view", s.view}};
  j.update(secondary_settings_json(s.secondary));
  return j;
}

}  // namespace nearfar
