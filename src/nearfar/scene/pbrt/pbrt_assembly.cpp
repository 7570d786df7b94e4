#include "nearfar/scene/pbrt/pbrt_assembly.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <exception>
#include <map>
#include <vector>

#include "nearfar/scene/loaders/mesh_validate.h"
#include "nearfar/scene/loaders/ply_loader.h"
#include "nearfar/scene/pbrt/pbrt_materials.h"
#include "nearfar/scene/pbrt/pbrt_shapes.h"
#include "nearfar/scene/value_bounds.h"
#include "nearfar/util/file.h"

namespace nearfar::pbrt {
namespace {

void flatten_instances(ParsedScene& scene) {
  for (const InstanceUse& use : scene.instance_uses) {
    auto it = scene.instances.find(use.name);
    if (it == scene.instances.end()) throw Error(use.where, concat("ObjectInstance: no object named \"", use.name, "\""));
    for (const ShapeRecord& r : it->second) {
      ShapeRecord copy = r;
      copy.to_world = use.world_from_instance * r.to_world;
      scene.shapes.push_back(std::move(copy));
    }
  }
}

// The meshes of the PLY files `shapes` name, by file.
struct PlyMeshes {
  std::vector<TriangleMesh> meshes;
  std::map<std::filesystem::path, size_t> index;
};

PlyMeshes load_ply_meshes(const std::vector<ShapeRecord>& shapes, ImportContext& context) {
  PlyMeshes out;
  std::vector<std::filesystem::path> plys;
  std::vector<const ShapeRecord*> first_user;
  for (const ShapeRecord& r : shapes)
    if (!r.ply.empty() && out.index.emplace(r.ply, plys.size()).second) {
      plys.push_back(r.ply);
      first_user.push_back(&r);
    }
  out.meshes.resize(plys.size());
  std::vector<MeshValidation> reports(plys.size());
  std::vector<std::exception_ptr> errors(plys.size());
  tbb::parallel_for(size_t(0), plys.size(), [&](size_t i) {
    try {
      out.meshes[i] = load_ply(plys[i], read_file_bytes(plys[i]));
      reports[i] = validate_mesh(out.meshes[i], SourceLocation{plys[i].string()});
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (size_t i = 0; i < plys.size(); ++i) {
    if (errors[i]) {
      try {
        std::rethrow_exception(errors[i]);
      } catch (const Error& e) {
        throw Error(first_user[i]->where, concat("Shape \"plymesh\": ", e.what()));
      }
    }
    if (reports[i].degenerate_removed > 0)
      context.diagnostics.warn(concat(plys[i].string(), ": removed ", reports[i].degenerate_removed, " degenerate triangle(s)"));
  }
  return out;
}

// Fills `cam` from pbrt's camera; returns the mirror that makes nearfar's camera frame match
// pbrt's (the identity when none is needed).
Transform make_camera(const RenderOptions& options, const std::string& source, CameraDescription& cam,
                      ImportContext& context) {
  const Transform world_from_camera = options.camera_from_world.inverse();
  const Vec3f origin = world_from_camera.point({0, 0, 0});
  check_point(origin, options.camera_where, "Camera: the eye in world space");
  const Vec3f forward = world_from_camera.vector({0, 0, 1}), up = world_from_camera.vector({0, 1, 0});
  const Vec3f right = world_from_camera.vector({1, 0, 0});
  if (!(length(forward) > 0) || !(length(cross(forward, up)) > 0))
    throw Error(options.camera_where, "Camera: the camera transform is degenerate");
  Transform mirror;
  const Vec3f n = normalize(cross(forward, up));  // nearfar's image right
  if (dot(n, right) < 0) {
    // pbrt's image +x is camera-space +x. When that is the viewer's left in the (right-handed)
    // world, reflect the whole scene about the camera's vertical plane: nearfar then renders
    // exactly pbrt's image.
    Mat4 m = Mat4::identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m.m[i][j] -= 2 * n[i] * n[j];
    const float d = 2 * dot(n, origin);
    for (int i = 0; i < 3; ++i) m.m[i][3] = d * n[i];
    Transform::from_matrix(m, &mirror);
    context.diagnostics.warn(concat(options.camera_where.str().empty() ? source : options.camera_where.str(),
                                    ": the camera's +x (image right) is the world's left; the scene is mirrored about the "
                                    "camera's vertical plane so that the image matches pbrt's"));
  }
  cam.origin = origin;
  cam.target = origin + normalize(forward);
  cam.up = normalize(up);
  cam.width = options.width;
  cam.height = options.height;
  const float resolution_aspect = float(options.width) / float(options.height);
  const float frame = options.frame_aspect > 0 ? options.frame_aspect : resolution_aspect;
  if (options.frame_aspect > 0 && std::fabs(options.frame_aspect - resolution_aspect) > 1e-3f * options.frame_aspect)
    context.diagnostics.approximate("non-square pixels (frameaspectratio differs from the resolution; not representable)",
                                    options.camera_where.str());
  // pbrt-v4's fov spans the shorter side of the frame: vertical when the image is wider than tall.
  const float half = 0.5f * options.fov * kPi / 180.0f;
  cam.fov_y_degrees = frame >= 1 ? options.fov : 2.0f * std::atan(std::tan(half) / frame) * 180.0f / kPi;
  cam.where = options.camera_where;
  check_camera(cam, options.camera_where, "Camera");
  return mirror;
}

ShapeDescription make_shape(ShapeRecord& r, int material, const PlyMeshes& plys, float imaging, const Transform& mirror,
                            ImportContext& context) {
  ShapeDescription s;
  s.name = r.name;
  s.where = r.where;
  s.material = material;
  if (!r.ply.empty()) {
    s.mesh = plys.meshes[plys.index.at(r.ply)];
  } else {
    s.mesh = std::move(r.mesh);
    const MeshValidation report = validate_mesh(s.mesh, r.where);
    if (report.degenerate_removed > 0 && !r.tessellated)
      context.diagnostics.warn(concat(r.where.str(), ": ", r.name, ": removed ", report.degenerate_removed, " degenerate triangle(s)"));
  }
  if (r.emission) {
    wind_to_normals(s.mesh);
    if (r.reverse_orientation) reverse_winding(s.mesh);
    Rgb L = r.emission->L * imaging;
    if (r.emission->power > 0) {
      const double area = transformed_area(s.mesh, r.to_world);
      if (area > 0) L = L * float(r.emission->power / (kPi * area * (r.emission->two_sided ? 2 : 1)));
    }
    s.emission = L;
    s.two_sided_emission = r.emission->two_sided;
  }
  s.to_world = mirror * r.to_world;
  return s;
}

LightDescription world_light(LightDescription l, float imaging, const Transform& mirror) {
  switch (l.type) {
    case LightDescription::Type::kDirectional:
      l.directional.direction = mirror.vector(l.directional.direction);
      l.directional.irradiance = l.directional.irradiance * imaging;
      break;
    case LightDescription::Type::kPoint:
      l.point.position = mirror.point(l.point.position);
      l.point.intensity = l.point.intensity * imaging;
      break;
    case LightDescription::Type::kSpot:
      l.spot.position = mirror.point(l.spot.position);
      l.spot.direction = mirror.vector(l.spot.direction);
      l.spot.intensity = l.spot.intensity * imaging;
      break;
  }
  return l;
}

}  // namespace

SceneDescription assemble_scene(ParsedScene& scene, ImportContext& context, const std::string& source) {
  SceneDescription out;
  out.source = source;
  flatten_instances(scene);
  const PlyMeshes plys = load_ply_meshes(scene.shapes, context);
  const RenderOptions& options = scene.options;
  const Transform mirror = make_camera(options, source, out.camera, context);
  out.render.spp = options.spp;
  out.render.integrator = "path";
  out.render.crop = options.crop;
  out.render.max_depth = options.max_depth;
  out.render.filter = options.filter;

  // Film exposure: pbrt-v4's imaging ratio scales every pixel, hence every emitter.
  const float imaging = options.shutter * options.iso / 100.0f;
  if (imaging != 1.0f)
    context.diagnostics.warn(concat(source, ": film exposure (shutter ", options.shutter, " s, ISO ", options.iso,
                                    ") scales all light by ", imaging));

  MaterialReader materials(scene, context);
  for (ShapeRecord& r : scene.shapes) {
    const int material = materials.index(r.material, out);
    if (material == MaterialReader::kInvisible) continue;
    out.shapes.push_back(make_shape(r, material, plys, imaging, mirror, context));
  }
  materials.check_unused();

  for (const LightDescription& l : scene.lights) out.lights.push_back(world_light(l, imaging, mirror));
  if (scene.environment) {
    scene.environment->radiance = scene.environment->radiance * imaging;
    scene.environment->to_world = mirror * scene.environment->to_world;
    out.environment = scene.environment;
  }
  if (out.shapes.empty()) throw Error(SourceLocation{source}, "the scene has no shapes nearfar can render");
  out.warnings = context.diagnostics.messages(source);
  return out;
}

}  // namespace nearfar::pbrt
