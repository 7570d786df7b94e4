// Checking and cleaning a triangle mesh before it is used for rendering.
#pragma once

#include <cstddef>

#include "nearfar/scene/mesh.h"
#include "nearfar/util/error.h"

namespace nearfar {

// What validate_mesh changed; the caller decides what to tell the user.
struct MeshValidation {
  size_t degenerate_removed = 0;   // triangles removed (repeated index or ~zero area)
  size_t zero_length_normals = 0;  // replaced by their faces' normals (clean_normals)
};

// Relative threshold for degenerate triangles: a triangle is removed when
// |cross(b - a, c - a)| (twice its area) <= kDegenerateRelativeArea * d^2, where d is the length
// of the diagonal of the bounding box of the referenced vertices. sqrt(1e-12) = 1e-6 is about
// 8 float ulps relative to d: a smaller triangle's shape is below the resolution of its float
// coordinates (its normal is noise), so removing it changes no visible geometry.
inline constexpr double kDegenerateRelativeArea = 1e-12;

// Validates `mesh` in place; `where` names it in messages. Throws Error (naming the vertex or
// triangle index) when:
//  - indices.size() is not a multiple of 3, or normals/uvs are neither empty nor one per position;
//  - a position, normal or uv is not finite, or a position is outside the coordinate bound of
//    scene/value_bounds.h (|x|, |y|, |z| <= 1e9);
//  - an index is >= positions.size();
//  - no triangle is left after removing degenerate ones ("no valid triangles").
// Otherwise removes degenerate triangles (keeping the order of the others), drops all normals if
// any is zero-length (a partial normal field is worse than none: the renderer then uses face
// normals everywhere), and normalises the rest. Vertices are never removed or reordered.
// Calling it again on its result removes nothing more (it re-normalises normals, at most an ulp).
MeshValidation validate_mesh(TriangleMesh& mesh, const SourceLocation& where);

}  // namespace nearfar
