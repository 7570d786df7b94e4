#include "nearfar/scene/value_bounds.h"

#include <algorithm>
#include <cmath>

namespace nearfar {
namespace {

double max_abs(Vec3f v) { return std::max({std::fabs(double(v.x)), std::fabs(double(v.y)), std::fabs(double(v.z))}); }

std::string triple(Vec3f v) { return concat("(", v.x, ", ", v.y, ", ", v.z, ")"); }

void checked(const std::string& problem, const SourceLocation& where, const std::string& what) {
  if (!problem.empty()) throw Error(where, what.empty() ? problem : concat(what, ": ", problem));
}

}  // namespace

std::string coordinate_problem(double x) {
  if (!std::isfinite(x)) return concat("coordinate ", x, " is not finite");
  if (std::fabs(x) > kMaxCoordinate)
    return concat("coordinate ", x, " is outside the supported extent [-", kMaxCoordinate, ", ", kMaxCoordinate,
                  "] (larger magnitudes overflow float arithmetic; see docs/scene-format.md)");
  return {};
}

std::string point_problem(Vec3f p) {
  if (!is_finite(p)) return concat("point ", triple(p), " is not finite");
  if (max_abs(p) > kMaxCoordinate)
    return concat("point ", triple(p), " is outside the supported extent |x|, |y|, |z| <= ", kMaxCoordinate,
                  " (larger magnitudes overflow float arithmetic; see docs/scene-format.md)");
  return {};
}

std::string direction_problem(Vec3f d) {
  if (!is_finite(d)) return concat("direction ", triple(d), " is not finite");
  const double m = max_abs(d);
  if (m == 0) return concat("direction ", triple(d), " has zero length");
  if (m < kMinDirectionComponent || m > kMaxDirectionComponent)
    return concat("direction ", triple(d), ": expected its largest |component| in [", kMinDirectionComponent, ", ",
                  kMaxDirectionComponent, "] (its squared length must be a normal float)");
  return {};
}

std::string length_problem(double r) {
  if (!std::isfinite(r) || !(r > 0) || r > kMaxCoordinate)
    return concat("length ", r, " is outside (0, ", kMaxCoordinate, "]");
  return {};
}

std::string radiometric_problem(double x) {
  if (!std::isfinite(x) || x < 0 || x > kMaxRadiometric)
    return concat("value ", x, " is outside [0, ", kMaxRadiometric, "]");
  return {};
}

std::string radiometric_problem(Rgb c) {
  for (int i = 0; i < 3; ++i)
    if (!radiometric_problem(double(c[i])).empty())
      return concat("colour ", triple(c), ": expected components in [0, ", kMaxRadiometric, "]");
  return {};
}

std::string image_values_problem(const Image& image) {
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const float v = image.pixels[i];
    if (!std::isfinite(v) || std::fabs(v) > kMaxRadiometric) {
      const size_t pixel = i / size_t(image.channels);
      return concat("pixel (", pixel % size_t(image.width), ", ", pixel / size_t(image.width), ") channel ",
                    i % size_t(image.channels), " has value ", v, "; expected finite values of magnitude <= ",
                    kMaxRadiometric);
    }
  }
  return {};
}

std::string transform_problem(const Transform& t) {
  const Transform inverse = t.inverse();
  for (const Mat4* m : {&t.matrix(), &inverse.matrix()})
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        const float e = m->m[r][c];
        if (!std::isfinite(e) || std::fabs(e) > kMaxTransformEntry)
          return concat(m == &t.matrix() ? "the matrix" : "the inverse matrix", " has entry ", e, " at row ", r,
                        ", column ", c, "; expected finite entries of magnitude <= ", kMaxTransformEntry,
                        " (a scale beyond 1e12 or below 1e-12, or a translation beyond 1e12)");
      }
  return {};
}

