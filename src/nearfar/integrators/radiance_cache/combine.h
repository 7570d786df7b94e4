// How the far and near fields make E_indirect (method.md 3.5).
#pragma once

#include "nearfar/integrators/radiance_cache/near_field.h"
#include "nearfar/integrators/radiance_cache/settings.h"

namespace nearfar {

// E_indirect from the far-field irradiance e_far (at the shading normal, >= 0) and the near term.
//   directional: E = max(0, E_far - hidden + sum pi L_t F_t v_t): each near piece removes the far
//                field in its own direction (near.hidden, which needs the far SH at evaluation);
//   scalar (Pixie): E = E_far max(1 - sum F, 0) + sum pi L_t F_t v_t: the pieces hide a
//                cosine-weighted share sum F of a uniform far field.
inline Rgb combine_far_and_near(NearCombine combine, Rgb e_far, const NearFieldContribution& near) {
  if (combine == NearCombine::kDirectional) return max(Rgb(0.0f), e_far - near.hidden + near.irradiance);
  return e_far * std::max(1.0f - near.sum_f, 0.0f) + near.irradiance;
}

}  // namespace nearfar
