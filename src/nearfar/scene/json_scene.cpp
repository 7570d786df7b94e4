#include "nearfar/scene/json_scene.h"

#include <cmath>
#include <map>

#include "nearfar/scene/loaders/mesh_loader.h"
#include "nearfar/scene/loaders/mesh_validate.h"
#include "nearfar/scene/procedural_shapes.h"
#include "nearfar/scene/value_bounds.h"
#include "nearfar/util/file.h"
#include "nearfar/util/params.h"

namespace nearfar {
namespace {

// Fails at `key` when a value_bounds check found a problem.
void check(const Params& p, const std::string& key, const std::string& problem) {
  if (!problem.empty()) p.fail_at(key, problem);
}

struct Parser {
  std::string file;
  std::filesystem::path base_dir;
  SceneDescription scene;
  std::map<std::string, int> material_ids;

  void camera(Params p) {
    CameraDescription& c = scene.camera;
    c.where = p.where();
    c.origin = p.require_vec3("origin");
    c.target = p.require_vec3("target");
    c.up = p.get_vec3("up", c.up);
    c.fov_y_degrees = p.get_float("fov", c.fov_y_degrees, 1e-3f, 179.0f);
    if (p.has("resolution")) {
      auto r = p.get_floats("resolution", 2);
      if (r[0] < 1 || r[1] < 1 || r[0] > 16384 || r[1] > 16384 || r[0] != int(r[0]) || r[1] != int(r[1]))
        p.fail_at("resolution", "expected two integers in [1, 16384]");
      c.width = int(r[0]);
      c.height = int(r[1]);
    } else {
      p.get_floats("resolution");  // record the key as known for hints
    }
    check(p, "origin", point_problem(c.origin));
    check(p, "target", point_problem(c.target));
    check(p, "up", direction_problem(c.up));
    // What is left: eye == target, a degenerate view direction, up parallel to it.
    const std::string problem = camera_problem(c);
    check(p, problem.rfind("up", 0) == 0 ? "up" : "target", problem);
    p.check_unused();
  }

  MaterialDescription material(Params p, const std::string& name) {
    MaterialDescription m;
    m.name = name;
    m.where = p.where();
    m.albedo = p.get_rgb("albedo", m.albedo);
    check(p, "albedo", radiometric_problem(m.albedo));
    const std::string texture = p.get_string("albedo_texture", "");
    if (!texture.empty()) {
      m.albedo_texture = resolve_path(base_dir, texture);
      if (!p.has("albedo")) m.albedo = Rgb(1.0f);
      if (!std::filesystem::exists(m.albedo_texture))
        p.fail_at("albedo_texture", concat("texture file not found: ", m.albedo_texture.string()));
    }
    if (max_component(m.albedo) > 1.0f)
      scene.warnings.push_back(concat(p.where().str(), ": albedo above 1 makes energy"));
    p.check_unused();
    return m;
  }

  void materials(const Json& object) {
    Params p(object, file, "materials");
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (it.key() == kLinesKey || it.key() == kObjectLineKey) continue;
      auto child = p.child(it.key());
      material_ids[it.key()] = int(scene.materials.size());
      scene.materials.push_back(material(*child, it.key()));
    }
  }