std::string camera_problem(const CameraDescription& c) {
  if (auto p = point_problem(c.origin); !p.empty()) return "origin: " + p;
  if (auto p = point_problem(c.target); !p.empty()) return "target: " + p;
  const Vec3f view = c.target - c.origin;
  if (view.x == 0 && view.y == 0 && view.z == 0) return "target: must differ from origin (the eye)";
  if (auto p = direction_problem(view); !p.empty()) return "target - origin (the view direction): " + p;
  if (auto p = direction_problem(c.up); !p.empty()) return "up: " + p;
  // The sine of the angle between up and the view, in double on unit vectors.
  const double vl = std::sqrt(double(view.x) * view.x + double(view.y) * view.y + double(view.z) * view.z);
  const double ul = std::sqrt(double(c.up.x) * c.up.x + double(c.up.y) * c.up.y + double(c.up.z) * c.up.z);
  const double vx = view.x / vl, vy = view.y / vl, vz = view.z / vl;
  const double ux = c.up.x / ul, uy = c.up.y / ul, uz = c.up.z / ul;
  const double cx = vy * uz - vz * uy, cy = vz * ux - vx * uz, cz = vx * uy - vy * ux;
  if (std::sqrt(cx * cx + cy * cy + cz * cz) < kMinUpSine)
    return concat("up: ", triple(c.up), " is parallel to the view direction ", triple(view));
  if (!(c.fov_y_degrees > 0 && c.fov_y_degrees < 180))
    return concat("fov: ", c.fov_y_degrees, " degrees is outside (0, 180)");
  if (c.width < 1 || c.height < 1 || c.width > kMaxImageSide || c.height > kMaxImageSide)
    return concat("resolution: ", c.width, "x", c.height, " is outside [1, ", kMaxImageSide, "] a side");
  return {};
}

void check_point(Vec3f p, const SourceLocation& where, const std::string& what) {
  checked(point_problem(p), where, what);
}
void check_direction(Vec3f d, const SourceLocation& where, const std::string& what) {
  checked(direction_problem(d), where, what);
}
void check_radiometric(Rgb c, const SourceLocation& where, const std::string& what) {
  checked(radiometric_problem(c), where, what);
}
void check_transform(const Transform& t, const SourceLocation& where, const std::string& what) {
  checked(transform_problem(t), where, what);
}
void check_camera(const CameraDescription& c, const SourceLocation& where, const std::string& what) {
  checked(camera_problem(c), where, what);
}

void check_scene_values(const SceneDescription& d) {
  const SourceLocation camera_where = d.camera.where.str().empty() ? SourceLocation{d.source} : d.camera.where;
  check_camera(d.camera, camera_where, "camera");
  for (const MaterialDescription& m : d.materials)
    check_radiometric(m.albedo, m.where, concat("material '", m.name, "': albedo"));
  for (const ShapeDescription& s : d.shapes) {
    check_transform(s.to_world, s.where, concat("shape '", s.name, "': transform"));
    check_radiometric(s.emission, s.where, concat("shape '", s.name, "': emission"));
  }
  for (const LightDescription& l : d.lights) {
    switch (l.type) {
      case LightDescription::Type::kDirectional:
        check_direction(l.directional.direction, l.where, "directional light: direction");
        check_radiometric(l.directional.irradiance, l.where, "directional light: irradiance");
        break;
      case LightDescription::Type::kPoint:
        check_point(l.point.position, l.where, "point light: position");
        check_radiometric(l.point.intensity, l.where, "point light: intensity");
        break;
      case LightDescription::Type::kSpot:
        check_point(l.spot.position, l.where, "spot light: position");
        check_direction(l.spot.direction, l.where, "spot light: direction");
        check_radiometric(l.spot.intensity, l.where, "spot light: intensity");
        break;
    }
  }
  if (d.environment) {
    check_radiometric(d.environment->radiance, d.environment->where, "environment: radiance");
    check_transform(d.environment->to_world, d.environment->where, "environment: transform");
  }
}

}  // namespace nearfar
