// The plain description of a scene, as parsed from any input format (native JSON, pbrt-v4,
// glTF): data only, with the source location of each part for error messages. A render-ready
// Scene is built from it (scene.h). Units: world space is whatever the file uses; angles in
// degrees; colours linear sRGB.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "nearfar/math/transform.h"
#include "nearfar/scene/pixel_filter.h"
#include "nearfar/scene/mesh.h"
#include "nearfar/util/error.h"

namespace nearfar {

struct CameraDescription {
  Vec3f origin{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  float fov_y_degrees = 40;  // vertical field of view
  int width = 640, height = 480;
  SourceLocation where;  // the camera's definition, for messages (empty: the scene file)
};

struct MaterialDescription {
  std::string name;
  Rgb albedo{0.5f};                        // multiplies the texture when one is given
  std::filesystem::path albedo_texture;    // empty: constant albedo
  SourceLocation where;
};

struct ShapeDescription {
  std::string name;
  TriangleMesh mesh;                       // object space
  Transform to_world;
  int material = -1;                       // index into SceneDescription::materials; -1: default
  Rgb emission{0.0f};                      // radiance leaving the front face (W/m^2/sr)
  bool two_sided_emission = false;
  SourceLocation where;
};

struct DirectionalLightDescription {
  Vec3f direction{0, -1, 0};  // the way the light travels (world space, any length)
  Rgb irradiance{1.0f};       // W/m^2 on a plane perpendicular to `direction`
  float angular_diameter_degrees = 0;  // 0: a delta light; > 0: a uniform sun disk
};

struct PointLightDescription {
  Vec3f position{0, 0, 0};
  Rgb intensity{1.0f};  // W/sr
};

// A spot light as in pbrt-v4: intensity I inside the cone of half-angle cone_angle - cone_delta,
// falling off with smoothstep(cos theta; cos(cone_angle), cos(cone_angle - cone_delta)) to zero
// at cone_angle.
struct SpotLightDescription {
  Vec3f position{0, 0, 0};
  Vec3f direction{0, 0, 1};          // the cone axis (any length)
  Rgb intensity{1.0f};               // W/sr on the axis
  float cone_angle_degrees = 30;     // total half-angle, in (0, 180]
  float cone_delta_degrees = 5;      // width of the falloff band, in [0, cone_angle]
};

struct LightDescription {
  enum class Type { kDirectional, kPoint, kSpot } type = Type::kDirectional;
  DirectionalLightDescription directional;
  PointLightDescription point;
  SpotLightDescription spot;
  SourceLocation where;
};

struct EnvironmentDescription {
  // How the map's pixels cover the sphere: latitude-longitude (math/equirect.h, +y up in the map
  // frame) or pbrt-v4's equal-area octahedral square (math/equal_area.h, +z at the centre).
  enum class Mapping { kEquirect, kEqualArea };
  Rgb radiance{0.0f};                 // constant radiance, or a multiplier of the map
  std::filesystem::path map;          // EXR/PFM/...; empty: constant
  Mapping mapping = Mapping::kEquirect;
  Transform to_world;                 // map frame to world
  SourceLocation where;
};

struct FilterDescription {
  FilterType type = FilterType::kBox;
  float radius = 0.5f;  // pixels
  float sigma = 0;      // gaussian only (pixels); <= 0: radius / 3
};

// What the scene file asks of the render; the command line and Python use these unless they are
// given their own (--spp, --integrator, --crop, --filter, --set max_depth=...).
struct RenderDefaults {
  int spp = 16;
  std::string integrator = "path";
  std::optional<std::array<int, 4>> crop;   // x0, y0, x1, y1 in pixels, x1/y1 exclusive (pbrt's cropwindow)
  std::optional<int> max_depth;             // pbrt's Integrator "maxdepth", for integrators with max_depth
  std::optional<FilterDescription> filter;  // pbrt's PixelFilter
};

struct SceneDescription {
  std::string source;  // the file it came from, or "<dict>"
  CameraDescription camera;
  std::vector<MaterialDescription> materials;
  std::vector<ShapeDescription> shapes;
  std::vector<LightDescription> lights;
  std::optional<EnvironmentDescription> environment;
  RenderDefaults render;
  std::vector<std::string> warnings;  // approximations made while loading, for the user
};

}  // namespace nearfar
