#include "nearfar/scene/loaders/mesh_validate.h"

#include <array>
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

// Normalises the normals; a zero-length one becomes the area-weighted mean of the geometric
// normals of the triangles that share its vertex (the smooth normal a modeller would have
// written), or, where those cancel, the first such triangle's own. Returns how many were zero.
// One bad normal in a mesh of a million (Sponza has one) must not shade all of it flat.
size_t clean_normals(TriangleMesh& m) {
  if (m.normals.empty()) return 0;
  std::vector<uint32_t> zero;
  for (uint32_t v = 0; v < m.normals.size(); ++v) {
    const Vec3f n = m.normals[v];
    if (n.x == 0 && n.y == 0 && n.z == 0) zero.push_back(v);
  }
  for (Vec3f& n : m.normals) {  // double: tiny (even denormal) normals normalise fine
    const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
    if (len > 0) n = Vec3f(float(n.x / len), float(n.y / len), float(n.z / len));
  }
  if (zero.empty()) return 0;
  std::vector<std::array<double, 3>> sum(m.normals.size(), {0, 0, 0});
  std::vector<std::array<double, 3>> first(m.normals.size(), {0, 0, 0});
  std::vector<bool> is_zero(m.normals.size(), false);
  for (uint32_t v : zero) is_zero[v] = true;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const uint32_t* tri = &m.indices[3 * t];
    if (!is_zero[tri[0]] && !is_zero[tri[1]] && !is_zero[tri[2]]) continue;
    const Vec3f a = m.positions[tri[0]], b = m.positions[tri[1]], c = m.positions[tri[2]];
    const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
    const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
    const std::array<double, 3> area_normal{uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = tri[k];
      if (!is_zero[v]) continue;
      if (first[v] == std::array<double, 3>{0, 0, 0}) first[v] = area_normal;
      for (int i = 0; i < 3; ++i) sum[v][i] += area_normal[i];
    }
  }
  for (uint32_t v : zero) {
    std::array<double, 3> n = sum[v];
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 1e-12 * std::sqrt(first[v][0] * first[v][0] + first[v][1] * first[v][1] + first[v][2] * first[v][2]))) {
      n = first[v];
      len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    // A vertex no triangle uses: any unit vector (nothing shades with it).
    m.normals[v] = len > 0 ? Vec3f(float(n[0] / len), float(n[1] / len), float(n[2] / len)) : Vec3f(0, 0, 1);
  }
  return zero.size();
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
