#include "nearfar/scene/pbrt/pbrt_shapes.h"

#include <algorithm>
#include <cmath>

#include "nearfar/math/transform.h"
#include "nearfar/scene/value_bounds.h"

namespace nearfar::pbrt {
namespace {

constexpr float kDegrees = kPi / 180.0f;

// A float parameter that is a length (`positive`: a radius, in (0, 1e9]) or a coordinate (a height,
// z bounds: |x| <= 1e9), checked at its line by scene/value_bounds.h.
float checked_length(const ParamList& p, const char* name, float default_value, bool positive) {
  const float v = p.get_float(name, default_value);
  const std::string problem = positive ? length_problem(v) : coordinate_problem(v);
  if (!problem.empty()) {
    const Param* q = p.find_any(name);
    throw Error(q ? q->where : p.where(), concat(p.context(), ": \"", name, "\": ", problem));
  }
  return v;
}

std::vector<uint32_t> checked_indices(const ParamList& p, size_t vertex_count, size_t group,
                                      const char* shape) {
  const Param* param = p.find("indices", {"integer"});
  std::vector<uint32_t> out;
  if (!param) {
    if (vertex_count == group) {
      for (size_t i = 0; i < group; ++i) out.push_back(uint32_t(i));
      return out;
    }
    throw Error(p.where(), concat(p.context(), ": \"integer indices\" is required (", shape, " with ",
                                  vertex_count, " vertices)"));
  }
  if (param->numbers.size() % group)
    p.fail(*param, concat("expected a multiple of ", group, " indices, got ", param->numbers.size()));
  out.reserve(param->numbers.size());
  for (size_t i = 0; i < param->numbers.size(); ++i) {
    const double v = param->numbers[i];
    if (v < 0 || v >= double(vertex_count))
      p.fail(*param, concat("index ", int64_t(v), " (entry ", i, ") is outside [0, ", vertex_count, ")"));
    out.push_back(uint32_t(v));
  }
  return out;
}

std::vector<Vec3f> required_points(const ParamList& p) {
  std::vector<Vec3f> pos = p.get_vec3s("P", {"point3"});
  if (pos.empty()) throw Error(p.where(), concat(p.context(), ": \"point3 P\" is required"));
  return pos;
}

// Per-vertex attributes that pbrt drops with a warning when their count is wrong.
template <typename T>
void keep_if_matching(std::vector<T>& values, size_t vertex_count, const char* what, const ParamList& p,
                      ImportDiagnostics& diagnostics) {
  if (!values.empty() && values.size() != vertex_count) {
    diagnostics.add_warning(concat(p.where().str(), ": ", p.context(), ": ", values.size(), " ", what, " for ",
                                   vertex_count, " vertices; ignoring them"));
    values.clear();
  }
}

float clamp_phimax(const ParamList& p) {
  return std::clamp(p.get_float("phimax", 360.0f), 0.0f, 360.0f) * kDegrees;
}

// A (rows + 1) x (cols + 1) grid of vertices to triangles, counter-clockwise when
// (d/dcol) x (d/drow) is the front normal.
void grid_triangles(TriangleMesh& m, uint32_t base, int cols, int rows) {
  const uint32_t stride = uint32_t(cols + 1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const uint32_t a = base + uint32_t(r) * stride + uint32_t(c), b = a + 1, d = a + stride, e = d + 1;
      m.indices.insert(m.indices.end(), {a, b, e, a, e, d});
    }
}

}  // namespace

TriangleMesh make_trianglemesh(const ParamList& p, ImportDiagnostics& diagnostics) {
  TriangleMesh m;
  m.positions = required_points(p);
  m.indices = checked_indices(p, m.positions.size(), 3, "a triangle mesh");
  m.normals = p.get_vec3s("N", {"normal"});
  m.uvs = p.get_point2s(p.has("uv") ? "uv" : "st");
  keep_if_matching(m.normals, m.positions.size(), "normals \"N\"", p, diagnostics);
  keep_if_matching(m.uvs, m.positions.size(), "uvs", p, diagnostics);
  p.ignore({"S", "faceIndices"});  // tangents and face ids: no use in a diffuse renderer
  return m;
}

TriangleMesh make_bilinearmesh(const ParamList& p, ImportDiagnostics& diagnostics) {
  const std::vector<Vec3f> pos = required_points(p);
  const std::vector<uint32_t> idx = checked_indices(p, pos.size(), 4, "a bilinear mesh");
  std::vector<Vec3f> normals = p.get_vec3s("N", {"normal"});
  std::vector<Vec2f> uvs = p.get_point2s("uv");
  keep_if_matching(normals, pos.size(), "normals \"N\"", p, diagnostics);
  keep_if_matching(uvs, pos.size(), "uvs", p, diagnostics);
  p.ignore({"faceIndices"});
  if (p.has("emissionfilename")) {
    p.ignore({"emissionfilename"});
    diagnostics.add_warning(concat(p.where().str(), ": ", p.context(),
                                   ": \"emissionfilename\" (image emission) is not supported; the patch emits uniformly"));
  }
  TriangleMesh m;
  const bool has_n = !normals.empty();
  for (size_t q = 0; q < idx.size(); q += 4) {
    const uint32_t v[4] = {idx[q], idx[q + 1], idx[q + 2], idx[q + 3]};  // p00 p10 p01 p11
    const Vec3f p00 = pos[v[0]], p10 = pos[v[1]], p01 = pos[v[2]], p11 = pos[v[3]];
    const Vec2f default_uv[4] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    auto uv_of = [&](int k) { return uvs.empty() ? default_uv[k] : uvs[v[k]]; };
    // Planar when p11 lies in the plane of the other three (relative to the patch size).
    const Vec3f n = cross(p10 - p00, p01 - p00);
    const float size = std::max(length(p10 - p00), length(p01 - p00));
    const bool planar = length(n) > 0 && std::fabs(dot(p11 - p00, n / length(n))) <= 1e-5f * size;
    const int res = planar ? 1 : 8;
    const uint32_t base = uint32_t(m.positions.size());
    for (int j = 0; j <= res; ++j) {
      const float s = float(j) / float(res);  // v
      for (int i = 0; i <= res; ++i) {
        const float t = float(i) / float(res);  // u
        auto bilerp = [&](auto a, auto b, auto c, auto d) {
          return (a * (1 - t) + b * t) * (1 - s) + (c * (1 - t) + d * t) * s;
        };
        m.positions.push_back(bilerp(p00, p10, p01, p11));
        m.uvs.push_back(bilerp(uv_of(0), uv_of(1), uv_of(2), uv_of(3)));
        if (has_n) m.normals.push_back(bilerp(normals[v[0]], normals[v[1]], normals[v[2]], normals[v[3]]));
      }
    }
    // pbrt's normal is dp/du x dp/dv: u along a row (i), v across rows (j).
    grid_triangles(m, base, res, res);
  }
  return m;
}

TriangleMesh make_sphere(const ParamList& p) {
  const float radius = checked_length(p, "radius", 1.0f, true);
  float zmin = std::clamp(checked_length(p, "zmin", -radius, false), -radius, radius);
  float zmax = std::clamp(checked_length(p, "zmax", radius, false), -radius, radius);
  if (zmin > zmax) std::swap(zmin, zmax);
  const float phi_max = clamp_phimax(p);
  if (!(radius > 0)) throw Error(p.where(), concat(p.context(), ": radius must be > 0"));
  // pbrt-v4: theta from +z; v = (theta - theta_zmin) / (theta_zmax - theta_zmin).
  const float theta_zmin = std::acos(std::clamp(zmin / radius, -1.0f, 1.0f));
  const float theta_zmax = std::acos(std::clamp(zmax / radius, -1.0f, 1.0f));
  const int n_phi = std::max(3, int(std::ceil(64.0f * phi_max / (2 * kPi))));
  const int n_theta = std::max(2, int(std::ceil(32.0f * (theta_zmin - theta_zmax) / kPi)));
  TriangleMesh m;
  for (int j = 0; j <= n_theta; ++j) {
    const float v = float(j) / float(n_theta);
    const float theta = theta_zmin + v * (theta_zmax - theta_zmin);
    for (int i = 0; i <= n_phi; ++i) {
      const float u = float(i) / float(n_phi);
      const float phi = u * phi_max;
      // sin(theta) >= 0 on [0, pi]; float sin(pi) is -8.7e-8, which would leave slivers at the poles.
      const float st = std::max(0.0f, std::sin(theta));
      const Vec3f d(st * std::cos(phi), st * std::sin(phi), std::cos(theta));
      m.positions.push_back(d * radius);
      m.normals.push_back(d);
      m.uvs.push_back({u, v});
    }
  }
  // Rows run from z = zmin up to zmax: d/dphi x d/drow points outwards.
  grid_triangles(m, 0, n_phi, n_theta);
  return m;  // triangles at the poles are degenerate; validate_mesh removes them
}

TriangleMesh make_disk(const ParamList& p) {
  const float height = checked_length(p, "height", 0.0f, false);
  const float radius = checked_length(p, "radius", 1.0f, true);
  const float inner = std::max(0.0f, checked_length(p, "innerradius", 0.0f, false));
  const float phi_max = clamp_phimax(p);
  if (!(radius > inner)) throw Error(p.where(), concat(p.context(), ": radius must exceed innerradius"));
  const int n_phi = std::max(3, int(std::ceil(64.0f * phi_max / (2 * kPi))));
  TriangleMesh m;
  // Two rings, outer (row 0, v = 0) and inner (row 1, v = 1): v = (radius - r) / (radius - inner)
  // as in pbrt, whose dp/dv points inwards.
  for (int j = 0; j <= 1; ++j) {
    const float r = j == 0 ? radius : inner;
    for (int i = 0; i <= n_phi; ++i) {
      const float u = float(i) / float(n_phi), phi = u * phi_max;
      m.positions.push_back({r * std::cos(phi), r * std::sin(phi), height});
      m.normals.push_back({0, 0, 1});
      m.uvs.push_back({u, (radius - r) / (radius - inner)});
    }
  }
  // d/dphi x d/dv (inwards) = +z.
  grid_triangles(m, 0, n_phi, 1);
  return m;
}

TriangleMesh make_cylinder(const ParamList& p) {
  const float radius = checked_length(p, "radius", 1.0f, true);
  float zmin = checked_length(p, "zmin", -1.0f, false), zmax = checked_length(p, "zmax", 1.0f, false);
  if (zmin > zmax) std::swap(zmin, zmax);
  const float phi_max = clamp_phimax(p);
  if (!(radius > 0)) throw Error(p.where(), concat(p.context(), ": radius must be > 0"));
  const int n_phi = std::max(3, int(std::ceil(64.0f * phi_max / (2 * kPi))));
  TriangleMesh m;
  for (int j = 0; j <= 1; ++j) {
    const float z = j == 0 ? zmin : zmax;
    for (int i = 0; i <= n_phi; ++i) {
      const float u = float(i) / float(n_phi), phi = u * phi_max;
      m.positions.push_back({radius * std::cos(phi), radius * std::sin(phi), z});
      m.normals.push_back({std::cos(phi), std::sin(phi), 0});
      m.uvs.push_back({u, float(j)});
    }
  }
  // d/dphi x d/dz points outwards.
  grid_triangles(m, 0, n_phi, 1);
  return m;
}

void wind_to_normals(TriangleMesh& m) {
  if (m.normals.empty()) return;
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
    const Vec3f ng = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    const Vec3f ns = m.normals[a] + m.normals[b] + m.normals[c];
    if (dot(ng, ns) < 0) std::swap(m.indices[i + 1], m.indices[i + 2]);
  }
}

void reverse_winding(TriangleMesh& m) {
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) std::swap(m.indices[i + 1], m.indices[i + 2]);
}

double transformed_area(const TriangleMesh& m, const Transform& to_world) {
  double area = 0;
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const Vec3f a = to_world.point(m.positions[m.indices[i]]);
    const Vec3f b = to_world.point(m.positions[m.indices[i + 1]]);
    const Vec3f c = to_world.point(m.positions[m.indices[i + 2]]);
    area += 0.5 * double(length(cross(b - a, c - a)));
  }
  return area;
}

}  // namespace nearfar::pbrt
