#include "nearfar/scene/convert.h"

#include <fstream>
#include <map>
#include <set>

#include "nearfar/scene/pbrt/ply_writer.h"

namespace nearfar {
namespace {

Json vec(Vec3f v) { return Json::array({double(v.x), double(v.y), double(v.z)}); }

// Relative to `dir` when that is possible without leaving the file system root, else absolute.
std::string path_for_json(const std::filesystem::path& file, const std::filesystem::path& dir) {
  std::error_code ec;
  const auto abs_file = std::filesystem::absolute(file, ec);
  const auto abs_dir = std::filesystem::absolute(dir.empty() ? "." : dir, ec);
  const auto rel = std::filesystem::relative(abs_file, abs_dir, ec);
  if (!ec && !rel.empty()) return rel.generic_string();
  return abs_file.generic_string();
}

Json transform_json(const Transform& t) {
  Json m = Json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(double(t.matrix().m[r][c]));
  return Json{{"matrix", m}};
}

uint64_t mesh_hash(const TriangleMesh& m) {
  uint64_t h = 1469598103934665603ull;
  auto add = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  const size_t sizes[4] = {m.positions.size(), m.normals.size(), m.uvs.size(), m.indices.size()};
  add(sizes, sizeof sizes);
  add(m.positions.data(), m.positions.size() * sizeof(Vec3f));
  add(m.normals.data(), m.normals.size() * sizeof(Vec3f));
  add(m.uvs.data(), m.uvs.size() * sizeof(Vec2f));
  add(m.indices.data(), m.indices.size() * sizeof(uint32_t));
  return h;
}

bool same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  return a.positions == b.positions && a.normals == b.normals && a.indices == b.indices &&
         a.uvs.size() == b.uvs.size() &&
         std::equal(a.uvs.begin(), a.uvs.end(), b.uvs.begin(),
                    [](Vec2f x, Vec2f y) { return x.x == y.x && x.y == y.y; });
}

std::string safe_name(const std::string& s) {
  std::string r;
  for (char c : s) r += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return r.empty() ? "mesh" : r.substr(0, 48);
}

}  // namespace