  Transform transform_step(Params p) {
    Transform t;
    if (p.has("matrix")) {
      auto m = p.get_floats("matrix", 16);
      Mat4 mat;
      for (int i = 0; i < 16; ++i) mat.m[i / 4][i % 4] = m[i];
      if (!Transform::from_matrix(mat, &t)) p.fail_at("matrix", "matrix is singular");
    } else {
      p.get_floats("matrix");
    }
    if (p.has("scale")) {
      const Json& s = *p.get_json("scale");
      Vec3f v = s.is_number() ? Vec3f(s.get<float>()) : p.get_vec3("scale", {});
      if (v.x == 0 || v.y == 0 || v.z == 0) p.fail_at("scale", "scale factors must be non-zero");
      t = Transform::scale(v) * t;
    } else {
      p.get_json("scale");
    }
    if (p.has("rotate")) {
      auto r = p.get_floats("rotate", 4);
      Vec3f axis{r[1], r[2], r[3]};
      if (const std::string problem = direction_problem(axis); !problem.empty())
        p.fail_at("rotate", concat("expected [degrees, axis_x, axis_y, axis_z] with a valid axis: ", problem));
      t = Transform::rotate(r[0], axis) * t;
    } else {
      p.get_floats("rotate");
    }
    if (p.has("translate")) {
      const Vec3f v = p.get_vec3("translate", {});
      check(p, "translate", point_problem(v));
      t = Transform::translate(v) * t;
    } else {
      p.get_vec3("translate", {});
    }
    p.check_unused();
    if (const std::string problem = transform_problem(t); !problem.empty())
      throw Error(p.where(), concat(p.context(), ": ", problem));
    return t;
  }

  // An object {matrix | scale, rotate, translate} (applied scale, then rotate, then translate),
  // or an array of such objects applied first to last.
  Transform transform(const Json& value, const SourceLocation& where) {
    if (value.is_object()) return transform_step(Params(value, file, "transform"));
    if (!value.is_array()) throw Error(where, "transform: expected an object or an array of objects");
    Transform t;
    for (const auto& step : value) t = transform_step(Params(step, file, "transform")) * t;
    if (const std::string problem = transform_problem(t); !problem.empty())
      throw Error(where, concat("transform (the steps combined): ", problem));
    return t;
  }

  void warn_about(const MeshValidation& report, const std::string& name, const SourceLocation& where) {
    if (report.degenerate_removed > 0)
      scene.warnings.push_back(concat(where.str(), ": ", name, ": removed ", report.degenerate_removed,
                                      " degenerate triangle(s)"));
    if (report.zero_length_normals > 0)
      scene.warnings.push_back(concat(where.str(), ": ", name, ": ", report.zero_length_normals,
                                      " zero-length normal(s), replaced by the normals of the triangles that share them"));
  }

  TriangleMesh inline_mesh(Params& p) {
    TriangleMesh m;
    auto positions = p.get_floats("positions");
    if (positions.empty() || positions.size() % 3) p.fail_at("positions", "expected a non-empty flat array of x, y, z triples");
    for (size_t i = 0; i < positions.size(); i += 3) {
      m.positions.push_back({positions[i], positions[i + 1], positions[i + 2]});
      if (const std::string problem = point_problem(m.positions.back()); !problem.empty())
        p.fail_at("positions", concat("vertex ", i / 3, ": ", problem));
    }
    m.indices = p.get_indices("indices");
    if (m.indices.empty()) p.fail_at("indices", "expected a flat array of vertex indices, three per triangle");
    auto normals = p.get_floats("normals");
    if (!normals.empty()) {
      if (normals.size() != positions.size()) p.fail_at("normals", "expected one normal per position");
      for (size_t i = 0; i < normals.size(); i += 3) m.normals.push_back({normals[i], normals[i + 1], normals[i + 2]});
    }
    auto uvs = p.get_floats("uvs");
    if (!uvs.empty()) {
      if (uvs.size() / 2 != positions.size() / 3 || uvs.size() % 2) p.fail_at("uvs", "expected one u, v pair per position");
      for (size_t i = 0; i < uvs.size(); i += 2) m.uvs.push_back({uvs[i], uvs[i + 1]});
    }
    return m;
  }

