// The range kernel of the far field's interpolation (`far_range_sigma`, settings.h): a record
// whose far field differs much from the nearest record's loses its weight at the query.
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
// E_i the luminance of the irradiance record i's SH gives at the query's normal, E_ref the same
// for the record of largest Gaussian weight (the nearest in the records' own metric). sigma is a
// relative difference, far above a 2048-ray record's noise (a few percent), so records that agree
// within noise keep their weights (at 5% apart, 0.986 of it at sigma 0.3): the kernel cuts at
// real changes, not at noise. Measured in docs/integrators.md ("The records' range kernel").
#pragma once

#include <utility>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_field.h"

namespace nearfar {

// The covering records with their (Gaussian) weights, as FarFieldIndex::radiance collects them.
using CoveringRecords = std::vector<std::pair<const FarFieldRecord*, float>>;

// Multiplies each weight by the range kernel above for a query of normal n; sigma <= 0 or fewer
// than two records: unchanged. The largest weight's record keeps its weight, so one stays > 0.
void apply_range_weights(CoveringRecords* covering, Vec3f n, float sigma);

}  // namespace nearfar
