// What one near piece adds to the near-field term (issue 14): its near light, pi L F, and the
// far-field irradiance it hides, pi sum_k F_k L_far(w_k) over the parts of its polygon
// (hidden_parts), either straight into the query's sums or, with the far
// field's cell budget, into the budget's cells (near_cell_budget.h). Used by NearField::evaluate
// for pieces, split pieces and hierarchy nodes taken as points.
#pragma once

#include <utility>
#include <vector>

#include "nearfar/integrators/radiance_cache/far_radiance.h"
#include "nearfar/integrators/radiance_cache/near_cell_budget.h"
#include "nearfar/math/form_factor.h"

namespace nearfar {

// (direction from the receiver, form factor) of each part of a split piece.
using PieceParts = std::vector<std::pair<Vec3f, float>>;

// A piece of form factor f above split_form_factor spans many of the far field's map cells (a
// cell is 0.2 sr; at a concave contact one piece can cover a quarter of the hemisphere), where the
// radiance towards its centroid alone would stand for all of them: its clipped polygon,
// projected onto the unit sphere about x, is cut into a fan from its centre, each fan triangle
// into four while its form factor exceeds a quarter of split_form_factor (at most three times),
// and each part is weighed by its own form factor towards its own centre (add_piece scales them
// to sum to f; on a panel 0.1 above the receiver over a two-valued map, 5% from a quadrature
// where the centroids are 11% off: near_field_test.cpp). Writes the parts in a fixed order;
// false for a smaller piece (or one whose parts vanish, or no polygon), which reads its
// centroid.
bool hidden_parts(Vec3f x, Vec3f n, const ClippedPolygon* polygon, float f, float split_form_factor,
                  PieceParts* parts);

// Adds a near piece seen from receiver (x, n): `light` is its pi L F, `w` the direction to its
// centroid, `polygon` its clipped polygon (null: a point, never split). Without `budget`, the
// light is added to *irradiance and, with a far field, what it hides to *hidden; with `budget`,
// both go into the budget's cells, part by part. `parts` is scratch.
void add_piece(const FarRadiance* far, Vec3f x, Vec3f n, const ClippedPolygon* polygon, float f, Vec3f w, Rgb light,
               float split_form_factor, PieceParts* parts, NearCellBudget* budget, Rgb* irradiance, Rgb* hidden);

}  // namespace nearfar