Json scene_to_json(const SceneDescription& d, const std::filesystem::path& json_path, ConversionReport* report) {
  const std::filesystem::path dir = json_path.parent_path();
  report->mesh_dir = dir / (json_path.stem().string() + "_meshes");
  std::filesystem::create_directories(report->mesh_dir);

  Json root;
  const CameraDescription& c = d.camera;
  root["camera"] = {{"origin", vec(c.origin)}, {"target", vec(c.target)}, {"up", vec(c.up)},
                    {"fov", double(c.fov_y_degrees)}, {"resolution", {c.width, c.height}}};

  // Materials, under unique names.
  std::vector<std::string> material_names;
  std::set<std::string> used_names;
  Json materials = Json::object();
  for (size_t i = 0; i < d.materials.size(); ++i) {
    const MaterialDescription& m = d.materials[i];
    std::string name = m.name.empty() ? concat("material", i) : m.name;
    if (used_names.count(name)) name = concat(name, "#", i);
    used_names.insert(name);
    material_names.push_back(name);
    Json mj{{"albedo", vec(m.albedo)}};
    if (!m.albedo_texture.empty()) mj["albedo_texture"] = path_for_json(m.albedo_texture, dir);
    materials[name] = mj;
  }
  if (!d.materials.empty()) root["materials"] = materials;

  // Shapes, each mesh written once.
  std::multimap<uint64_t, std::pair<const TriangleMesh*, std::string>> written;
  Json shapes = Json::array();
  for (size_t i = 0; i < d.shapes.size(); ++i) {
    const ShapeDescription& s = d.shapes[i];
    const uint64_t h = mesh_hash(s.mesh);
    std::string file;
    auto range = written.equal_range(h);
    for (auto it = range.first; it != range.second; ++it)
      if (same_mesh(*it->second.first, s.mesh)) file = it->second.second;
    if (file.empty()) {
      const auto path = report->mesh_dir / concat(report->mesh_files, "_", safe_name(s.name), ".ply");
      write_ply(path, s.mesh);
      file = path_for_json(path, dir);
      written.emplace(h, std::make_pair(&s.mesh, file));
      ++report->mesh_files;
    }
    Json sj{{"type", "mesh"}, {"name", s.name.empty() ? concat("shape", i) : s.name}, {"file", file},
            {"transform", transform_json(s.to_world)}};
    if (s.material >= 0) sj["material"] = material_names[size_t(s.material)];
    if (!is_black(s.emission)) {
      sj["emission"] = vec(s.emission);
      if (s.two_sided_emission) sj["two_sided"] = true;
    }
    shapes.push_back(sj);
    ++report->shapes;
    report->triangles += s.mesh.triangle_count();
  }
  root["shapes"] = shapes;

  Json lights = Json::array();
  for (const LightDescription& l : d.lights) {
    switch (l.type) {
      case LightDescription::Type::kDirectional: {
        Json j{{"type", "directional"}, {"direction", vec(l.directional.direction)},
               {"irradiance", vec(l.directional.irradiance)}};
        if (l.directional.angular_diameter_degrees > 0) j["angular_diameter"] = l.directional.angular_diameter_degrees;
        lights.push_back(j);
        break;
      }
      case LightDescription::Type::kPoint:
        lights.push_back({{"type", "point"}, {"position", vec(l.point.position)}, {"intensity", vec(l.point.intensity)}});
        break;
      case LightDescription::Type::kSpot:
        lights.push_back({{"type", "spot"}, {"position", vec(l.spot.position)}, {"direction", vec(l.spot.direction)},
                          {"intensity", vec(l.spot.intensity)}, {"cone_angle", l.spot.cone_angle_degrees},
                          {"cone_delta", l.spot.cone_delta_degrees}});
        break;
    }
  }
  if (!lights.empty()) root["lights"] = lights;

  if (d.environment) {
    const EnvironmentDescription& e = *d.environment;
    Json ej{{"radiance", vec(e.radiance)}, {"transform", transform_json(e.to_world)}};
    if (!e.map.empty()) {
      ej["file"] = path_for_json(e.map, dir);
      ej["mapping"] = e.mapping == EnvironmentDescription::Mapping::kEqualArea ? "equal_area" : "equirect";
    }
    root["environment"] = ej;
  }
  root["render"] = {{"spp", d.render.spp}, {"integrator", d.render.integrator}};
  if (d.render.crop) root["render"]["crop"] = *d.render.crop;
  if (d.render.max_depth) root["render"]["max_depth"] = *d.render.max_depth;
  if (d.render.filter) {
    static const char* kNames[] = {"box", "tent", "gaussian", "mitchell", "lanczos"};
    Json f = {{"type", kNames[int(d.render.filter->type)]}, {"radius", d.render.filter->radius}};
    if (d.render.filter->sigma > 0) f["sigma"] = d.render.filter->sigma;
    root["render"]["filter"] = f;
  }
  return root;
}

ConversionReport convert_scene(const SceneDescription& d, const std::filesystem::path& json_path) {
  ConversionReport report;
  const Json root = scene_to_json(d, json_path, &report);
  std::string text = concat("// Converted by nearfar convert from ", d.source, "\n");
  for (std::string w : d.warnings) {
    for (char& ch : w)
      if (ch == '\n' || ch == '\r') ch = ' ';
    text += "// warning: " + w + "\n";
  }
  text += root.dump(1) + "\n";
  std::ofstream f(json_path, std::ios::binary);
  if (!f) throw Error(SourceLocation{json_path.string()}, "cannot open the file for writing");
  f << text;
  f.close();
  if (!f) throw Error(SourceLocation{json_path.string()}, "cannot write the file");
  return report;
}

}  // namespace nearfar
