// pbrt-v4 shapes as triangle meshes in object space, with pbrt's orientation: the front face
// (counter-clockwise winding in nearfar) is the side of pbrt's surface normal before
// ReverseOrientation; quadrics are tessellated.
#pragma once

#include <string>
#include <vector>

#include "nearfar/math/transform.h"
#include "nearfar/scene/import_diagnostics.h"
#include "nearfar/scene/mesh.h"
#include "nearfar/scene/pbrt/pbrt_params.h"

namespace nearfar::pbrt {

// "trianglemesh": P (required), indices (optional for exactly 3 vertices), N, uv; S and
// faceIndices are accepted and unused. Throws Error at the parameter for bad counts or indices;
// mismatched N/uv counts are dropped with a warning added to `diagnostics` (as pbrt does).
TriangleMesh make_trianglemesh(const ParamList& p, ImportDiagnostics& diagnostics);
// "bilinearmesh": P, indices (4 per patch: p00 p10 p01 p11; optional for 4 vertices), N, uv.
// Planar patches become two triangles, others an 8 x 8 grid of the bilinear surface.
TriangleMesh make_bilinearmesh(const ParamList& p, ImportDiagnostics& diagnostics);
// "sphere" (radius, zmin, zmax, phimax), "disk" (height, radius, innerradius, phimax),
// "cylinder" (radius, zmin, zmax, phimax): uv as in pbrt-v4, smooth normals for the curved ones.
TriangleMesh make_sphere(const ParamList& p);
TriangleMesh make_disk(const ParamList& p);
TriangleMesh make_cylinder(const ParamList& p);

// Re-winds each triangle of a mesh with normals so that its counter-clockwise face is on the side
// of its vertex normals (pbrt-v4 faces the geometric normal towards the shading normal, which
// decides the emitting side of an area light).
void wind_to_normals(TriangleMesh& mesh);
// Reverses every triangle's winding (pbrt's ReverseOrientation).
void reverse_winding(TriangleMesh& mesh);
// The world-space area of `mesh` under `to_world` (positions only).
double transformed_area(const TriangleMesh& mesh, const Transform& to_world);

}  // namespace nearfar::pbrt
