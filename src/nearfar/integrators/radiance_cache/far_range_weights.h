// The range kernel of the far field's interpolation (`far_range_sigma`, settings.h): a record
// whose far field differs much from that of the records nearest to the query loses its weight.
//
// Why: the records' Gaussian weights (method.md 3.3) reach 3 cluster radii, so at a place where
// the far field changes over a short distance (a wall beside a picture that stands out of it, a
// room corner beside a window, the rim of a chair's shell) the records on the far side of the
// change bleed into the near side: a blur of the far field by the records' reach. Blending
// more widely made it worse (Breakfast Room, record_radius_scale 3 -> 4.5: FLIP against the path
// reference 0.0798 -> 0.0849), less widely traded it for record noise. So the weights keep their
// reach where the records agree and lose it where they do not, as a cross-bilateral filter does
// with the centre pixel: each covering record's weight is multiplied by exp(-d^2 / 2) with
//     d = (E_i - E_ref) / (sigma (E_i + E_ref) / 2),
// E_i the luminance of the irradiance record i's SH gives at the query's normal, E_ref the mean
// of the E_i weighted by (w_i / w_max)^kReferenceSharpness: about the nearest records' value (in
// the records' own metric), but continuous in the query point. sigma is a relative difference
// above a 2048-ray record's noise (whose Monte Carlo bound has a median of 7.5% on the Breakfast
// Room; its Sobol rays do better), so records that agree within noise keep most of their weights
// (at 5% apart, 0.986 of it at sigma 0.3): the kernel cuts at real changes, not at noise.
// Noisier records (fewer rays, harder light) widen it: sigma becomes
//     sqrt(sigma^2 + kNoiseWidth^2 (s_i^2 + s_ref^2)),
// s_i the record's relative standard error (FarFieldRecord::relative_error) and s_ref^2 the
// reference's mean of them, so that a difference of kNoiseWidth combined standard errors counts
// as little as one of sigma. Measured in docs/integrators.md ("The records' range kernel").
#pragma once

#include <utility>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_field.h"

namespace nearfar {

// The covering records with their (Gaussian) weights, as FarFieldIndex::radiance collects them.
using CoveringRecords = std::vector<std::pair<const FarFieldRecord*, float>>;

// The reference's sharpness. The nearest record's own value (the limit of a large power) jumps
// where the nearest record changes, and so did the weights: in the Breakfast Room's dark corner
// beside the window the records' cells showed as flat patches with edges. With the fourth power
// they do not, at the same FLIP (0.0777 / 0.0714 on the Breakfast Room / Sponza, the nearest
// record's value 0.0775 / 0.0713, the eighth power 0.0775 / 0.0713; docs/integrators.md).
inline constexpr float kReferenceSharpness = 4.0f;

// Standard errors of the records' difference that the kernel's width covers beside sigma. With
// 256 rays per record the fixed width cut at noise (Breakfast Room FLIP 0.0982 without the
// kernel, 0.1024 with it); with 2: 0.0985. At the default 2048 rays it costs 0.0777 -> 0.0780
// (Sponza 0.0714 -> 0.0715); sqrt 2 gave 0.0989 and 0.0778, 1 gave 0.0996 at 256 rays
// (docs/integrators.md).
inline constexpr float kNoiseWidth = 2.0f;

// Multiplies each weight by the range kernel above for a query of normal n; sigma <= 0 or fewer
// than two records: unchanged. |d| < 2 / sigma, so each weight keeps at least exp(-2 / sigma^2)
// of itself (2e-10 at 0.3): none vanishes, and the blend stays a convex combination.
// sigma is the width for noiseless records (relative_error 0), before the widening above.
void apply_range_weights(CoveringRecords* covering, Vec3f n, float sigma);

}  // namespace nearfar
