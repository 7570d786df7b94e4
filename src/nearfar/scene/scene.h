// The render-ready scene: world-space triangles in one Embree BVH, materials, lights and the
// camera, built once from a SceneDescription and immutable afterwards (thread-safe to query).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "nearfar/accel/embree_scene.h"
#include "nearfar/math/distribution.h"
#include "nearfar/scene/camera.h"
#include "nearfar/scene/lights.h"
#include "nearfar/scene/scene_description.h"
#include "nearfar/scene/texture.h"
#include "nearfar/scene/triangle_record.h"
#include "nearfar/util/json.h"

namespace nearfar {

class Logger;

struct Material {
  Rgb albedo{0.5f};
  const Texture* texture = nullptr;  // owned by the Scene; multiplied by albedo
  Rgb albedo_at(Vec2f uv) const { return texture ? albedo * texture->lookup(uv) : albedo; }
};

// A hit's shading and geometric normals, both turned to one side of the surface.
struct FacingNormals {
  Vec3f n, ng;
};

// A ray's hit with everything shading needs. Normals are unit length; `ng` follows the triangle's
// winding (front face = counter-clockwise), `ns` is the interpolated shading normal on the same
// side as `ng`.
struct SurfaceHit {
  Vec3f p;
  Vec3f ng, ns;
  Vec2f uv;
  // (b1, b2): the weights of the triangle's vertices 1 and 2 at p; negative when the scene did
  // not make this point (a hit built by hand), so that per-triangle caches (gi/photon_atlas.h)
  // know not to trust `triangle`.
  Vec2f barycentric{-1.0f, -1.0f};
  float t = 0;
  uint32_t triangle = 0;
  int material = 0;
  int light = -1;  // index into Scene::lights() when the triangle emits

  // `ns` and `ng` turned towards `wo` (diffuse surfaces reflect on both sides): both are flipped
  // when ng faces away from wo. `wo` need not be unit length.
  FacingNormals facing(Vec3f wo) const { return dot(ng, wo) < 0 ? FacingNormals{-ns, -ng} : FacingNormals{ns, ng}; }
};

struct SceneTimings {
  double load_seconds = 0, build_seconds = 0;
};

class Scene {
 public:
  // Builds the scene; throws Error for inputs that cannot be rendered.
  static std::unique_ptr<Scene> build(SceneDescription description, const Logger& log);

  // Rays that fail ray_is_traceable (accel/ray.h) never reach Embree: intersect answers a miss,
  // occluded answers true, and both count the ray in counters.refused and in refused_rays().
  // The three queries are inline (below): per ray they add the guard, a counter and a branch on
  // the log to Embree's own cost; the rare paths (refusal, logging) are out of line.
  bool intersect(const Ray& ray, SurfaceHit* hit, RayCounters& counters) const;
  bool occluded(const Ray& ray, RayCounters& counters) const;
  // The same closest hit as the raw hit record only (t, triangle, barycentrics: no shading data,
  // nothing read but Embree's answer), for callers that need the distance or the triangle first;
  // surface_hit() completes it to what intersect() above returns.
  bool intersect(const Ray& ray, RayHit* hit, RayCounters& counters) const;
  SurfaceHit surface_hit(const RayHit& hit) const;
  // Asks for the memory surface_hit(hit) reads (its triangle's record and indices), so that a
  // batch of hits can wait for it together.
  void prefetch_hit(const RayHit& hit) const {
    __builtin_prefetch(&triangles_[hit.triangle]);
    __builtin_prefetch(&indices_[3 * size_t(hit.triangle)]);
  }
  // Rays refused since the scene was built, by every render and build pass that used it
  // (prepare passes keep their RayCounters to themselves); the render loop reports the difference.
  uint64_t refused_rays() const { return refused_rays_.load(std::memory_order_relaxed); }
  // The surface point of `triangle` at barycentrics (b1, b2) (weights of vertices 1 and 2), as if
  // a ray had hit it there (t = 0).
  SurfaceHit surface_point(uint32_t triangle, float b1, float b2) const;

