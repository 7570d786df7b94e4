#include "nearfar/scene/scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "nearfar/image/image_io.h"
#include "nearfar/scene/gltf/gltf_scene.h"
#include "nearfar/scene/json_scene.h"
#include "nearfar/scene/pbrt/pbrt_scene.h"
#include "nearfar/scene/value_bounds.h"
#include "nearfar/util/file.h"
#include "nearfar/util/log.h"
#include "nearfar/util/timing.h"

namespace nearfar {

std::unique_ptr<Scene> Scene::build(SceneDescription d, const Logger& log) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<Scene> s(new Scene());
  for (const auto& w : d.warnings) log.warn(w);
  check_scene_values(d);  // every loader checks at its own lines; this is the backstop (Python dicts too)

  // Materials: index 0 is the default grey; description materials follow.
  s->materials_.push_back(Material{Rgb(0.5f), nullptr});
  std::map<std::string, const Texture*> texture_cache;
  for (const auto& m : d.materials) {
    Material mat{m.albedo, nullptr};
    if (!m.albedo_texture.empty()) {
      const std::string key = m.albedo_texture.string();
      auto it = texture_cache.find(key);
      if (it == texture_cache.end()) {
        try {
          s->textures_.push_back(std::make_unique<Texture>(Texture::load(m.albedo_texture)));
        } catch (const Error& e) {
          throw Error(m.where, concat("material '", m.name, "': ", e.what()));
        }
        it = texture_cache.emplace(key, s->textures_.back().get()).first;
      }
      mat.texture = it->second;
    }
    s->materials_.push_back(mat);
  }

  // Flatten every shape into world space.
  size_t vertex_total = 0, index_total = 0;
  bool any_normals = false, any_uvs = false;
  for (const auto& shape : d.shapes) {
    vertex_total += shape.mesh.positions.size();
    index_total += shape.mesh.indices.size();
    any_normals |= !shape.mesh.normals.empty();
    any_uvs |= !shape.mesh.uvs.empty();
  }
  if (vertex_total > UINT32_MAX || index_total / 3 > UINT32_MAX)
    throw Error(concat(d.source, ": scene too large (", index_total / 3, " triangles)"));
  s->positions_.reserve(vertex_total);
  s->indices_.reserve(index_total);
  if (any_normals) s->normals_.reserve(vertex_total);
  if (any_uvs) s->uvs_.reserve(vertex_total);
  std::vector<std::pair<size_t, std::vector<uint32_t>>> emitters;  // shape, triangles
  // Per triangle, packed into s->triangles_ once the lights are known.
  std::vector<uint8_t> has_normals, has_uvs;
  std::vector<int> triangle_material, triangle_light;
  for (size_t si = 0; si < d.shapes.size(); ++si) {
    const ShapeDescription& shape = d.shapes[si];
    const uint32_t base = uint32_t(s->positions_.size());
    const uint32_t first_triangle = uint32_t(s->indices_.size() / 3);
    const bool flip = shape.to_world.swaps_handedness();
    for (const Vec3f& p : shape.mesh.positions) {
      const Vec3f w = shape.to_world.point(p);
      // A finite matrix can map bounded vertices outside the extent.
      if (const std::string problem = point_problem(w); !problem.empty())
        throw Error(shape.where, concat(shape.name, ": vertex ", &p - shape.mesh.positions.data(),
                                        " in world space (after the shape's transform): ", problem));
      s->positions_.push_back(w);
      s->bounds_.extend(w);
    }
    const bool has_n = !shape.mesh.normals.empty(), has_uv = !shape.mesh.uvs.empty();
    if (any_normals) {
      for (size_t i = 0; i < shape.mesh.positions.size(); ++i) {
        Vec3f n = has_n ? shape.to_world.normal(shape.mesh.normals[i]) : Vec3f(0.0f);
        const float len = length(n);
        s->normals_.push_back(len > 0 ? n / len : Vec3f(0.0f));
      }
    }
    if (any_uvs)
      for (size_t i = 0; i < shape.mesh.positions.size(); ++i)
        s->uvs_.push_back(has_uv ? shape.mesh.uvs[i] : Vec2f(0, 0));
    for (size_t i = 0; i < shape.mesh.indices.size(); i += 3) {
      // A mirroring transform reverses the winding; swap to keep front faces where they were.
      const uint32_t a = shape.mesh.indices[i], b = shape.mesh.indices[i + 1], c = shape.mesh.indices[i + 2];
      s->indices_.push_back(base + a);
      s->indices_.push_back(base + (flip ? c : b));
      s->indices_.push_back(base + (flip ? b : c));
    }
    const size_t n_tris = shape.mesh.indices.size() / 3;
    triangle_material.insert(triangle_material.end(), n_tris, shape.material + 1);
    has_normals.insert(has_normals.end(), n_tris, uint8_t(has_n));
    has_uvs.insert(has_uvs.end(), n_tris, uint8_t(has_uv));
    triangle_light.insert(triangle_light.end(), n_tris, -1);
    if (!is_black(shape.emission)) {
      std::vector<uint32_t> tris(n_tris);
      for (size_t t = 0; t < n_tris; ++t) tris[t] = first_triangle + uint32_t(t);
      emitters.emplace_back(si, std::move(tris));
    }
  }
  if (s->indices_.empty()) throw Error(concat(d.source, ": the scene has no triangles"));