  void shape(Params p, size_t index) {
    ShapeDescription s;
    s.where = p.where();
    const std::string type = p.get_choice("type", "mesh", {"mesh", "triangles", "rectangle", "box", "sphere", "disk"});
    s.name = p.get_string("name", concat(type, "#", index));
    if (type == "mesh") {
      const std::string f = p.require_string("file");
      const auto path = resolve_path(base_dir, f);
      try {
        MeshValidation report;
        s.mesh = load_mesh(path, &report);
        warn_about(report, s.name, p.where("file"));
      } catch (const Error& e) {
        throw Error(p.where("file"), concat("cannot load mesh: ", e.what()));
      }
    } else if (type == "triangles") {
      s.mesh = inline_mesh(p);
    } else if (type == "rectangle") {
      s.mesh = make_rectangle();
    } else if (type == "box") {
      s.mesh = make_box(p.get_bool("inward", false));
    } else if (type == "sphere") {
      s.mesh = make_sphere(p.get_int("subdivisions", 4, 0, 8), p.get_bool("inward", false));
      const float radius = p.get_float("radius", 1.0f);
      check(p, "radius", length_problem(radius));
      const Vec3f center = p.get_vec3("center", {0, 0, 0});
      check(p, "center", point_problem(center));
      for (auto& v : s.mesh.positions) v = center + v * radius;
    } else if (type == "disk") {
      s.mesh = make_disk(p.get_int("segments", 64, 3, 1 << 16));
    }
    if (type != "mesh") warn_about(validate_mesh(s.mesh, p.where("type")), s.name, p.where());
    if (const Json* t = p.get_json("transform")) s.to_world = transform(*t, p.where("transform"));
    if (const Json* m = p.get_json("material")) {
      if (m->is_string()) {
        auto it = material_ids.find(m->get<std::string>());
        if (it == material_ids.end()) {
          std::set<std::string> names;
          for (const auto& [k, v] : material_ids) names.insert(k);
          const std::string hint = closest_match(m->get<std::string>(), names);
          p.fail_at("material", concat("unknown material '", m->get<std::string>(), "'",
                                       hint.empty() ? "" : concat(" (did you mean '", hint, "'?)")));
        }
        s.material = it->second;
      } else if (m->is_object()) {
        s.material = int(scene.materials.size());
        scene.materials.push_back(material(Params(*m, file, "material"), s.name));
      } else {
        p.fail_at("material", "expected a material name or an inline material object");
      }
    }
    s.emission = p.get_rgb("emission", s.emission);
    check(p, "emission", radiometric_problem(s.emission));
    s.two_sided_emission = p.get_bool("two_sided", false);
    p.check_unused();
    scene.shapes.push_back(std::move(s));
  }

  void light(Params p) {
    LightDescription l;
    l.where = p.where();
    const std::string type = p.get_choice("type", "", {"directional", "point", "spot"});
    if (type == "directional") {
      l.type = LightDescription::Type::kDirectional;
      l.directional.direction = p.require_vec3("direction");
      check(p, "direction", direction_problem(l.directional.direction));
      l.directional.irradiance = p.get_rgb("irradiance", l.directional.irradiance);
      check(p, "irradiance", radiometric_problem(l.directional.irradiance));
      l.directional.angular_diameter_degrees = p.get_float("angular_diameter", 0.0f, 0.0f, 90.0f);
    } else if (type == "spot") {
      l.type = LightDescription::Type::kSpot;
      SpotLightDescription& spot = l.spot;
      spot.position = p.require_vec3("position");
      check(p, "position", point_problem(spot.position));
      spot.direction = p.require_vec3("direction");
      check(p, "direction", direction_problem(spot.direction));
      spot.intensity = p.get_rgb("intensity", spot.intensity);
      check(p, "intensity", radiometric_problem(spot.intensity));
      spot.cone_angle_degrees = p.get_float("cone_angle", spot.cone_angle_degrees, 1e-3f, 180.0f);
      spot.cone_delta_degrees = p.get_float("cone_delta", spot.cone_delta_degrees, 0.0f, 180.0f);
      if (spot.cone_delta_degrees > spot.cone_angle_degrees)
        p.fail_at("cone_delta", "must not exceed cone_angle");
    } else {
      l.type = LightDescription::Type::kPoint;
      l.point.position = p.require_vec3("position");
      check(p, "position", point_problem(l.point.position));
      l.point.intensity = p.get_rgb("intensity", l.point.intensity);
      check(p, "intensity", radiometric_problem(l.point.intensity));
    }
    p.check_unused();
    scene.lights.push_back(l);
  }

