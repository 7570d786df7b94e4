// A pbrt-v4 scene as its directives leave it: plain records with their source locations, in
// pbrt's terms (object-space shapes, material and texture parameter lists not yet interpreted).
// The directive reader (pbrt_directives.h) fills it; the assembly (pbrt_assembly.h) turns it
// into nearfar's SceneDescription.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "nearfar/math/transform.h"
#include "nearfar/scene/mesh.h"
#include "nearfar/scene/pbrt/pbrt_params.h"
#include "nearfar/scene/scene_description.h"

namespace nearfar::pbrt {

// The material a shape refers to: pbrt's default, the i-th anonymous Material directive, or a
// named one (looked up at assembly).
struct MaterialRef {
  enum class Kind { kDefault, kAnonymous, kNamed } kind = Kind::kDefault;
  int index = -1;
  std::string name;
  SourceLocation where;
};

struct AreaLightState {
  Rgb L{1.0f};        // linear sRGB radiance before the imaging ratio
  bool two_sided = false;
  float power = -1;   // "power" (W): when > 0 L is rescaled per shape
  SourceLocation where;
};

struct ShapeRecord {
  std::string name;
  TriangleMesh mesh;              // object space; empty for a plymesh until loaded
  std::filesystem::path ply;      // plymesh: the file
  Transform to_world;
  MaterialRef material;
  std::optional<AreaLightState> emission;
  bool reverse_orientation = false;
  bool tessellated = false;       // a quadric: degenerate triangles at its poles are expected
  SourceLocation where;
};

struct MaterialRecord {
  std::string name, type;
  ParamList params;
  SourceLocation where;
};

struct TextureRecord {
  std::string name, type, cls;  // type: "spectrum" or "float"
  ParamList params;
  SourceLocation where;
};

struct InstanceUse {
  std::string name;
  Transform world_from_instance;
  SourceLocation where;
};

// Camera, Film and Sampler, with pbrt-v4's defaults.
struct RenderOptions {
  Transform camera_from_world;
  float fov = 90, frame_aspect = -1, shutter = 1;  // fov in degrees, shutter in seconds
  int width = 1280, height = 720;
  float iso = 100;
  int spp = 16;
  SourceLocation camera_where;
  std::optional<std::array<int, 4>> crop;   // Film cropwindow / pixelbounds, as pixels
  std::optional<int> max_depth;             // Integrator "maxdepth"
  std::optional<FilterDescription> filter;  // PixelFilter
};

struct ParsedScene {
  RenderOptions options;
  std::vector<ShapeRecord> shapes;
  std::map<std::string, std::vector<ShapeRecord>> instances;  // ObjectBegin definitions
  std::vector<InstanceUse> instance_uses;
  std::vector<MaterialRecord> anonymous_materials;
  std::map<std::string, MaterialRecord> named_materials;
  std::map<std::string, TextureRecord> spectrum_textures, float_textures;
  std::vector<LightDescription> lights;                // world space, before the imaging ratio
  std::optional<EnvironmentDescription> environment;   // likewise
};

}  // namespace nearfar::pbrt