  // Lights.
  const float radius = std::max(1e-6f, 0.5f * length(s->bounds_.diagonal()));
  for (auto& [si, tris] : emitters) {
    const ShapeDescription& shape = d.shapes[si];
    const int id = int(s->lights_.size());
    for (uint32_t t : tris) triangle_light[t] = id;
    s->lights_.push_back(std::make_unique<AreaLight>(std::move(tris), s->positions_, s->indices_,
                                                     shape.emission, shape.two_sided_emission));
  }
  for (const auto& l : d.lights) {
    if (l.type == LightDescription::Type::kDirectional) {
      auto light = std::make_unique<DirectionalLight>(l.directional, radius);
      if (!light->is_delta()) s->infinite_lights_.push_back(int(s->lights_.size()));
      s->lights_.push_back(std::move(light));
    } else if (l.type == LightDescription::Type::kSpot) {
      s->lights_.push_back(std::make_unique<SpotLight>(l.spot));
    } else {
      s->lights_.push_back(std::make_unique<PointLight>(l.point));
    }
  }
  if (d.environment) {
    Image map;
    if (!d.environment->map.empty()) {
      try {
        map = read_image(d.environment->map);
        if (const std::string problem = image_values_problem(map); !problem.empty())
          throw Error(SourceLocation{d.environment->map.string()}, problem);
      } catch (const Error& e) {
        throw Error(d.environment->where, concat("environment: ", e.what()));
      }
    }
    s->environment_light_ = int(s->lights_.size());
    s->infinite_lights_.push_back(int(s->lights_.size()));
    s->lights_.push_back(std::make_unique<EnvironmentLight>(*d.environment, std::move(map), radius));
  }
  if (!s->lights_.empty()) {
    std::vector<float> power;
    for (const auto& l : s->lights_) power.push_back(std::max(0.0f, l->power()));
    double total = 0;
    for (float p : power) total += p;
    // The bounds keep each light's power finite; many of them could still overflow a float sum.
    if (!std::isfinite(float(total)))
      throw Error(concat(d.source, ": the lights' total power (", total, " W) overflows float arithmetic; "
                         "lower the emission values (see the bounds in docs/scene-format.md)"));
    for (size_t i = 0; i < s->lights_.size(); ++i)
      if (s->lights_[i]->is_delta()) s->delta_lights_.push_back(int(i));
    for (int skip_environment = 0; skip_environment < 2; ++skip_environment) {
      for (int skip_delta = 0; skip_delta < 2; ++skip_delta) {
        std::vector<float> chosen = power;
        bool removed = false;
        if (skip_environment && s->environment_light_ >= 0) {
          chosen[size_t(s->environment_light_)] = 0;
          removed = true;
        }
        if (skip_delta && !s->delta_lights_.empty()) {
          for (int i : s->delta_lights_) chosen[size_t(i)] = 0;
          removed = true;
        }
        // All lights kept: the full distribution, as before any light was set aside.
        if (!removed || *std::max_element(chosen.begin(), chosen.end()) > 0)
          s->light_distributions_[skip_environment][skip_delta] = std::make_unique<Distribution1D>(chosen);
      }
    }
  } else {
    log.warn(concat(d.source, ": the scene has no lights; it will render black"));
  }
  s->camera_ = Camera(d.camera);

