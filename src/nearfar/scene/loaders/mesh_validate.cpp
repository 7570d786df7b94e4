#include "nearfar/scene/loaders/mesh_validate.h"

#include <cmath>
#include <cstdint>

#include "nearfar/scene/value_bounds.h"

namespace nearfar {
namespace {

bool finite(Vec2f v) { return std::isfinite(v.x) && std::isfinite(v.y); }

void check_shapes(const TriangleMesh& m, const SourceLocation& where) {
  if (m.indices.size() % 3 != 0)
    fail(where, "the mesh has ", m.indices.size(), " indices, not a multiple of 3");
  if (!m.normals.empty() && m.normals.size() != m.positions.size())
    fail(where, "the mesh has ", m.normals.size(), " normals for ", m.positions.size(), " positions");
  if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
    fail(where, "the mesh has ", m.uvs.size(), " uvs for ", m.positions.size(), " positions");
}

void check_finite(const TriangleMesh& m, const SourceLocation& where) {
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Vec3f p = m.positions[i];
    if (!is_finite(p)) fail(where, "vertex ", i, " has a non-finite position (", p.x, ", ", p.y, ", ", p.z, ")");
    const std::string problem = point_problem(p);
    if (!problem.empty()) fail(where, "vertex ", i, ": ", problem);
  }
  for (size_t i = 0; i < m.normals.size(); ++i) {
    const Vec3f n = m.normals[i];
    if (!is_finite(n)) fail(where, "vertex ", i, " has a non-finite normal (", n.x, ", ", n.y, ", ", n.z, ")");
  }
  for (size_t i = 0; i < m.uvs.size(); ++i) {
    const Vec2f t = m.uvs[i];
    if (!finite(t)) fail(where, "vertex ", i, " has a non-finite uv (", t.x, ", ", t.y, ")");
  }
}

// Checks the indices; returns the squared bbox diagonal of the referenced vertices.
double checked_scale_squared(const TriangleMesh& m, const SourceLocation& where) {
  Bounds3f bounds;
  for (size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= m.positions.size())
      fail(where, "triangle ", i / 3, " has vertex index ", m.indices[i], ", but the mesh has ",
           m.positions.size(), " vertices");
    bounds.extend(m.positions[m.indices[i]]);
  }
  if (bounds.empty()) return 0;
  const Vec3f d = bounds.diagonal();
  return double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z;
}

bool degenerate(const TriangleMesh& m, const uint32_t* t, double threshold) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3f& a = m.positions[t[0]];
  const Vec3f& b = m.positions[t[1]];
  const Vec3f& c = m.positions[t[2]];
  // Double precision: float edges of a sliver would lose the area being measured.
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
  const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
  const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
  return std::sqrt(cx * cx + cy * cy + cz * cz) <= threshold;
}

size_t remove_degenerate(TriangleMesh& m, double scale_squared) {
  const double threshold = kDegenerateRelativeArea * scale_squared;
  size_t kept = 0;
  const size_t count = m.triangle_count();
  for (size_t t = 0; t < count; ++t) {
    const uint32_t* tri = &m.indices[3 * t];
    if (degenerate(m, tri, threshold)) continue;
    if (kept != t)
      for (int k = 0; k < 3; ++k) m.indices[3 * kept + k] = tri[k];
    ++kept;
  }
  m.indices.resize(3 * kept);
  return count - kept;
}

// Returns the number of zero-length normals (then drops them all); normalises otherwise.
size_t clean_normals(TriangleMesh& m) {
  size_t zero = 0;
  for (const Vec3f& n : m.normals) zero += (n.x == 0 && n.y == 0 && n.z == 0) ? 1 : 0;
  if (zero > 0) {
    m.normals.clear();
    m.normals.shrink_to_fit();
    return zero;
  }
  for (Vec3f& n : m.normals) {  // double: tiny (even denormal) normals normalise fine
    const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
    n = Vec3f(float(n.x / len), float(n.y / len), float(n.z / len));
  }
  return 0;
}

}  // namespace

MeshValidation validate_mesh(TriangleMesh& mesh, const SourceLocation& where) {
  check_shapes(mesh, where);
  check_finite(mesh, where);
  const double scale_squared = checked_scale_squared(mesh, where);
  MeshValidation report;
  report.degenerate_removed = remove_degenerate(mesh, scale_squared);
  if (mesh.indices.empty())
    fail(where, "no valid triangles (", report.degenerate_removed, " degenerate removed)");
  report.zero_length_normals = clean_normals(mesh);
  return report;
}

}  // namespace nearfar
