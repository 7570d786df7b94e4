#include "nearfar/scene/pbrt/pbrt_lights.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "nearfar/image/image_io.h"
#include "nearfar/math/equal_area.h"
#include "nearfar/scene/pbrt/pbrt_spectrum_param.h"
#include "nearfar/scene/value_bounds.h"

namespace nearfar::pbrt {
namespace {

// The illuminance an upward (+z) facing patch receives from `map` in light space, for pbrt-v4's
// "illuminance" parameter of image infinite lights.
double upward_illuminance(const Image& map, bool equal_area) {
  double sum = 0;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const Vec2f uv((x + 0.5f) / map.width, (y + 0.5f) / map.height);
      Vec3f w;
      double dw;
      if (equal_area) {
        w = equal_area_square_to_sphere(uv);
        dw = 4 * kPi / (double(map.width) * map.height);
      } else {
        const float theta = uv.y * kPi, phi = uv.x * 2 * kPi;
        w = Vec3f(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        dw = 2 * kPi * kPi * std::sin(theta) / (double(map.width) * map.height);
      }
      if (w.z <= 0) continue;
      const Rgb c(map.at(x, y, 0), map.at(x, y, 1), map.at(x, y, 2));
      sum += luminance(c) * w.z * dw;
    }
  return sum;
}

// An image infinite light; a missing or unreadable map becomes a constant environment (warned).
EnvironmentDescription image_environment(const std::string& filename, float scale, float illuminance,
                                         const Transform& ctm, const SourceLocation& where, ImportContext& context) {
  EnvironmentDescription e;
  e.where = where;
  const auto path = context.resolve(filename, where.file);
  Image map;
  std::string problem;
  if (!std::filesystem::exists(path)) problem = "file not found";
  else if (!supported_image(path)) problem = "unsupported image format";
  else {
    try {
      map = read_image(path);
    } catch (const Error& ex) {
      problem = ex.what();
    }
  }
  if (!problem.empty()) {
    context.diagnostics.warn_at(where, concat("LightSource \"infinite\": environment map \"", filename, "\": ", problem,
                                              "; using a constant environment of radiance ", scale, " instead"));
    e.radiance = Rgb(scale);
    e.to_world = ctm;
    return e;
  }
  e.map = path;
  if (map.width == map.height) {
    // pbrt-v4's image infinite lights are equal-area octahedral maps in light space (+z up).
    e.mapping = EnvironmentDescription::Mapping::kEqualArea;
    e.to_world = ctm;
  } else {
    // pbrt-v4 rejects non-square maps; read it as pbrt-v3's latitude-longitude map (+z up,
    // u = phi / 2 pi with phi = atan2(y, x), v = theta / pi). nearfar's equirect frame is +y
    // up with phi = atan2(-z, x): map frame (x, y, z) -> light space (x, -z, y).
    e.mapping = EnvironmentDescription::Mapping::kEquirect;
    Mat4 m;
    m.m[0][0] = 1;
    m.m[1][2] = -1;
    m.m[2][1] = 1;
    m.m[3][3] = 1;
    Transform light_from_map;
    Transform::from_matrix(m, &light_from_map);
    e.to_world = ctm * light_from_map;
    context.diagnostics.approximate(
        "non-square environment maps (pbrt-v4 needs equal-area squares; read as pbrt-v3 latitude-longitude maps)",
        concat(filename, " (", map.width, "x", map.height, ")"));
  }
  if (illuminance > 0) {
    // pbrt-v4: scale so that an upward (+z) facing patch receives `illuminance` lux.
    const double sum = upward_illuminance(map, e.mapping == EnvironmentDescription::Mapping::kEqualArea);
    if (sum > 0) scale *= float(illuminance / sum);
  }
  e.radiance = Rgb(scale);
  check_radiometric(e.radiance, where, "LightSource \"infinite\": scale (times the map normalisation)");
  return e;
}

void add_infinite_light(const ParamList& p, const Transform& ctm, const SourceLocation& where, ParsedScene& scene,
                        ImportContext& context) {
  const float scale = p.get_float("scale", 1.0f);
  const float illuminance = p.get_float("illuminance", -1.0f);
  const std::string filename = p.get_string("filename", "");
  if (p.has("portal")) {
    p.ignore({"portal"});
    context.diagnostics.approximate("environment portals (the map is sampled without the portal)", where.str());
  }
  const bool has_L = p.has("L");
  if (has_L && !filename.empty()) throw Error(where, "LightSource \"infinite\": both \"L\" and \"filename\" are given");
  EnvironmentDescription e;
  if (filename.empty()) {
    e.where = where;
    e.radiance = light_spectrum(p, "L", context) * scale;
    if (illuminance > 0) e.radiance = e.radiance * (illuminance / kPi);
    check_radiometric(e.radiance, where, "LightSource \"infinite\": L times scale");
    e.to_world = ctm;
  } else {
    e = image_environment(filename, scale, illuminance, ctm, where, context);
  }
  if (scene.environment) {
    if (scene.environment->map.empty() && e.map.empty()) {
      scene.environment->radiance += e.radiance;  // two constant environments add up
    } else {
      context.diagnostics.approximate("more than one infinite light (only the first is kept)", where.str());
    }
  } else {
    scene.environment = e;
  }
}

}  // namespace

AreaLightState read_area_light(const std::string& type, const ParamList& p, const SourceLocation& where,
                               ImportContext& context) {
  if (type != "diffuse") throw Error(where, concat("AreaLightSource \"", type, "\": unknown type (pbrt-v4 has \"diffuse\")"));
  AreaLightState a;
  a.where = where;
  const std::string filename = p.get_string("filename", "");
  if (!filename.empty()) {
    if (p.has("L")) throw Error(where, "AreaLightSource: both \"L\" and \"filename\" are given");
    const auto path = context.resolve(filename, where.file);
    Rgb mean(1.0f);
    try {
      const Image im = read_image(path);
      double s[3] = {0, 0, 0};
      for (size_t i = 0; i < im.pixels.size(); ++i) s[i % 3] += im.pixels[i];
      const double n = double(im.width) * im.height;
      mean = Rgb(float(s[0] / n), float(s[1] / n), float(s[2] / n));
    } catch (const Error& e) {
      context.diagnostics.warn_at(where, concat("AreaLightSource: cannot read \"", filename, "\" (", e.what(), "); emitting L = 1"));
    }
    a.L = mean;
    context.diagnostics.approximate("image-textured area lights (their mean colour is emitted uniformly)", where.str());
  } else {
    a.L = light_spectrum(p, "L", context);
  }
  a.L = a.L * p.get_float("scale", 1.0f);
  check_radiometric(a.L, where, "AreaLightSource: L times scale");
  a.two_sided = p.get_bool("twosided", false);
  a.power = p.get_float("power", -1.0f);
  context.report_unused(p);
  return a;
}

void add_light_source(const std::string& type, const ParamList& p, const Transform& ctm, const SourceLocation& where,
                      ParsedScene& scene, ImportContext& context) {
  LightDescription l;
  l.where = where;
  if (type == "distant") {
    const Rgb L = light_spectrum(p, "L", context);
    const float scale = p.get_float("scale", 1.0f), illuminance = p.get_float("illuminance", -1.0f);
    const Vec3f from = p.get_point3("from", {0, 0, 0}), to = p.get_point3("to", {0, 0, 1});
    check_point(from, where, "LightSource \"distant\": \"from\"");
    check_point(to, where, "LightSource \"distant\": \"to\"");
    if (from == to) throw Error(where, "LightSource \"distant\": \"from\" and \"to\" coincide");
    const Vec3f travel = ctm.vector(to - from);
    check_direction(travel, where, "LightSource \"distant\": the direction (to - from, transformed)");
    l.type = LightDescription::Type::kDirectional;
    l.directional.direction = normalize(travel);
    // pbrt-v4: the light's spectrum is normalised to 1 nit (for rgb, only its illuminant), then
    // "illuminance" (lux) multiplies: the irradiance on a perpendicular plane is scale * L.
    l.directional.irradiance = L * scale * (illuminance > 0 ? illuminance : 1.0f);
    check_radiometric(l.directional.irradiance, where, "LightSource \"distant\": L times scale");
    scene.lights.push_back(l);
  } else if (type == "point") {
    const Rgb I = light_spectrum(p, "I", context);
    float scale = p.get_float("scale", 1.0f);
    const float power = p.get_float("power", -1.0f);
    if (power > 0) scale *= power / (4 * kPi);
    l.type = LightDescription::Type::kPoint;
    const Vec3f from = p.get_point3("from", {0, 0, 0});
    check_point(from, where, "LightSource \"point\": \"from\"");
    l.point.position = ctm.point(from);
    check_point(l.point.position, where, "LightSource \"point\": the position in world space");
    l.point.intensity = I * scale;
    check_radiometric(l.point.intensity, where, "LightSource \"point\": I times scale");
    scene.lights.push_back(l);
  } else if (type == "spot") {
    const Rgb I = light_spectrum(p, "I", context);
    float scale = p.get_float("scale", 1.0f);
    const float cone = p.get_float("coneangle", 30.0f), delta = p.get_float("conedeltaangle", 5.0f);
    if (!(cone > 0 && cone <= 180)) throw Error(where, concat("LightSource \"spot\": coneangle ", cone, " is outside (0, 180]"));
    const Vec3f from = p.get_point3("from", {0, 0, 0}), to = p.get_point3("to", {0, 0, 1});
    check_point(from, where, "LightSource \"spot\": \"from\"");
    check_point(to, where, "LightSource \"spot\": \"to\"");
    if (from == to) throw Error(where, "LightSource \"spot\": \"from\" and \"to\" coincide");
    const float power = p.get_float("power", -1.0f);
    const float cos_end = std::cos(cone * kPi / 180), cos_start = std::cos((cone - std::clamp(delta, 0.0f, cone)) * kPi / 180);
    if (power > 0) scale *= power / (2 * kPi * ((1 - cos_start) + (cos_start - cos_end) / 2));
    l.type = LightDescription::Type::kSpot;
    l.spot.position = ctm.point(from);
    check_point(l.spot.position, where, "LightSource \"spot\": the position in world space");
    const Vec3f axis = ctm.vector(to - from);
    check_direction(axis, where, "LightSource \"spot\": the direction (to - from, transformed)");
    l.spot.direction = normalize(axis);
    l.spot.intensity = I * scale;
    check_radiometric(l.spot.intensity, where, "LightSource \"spot\": I times scale");
    l.spot.cone_angle_degrees = cone;
    l.spot.cone_delta_degrees = std::clamp(delta, 0.0f, cone);
    scene.lights.push_back(l);
  } else if (type == "infinite") {
    add_infinite_light(p, ctm, where, scene, context);
  } else if (type == "goniometric" || type == "projection") {
    for (const Param& q : p.params()) q.used = true;
    context.diagnostics.approximate("goniometric and projection lights (skipped)",
                                    concat("LightSource \"", type, "\" at ", where.str()));
  } else {
    throw Error(where, concat("LightSource: unknown light type \"", type,
                              "\" (pbrt-v4 has distant, point, spot, infinite, goniometric, projection)"));
  }
  context.report_unused(p);
}

}  // namespace nearfar::pbrt