  void environment(Params p) {
    EnvironmentDescription e;
    e.where = p.where();
    const std::string map = p.get_string("file", "");
    e.radiance = p.get_rgb("radiance", map.empty() ? Rgb(1.0f) : Rgb(1.0f));
    e.radiance = e.radiance * p.get_float("scale", 1.0f, 0.0f, kMaxRadiometric);
    check(p, "radiance", radiometric_problem(e.radiance));
    if (!map.empty()) {
      e.map = resolve_path(base_dir, map);
      if (!std::filesystem::exists(e.map)) p.fail_at("file", concat("environment map not found: ", e.map.string()));
    }
    if (p.get_choice("mapping", "equirect", {"equirect", "equal_area"}) == "equal_area")
      e.mapping = EnvironmentDescription::Mapping::kEqualArea;
    if (const Json* t = p.get_json("transform")) e.to_world = transform(*t, p.where("transform"));
    p.check_unused();
    scene.environment = e;
  }

  void render(Params p) {
    scene.render.spp = p.get_int("spp", scene.render.spp, 1, 1 << 20);
    scene.render.integrator = p.get_string("integrator", scene.render.integrator);
    if (p.has("crop")) {
      const std::vector<float> c = p.get_floats("crop", 4);
      for (float v : c)
        if (!(v >= 0 && v <= kMaxImageSide) || v != std::floor(v))  // range first: int(v) of 1e30 is undefined
          p.fail_at("crop", "expected four integers x0, y0, x1, y1 in [0, 16384]");
      if (!(c[0] < c[2] && c[1] < c[3])) p.fail_at("crop", "expected x0 < x1 and y0 < y1 (x1, y1 exclusive)");
      scene.render.crop = std::array<int, 4>{int(c[0]), int(c[1]), int(c[2]), int(c[3])};
    } else {
      p.get_floats("crop");
    }
    if (p.has("max_depth")) scene.render.max_depth = p.get_int("max_depth", 0, 0, 1 << 16);
    else p.get_json("max_depth");
    if (auto f = p.child("filter")) {
      FilterDescription d;
      d.type = PixelFilter::parse_type(f->get_choice("type", "box", {"box", "tent", "gaussian", "mitchell", "lanczos"}));
      d.radius = f->get_float("radius", d.radius, 1e-3f, 16.0f);
      d.sigma = f->get_float("sigma", 0.0f, 0.0f, 1e3f);
      f->check_unused();
      scene.render.filter = d;
    }
    p.check_unused();
  }

  void root(const Json& json) {
    Params p(json, file, "scene");
    if (auto m = p.child("materials")) materials(m->json());
    if (auto c = p.child("camera")) camera(*c);
    else throw Error(p.where(), "scene: a 'camera' object is required");
    if (const Json* shapes = p.get_json("shapes")) {
      if (!shapes->is_array()) p.fail_at("shapes", "expected an array of shape objects");
      for (size_t i = 0; i < shapes->size(); ++i) shape(Params((*shapes)[i], file, concat("shapes[", i, "]")), i);
    }
    if (const Json* lights = p.get_json("lights")) {
      if (!lights->is_array()) p.fail_at("lights", "expected an array of light objects");
      for (size_t i = 0; i < lights->size(); ++i) light(Params((*lights)[i], file, concat("lights[", i, "]")));
    }
    if (auto e = p.child("environment")) environment(*e);
    if (auto r = p.child("render")) render(*r);
    p.check_unused();
    if (scene.shapes.empty()) throw Error(p.where(), "scene: no shapes (add at least one to 'shapes')");
  }
};

}  // namespace

SceneDescription parse_json_scene(const Json& root, const std::string& file,
                                  const std::filesystem::path& base_dir) {
  Parser parser{file, base_dir, {}, {}};
  parser.scene.source = file;
  parser.root(root);
  return std::move(parser.scene);
}

SceneDescription load_json_scene(const std::filesystem::path& path) {
  const std::string text = read_file_bytes(path);
  const Json root = parse_json(text, path.string());
  return parse_json_scene(root, path.string(), path.parent_path());
}

}  // namespace nearfar