  s->triangles_.resize(s->indices_.size() / 3);
  for (size_t t = 0; t < s->triangles_.size(); ++t) {
    const uint32_t* i = &s->indices_[3 * t];
    TriangleRecord& r = s->triangles_[t];
    r = make_triangle_record(s->positions_[i[0]], s->positions_[i[1]], s->positions_[i[2]]);
    r.material = triangle_material[t];
    r.light = triangle_light[t];
    r.has_normals = has_normals[t];
    r.has_uvs = has_uvs[t];
  }

  const auto loaded = std::chrono::steady_clock::now();
  s->accel_ = std::make_unique<EmbreeScene>(s->positions_, s->indices_);
  const auto built = std::chrono::steady_clock::now();
  s->timings_.load_seconds = seconds_between(start, loaded);
  s->timings_.build_seconds = seconds_between(loaded, built);
  // The meshes now live in the flattened arrays; keep the description without them.
  for (auto& shape : d.shapes) shape.mesh = TriangleMesh{};
  s->description_ = std::move(d);
  return s;
}

// The guard in front of accel/: a ray Embree would not accept (non-finite or beyond its bound) is
// never traced. It is counted (here and scene-wide) and answered as a miss, or as occluded for a
// shadow ray (no light is added through it); the image loop drops the sample it belonged to.
bool Scene::refuse(RayCounters& counters) const {
  ++counters.refused;
  refused_rays_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

// Out of line so that the inline queries' fast path keeps its registers (benchmarks only).
void Scene::log_ray(RayCounters& counters, const Ray& ray, bool shadow) {
  counters.log->push_back({ray, shadow});
}

SurfaceHit Scene::surface_hit(const RayHit& h) const {
  SurfaceHit hit;
  fill_surface_point(h.triangle, h.b1, h.b2, &hit);
  hit.t = h.t;
  return hit;
}

SurfaceHit Scene::surface_point(uint32_t t, float b1, float b2) const {
  SurfaceHit hit;
  fill_surface_point(t, b1, b2, &hit);
  return hit;
}

// Reads one TriangleRecord (one cache line), and the vertex normals and uvs only for triangles
// that have them. The same float operations as on the arrays before the records (bit-identical).
void Scene::fill_surface_point(uint32_t t, float b1, float b2, SurfaceHit* hit) const {
  const TriangleRecord& r = triangles_[t];
  const float b0 = 1.0f - b1 - b2;
  hit->triangle = t;
  hit->barycentric = Vec2f(b1, b2);
  hit->p = r.p0 * b0 + r.p1 * b1 + r.p2 * b2;
  hit->ng = r.ng;
  hit->ns = r.ng;
  hit->uv = Vec2f(b1, b2);
  if (r.has_normals | r.has_uvs) {
    const uint32_t i0 = indices_[3 * t], i1 = indices_[3 * t + 1], i2 = indices_[3 * t + 2];
    if (r.has_normals) {
      const Vec3f n = normals_[i0] * b0 + normals_[i1] * b1 + normals_[i2] * b2;
      const float len = length(n);
      if (len > 0) {
        hit->ns = n / len;
        if (dot(hit->ns, hit->ng) < 0) hit->ns = -hit->ns;  // keep both on the winding side
      }
    }
    if (r.has_uvs) hit->uv = uvs_[i0] * b0 + uvs_[i1] * b1 + uvs_[i2] * b2;
  }
  hit->material = r.material;
  hit->light = r.light;
}

int Scene::sample_light(float u, float* pmf, bool skip_environment, bool skip_delta) const {
  const Distribution1D* d = light_distributions_[skip_environment][skip_delta].get();
  if (!d) { *pmf = 0; return -1; }
  return int(d->sample_discrete(u, pmf));
}

float Scene::light_pmf(int light, bool skip_environment, bool skip_delta) const {
  const Distribution1D* d = light_distributions_[skip_environment][skip_delta].get();
  return d ? d->pmf(size_t(light)) : 0.0f;
}

const AreaLight* Scene::area_light(int light) const {
  return light >= 0 ? dynamic_cast<const AreaLight*>(lights_[light].get()) : nullptr;
}

Rgb Scene::emitted_radiance(const SurfaceHit& hit, Vec3f wo) const {
  if (hit.light < 0) return Rgb(0.0f);
  return area_light(hit.light)->emitted(hit.ng, wo);
}

size_t Scene::memory_bytes() const {
  size_t bytes = positions_.capacity() * sizeof(Vec3f) + normals_.capacity() * sizeof(Vec3f) +
                 uvs_.capacity() * sizeof(Vec2f) + indices_.capacity() * sizeof(uint32_t) +
                 triangles_.capacity() * sizeof(TriangleRecord);
  for (const auto& t : textures_) bytes += t->memory_bytes();
  if (accel_) bytes += accel_->memory_bytes();
  return bytes;
}

Json Scene::info() const {
  Json j;
  j["source"] = description_.source;
  j["triangles"] = triangle_count();
  j["vertices"] = positions_.size();
  j["shapes"] = description_.shapes.size();
  j["materials"] = description_.materials.size();
  j["textures"] = textures_.size();
  int area = 0, directional = 0, point = 0, spot = 0, env = 0;
  for (const auto& l : lights_) {
    if (dynamic_cast<const AreaLight*>(l.get())) ++area;
    else if (dynamic_cast<const DirectionalLight*>(l.get())) ++directional;
    else if (dynamic_cast<const PointLight*>(l.get())) ++point;
    else if (dynamic_cast<const SpotLight*>(l.get())) ++spot;
    else ++env;
  }
  j["lights"] = {{"area", area}, {"directional", directional}, {"point", point}, {"spot", spot},
                 {"environment", env}};
  j["bounds"] = {{"lower", {bounds_.lower.x, bounds_.lower.y, bounds_.lower.z}},
                 {"upper", {bounds_.upper.x, bounds_.upper.y, bounds_.upper.z}}};
  j["camera"] = {{"resolution", {camera_.width(), camera_.height()}}};
  j["memory_bytes"] = memory_bytes();
  j["load_seconds"] = timings_.load_seconds;
  j["bvh_build_seconds"] = timings_.build_seconds;
  j["warnings"] = description_.warnings;
  return j;
}

SceneDescription load_scene_description(const std::filesystem::path& path) {
  const std::string ext = extension_without_xz(path);
  if (ext == ".json") return load_json_scene(path);
  if (ext == ".pbrt") return load_pbrt_scene(path);
  if (ext == ".gltf" || ext == ".glb") return load_gltf_scene(path);
  throw Error(SourceLocation{path.string()},
              concat("unsupported scene format '", ext, "'; supported: .json, .pbrt, .gltf, .glb"));
}

std::unique_ptr<Scene> load_scene(const std::filesystem::path& path, const Logger& log) {
  const auto start = std::chrono::steady_clock::now();
  SceneDescription d = load_scene_description(path);
  const double parse = seconds_since(start);
  auto scene = Scene::build(std::move(d), log);
  scene->timings().load_seconds += parse;
  return scene;
}

}  // namespace nearfar