  const Camera& camera() const { return camera_; }
  const Material& material(int i) const { return materials_[i]; }
  const std::vector<std::unique_ptr<Light>>& lights() const { return lights_; }
  // Chooses a light in proportion to its power: index and probability. No lights: -1. With
  // `skip_environment`, among the other lights only (for final gathers whose gather rays read
  // the environment instead); with `skip_delta`, among the lights that are not delta_lights()
  // (for estimators that evaluate those once each, exactly). light_pmf must be asked the same way.
  int sample_light(float u, float* pmf, bool skip_environment = false, bool skip_delta = false) const;
  float light_pmf(int light, bool skip_environment = false, bool skip_delta = false) const;
  // Whether sample_light, asked this way, has any light to choose.
  bool has_light_to_sample(bool skip_environment, bool skip_delta) const {
    return light_distributions_[skip_environment][skip_delta] != nullptr;
  }
  // Point, spot and directional lights without a disk: one shadow ray gives their exact light.
  const std::vector<int>& delta_lights() const { return delta_lights_; }
  // The environment light's index, -1 without one.
  int environment_light() const { return environment_light_; }
  const AreaLight* area_light(int light) const;
  // Emission of `hit` towards `wo` (zero for non-emitters and the back of one-sided emitters).
  Rgb emitted_radiance(const SurfaceHit& hit, Vec3f wo) const;
  // Lights at infinity with extent (environment, sun disks): radiance for escaping rays.
  const std::vector<int>& infinite_lights() const { return infinite_lights_; }

  const Bounds3f& bounds() const { return bounds_; }
  float radius() const { return 0.5f * length(bounds_.diagonal()); }
  size_t triangle_count() const { return indices_.size() / 3; }
  const std::vector<Vec3f>& positions() const { return positions_; }
  const std::vector<uint32_t>& indices() const { return indices_; }
  const SceneDescription& description() const { return description_; }
  size_t memory_bytes() const;
  SceneTimings& timings() { return timings_; }
  const SceneTimings& timings() const { return timings_; }
  // A summary for `nearfar info` and Python: triangles, lights, bounds, memory.
  Json info() const;

 private:
  Scene() = default;
  bool refuse(RayCounters& counters) const;  // counts a refused ray; returns false
  // Appends the ray to counters.log.
  static void log_ray(RayCounters& counters, const Ray& ray, bool shadow);
  void fill_surface_point(uint32_t triangle, float b1, float b2, SurfaceHit* hit) const;
  SceneDescription description_;
  Camera camera_{CameraDescription{}};
  std::vector<Vec3f> positions_, normals_;   // normals_ empty or per vertex
  std::vector<Vec2f> uvs_;                   // empty or per vertex
  std::vector<uint32_t> indices_;
  std::vector<TriangleRecord> triangles_;    // per triangle: vertices, ng, material, light, flags
  std::vector<Material> materials_;
  std::vector<std::unique_ptr<Texture>> textures_;
  std::vector<std::unique_ptr<Light>> lights_;
  std::vector<int> infinite_lights_;
  std::vector<int> delta_lights_;
  // [skip_environment][skip_delta] of sample_light; null where no light is left to choose.
  std::unique_ptr<Distribution1D> light_distributions_[2][2];
  int environment_light_ = -1;
  std::unique_ptr<EmbreeScene> accel_;
  Bounds3f bounds_;
  SceneTimings timings_;
  mutable std::atomic<uint64_t> refused_rays_{0};
};

inline bool Scene::intersect(const Ray& ray, RayHit* hit, RayCounters& counters) const {
  if (!ray_is_traceable(ray)) [[unlikely]] return refuse(counters);
  ++counters.closest;
  if (counters.log) [[unlikely]] log_ray(counters, ray, false);
  return accel_->intersect(ray, hit);
}

inline bool Scene::intersect(const Ray& ray, SurfaceHit* hit, RayCounters& counters) const {
  RayHit h;
  if (!intersect(ray, &h, counters)) return false;
  fill_surface_point(h.triangle, h.b1, h.b2, hit);
  hit->t = h.t;
  return true;
}

inline bool Scene::occluded(const Ray& ray, RayCounters& counters) const {
  if (!ray_is_traceable(ray)) [[unlikely]] return !refuse(counters);
  ++counters.shadow;
  if (counters.log) [[unlikely]] log_ray(counters, ray, true);
  return accel_->occluded(ray);
}

// Loads a scene file into a description, by its extension (a trailing .xz ignored): .json (the
// native format), .pbrt (pbrt-v4), .gltf / .glb. Throws Error naming the file otherwise.
SceneDescription load_scene_description(const std::filesystem::path& path);
// load_scene_description + Scene::build, with the loading time included in timings().
std::unique_ptr<Scene> load_scene(const std::filesystem::path& path, const Logger& log);

}  // namespace nearfar
