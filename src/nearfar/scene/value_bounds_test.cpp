// The value bounds (value_bounds.h) and the reproducers of issue 12: inputs whose finite numbers
// overflowed the scene's arithmetic into Inf/NaN rays (Embree aborted on them). Each is now an
// Error at load naming where and what was expected; none aborts.
#include "nearfar/scene/value_bounds.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "nearfar/image/image_io.h"
#include "nearfar/scene/gltf/gltf_scene.h"
#include "nearfar/scene/json_scene.h"
#include "nearfar/scene/loaders/mesh_loader.h"
#include "nearfar/scene/pbrt/pbrt_scene.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/log.h"
#include "tests/file_helpers.h"

namespace nearfar {
namespace {

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The message of the Error `f` throws ("" when it throws nothing; any other exception fails).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ValueBounds, CoordinatesAndPoints) {
  EXPECT_EQ(coordinate_problem(1e9), "");
  EXPECT_EQ(coordinate_problem(-1e9), "");
  EXPECT_CONTAINS(coordinate_problem(1.0000001e9), "outside the supported extent");
  EXPECT_CONTAINS(coordinate_problem(kNaN), "not finite");
  EXPECT_EQ(point_problem({1e9f, -1e9f, 0}), "");
  EXPECT_CONTAINS(point_problem({0, 2147483648.0f, 0}), "outside the supported extent |x|, |y|, |z| <= 1e+09");
  EXPECT_CONTAINS(point_problem({0, kInf, 0}), "not finite");
  // The worst case the bound allows keeps fourth powers of distances finite in float.
  const float d = 2 * kMaxCoordinate, d2 = 3 * d * d;
  EXPECT_TRUE(std::isfinite(d2 * d2));
}

TEST(ValueBounds, Directions) {
  EXPECT_EQ(direction_problem({0, 1e-18f, 0}), "");
  EXPECT_EQ(direction_problem({1e18f, -1e18f, 1e18f}), "");
  EXPECT_CONTAINS(direction_problem({0, 0, 0}), "zero length");
  EXPECT_CONTAINS(direction_problem({1e-19f, 0, 0}), "largest |component| in [1e-18, 1e+18]");
  EXPECT_CONTAINS(direction_problem({0, 3.4e38f, 0}), "largest |component|");
  EXPECT_CONTAINS(direction_problem({kNaN, 1, 0}), "not finite");
  // At the lower bound the squared length is still a normal float, so normalising works.
  const Vec3f n = normalize(Vec3f(1e-18f, 1e-18f, 1e-18f));
  EXPECT_NEAR(length(n), 1.0f, 1e-6f);
}

TEST(ValueBounds, LengthsRadiometricImages) {
  EXPECT_EQ(length_problem(1e9), "");
  EXPECT_CONTAINS(length_problem(0), "outside (0, 1e+09]");
  EXPECT_CONTAINS(length_problem(1e30), "outside (0, 1e+09]");
  EXPECT_EQ(radiometric_problem(Rgb(1e15f)), "");
  EXPECT_CONTAINS(radiometric_problem(Rgb(1, 2e15f, 0)), "expected components in [0, 1e+15]");
  EXPECT_CONTAINS(radiometric_problem(Rgb(-1, 0, 0)), "expected components in [0");
  EXPECT_CONTAINS(radiometric_problem(double(kInf)), "outside [0, 1e+15]");
  Image im(4, 2, 3);
  EXPECT_EQ(image_values_problem(im), "");
  im.at(3, 1, 2) = kInf;
  EXPECT_CONTAINS(image_values_problem(im), "pixel (3, 1) channel 2 has value inf");
}

TEST(ValueBounds, Transforms) {
  EXPECT_EQ(transform_problem(Transform::scale(Vec3f(1e12f))), "");
  EXPECT_EQ(transform_problem(Transform::translate({1e9f, 0, 0})), "");
  EXPECT_CONTAINS(transform_problem(Transform::scale(Vec3f(1e30f))), "the matrix has entry 1e+30 at row 0, column 0");
  EXPECT_CONTAINS(transform_problem(Transform::scale(Vec3f(1e-13f))), "the inverse matrix has entry");
}

TEST(ValueBounds, Cameras) {
  CameraDescription c;
  EXPECT_EQ(camera_problem(c), "");
  c.target = c.origin;
  EXPECT_CONTAINS(camera_problem(c), "target: must differ from origin");
  c = CameraDescription{};
  c.up = {0, 0, 1};  // parallel to the view (0, 0, -5)
  EXPECT_CONTAINS(camera_problem(c), "up: (0, 0, 1) is parallel to the view direction");
  c.up = {0, 1e-7f, 1};  // sine 1e-7: still parallel for the frame's cross product
  EXPECT_CONTAINS(camera_problem(c), "parallel");
  c = CameraDescription{};
  c.up = {0, 0, 0};
  EXPECT_CONTAINS(camera_problem(c), "up: direction (0, 0, 0) has zero length");
  for (float fov : {0.0f, 180.0f, -1.0f, kNaN}) {
    c = CameraDescription{};
    c.fov_y_degrees = fov;
    EXPECT_CONTAINS(camera_problem(c), "fov:");
  }
  c = CameraDescription{};
  c.width = 0;
  EXPECT_CONTAINS(camera_problem(c), "resolution: 0x480 is outside [1, 16384]");
  c = CameraDescription{};
  c.origin = {0, 0, 1e20f};
  EXPECT_CONTAINS(camera_problem(c), "origin: point (0, 0, 1e+20) is outside");
}

// --- The reproducers, one per format and kind of value --------------------------------------

std::string json_error(const std::string& text) {
  return error_of([&] { parse_json_scene(parse_json(text, "bad.json"), "bad.json", ""); });
}

const char* kShapes =
    R"("shapes": [{"type": "rectangle"}], "lights": [{"type": "point", "position": [0, 3, 0]}])";

TEST(ValueBoundsReproducers, JsonVertexOf1e20) {
  const std::string e = json_error(std::string(R"({"camera": {"origin": [0, 1, 5], "target": [0, 0, 0]},
 "shapes": [{"type": "triangles", "positions": [99999999999999999999, 0, 0,  0, 1, 0,  0, 0, 1],
             "indices": [0, 1, 2]}]})"));
  EXPECT_CONTAINS(e, "bad.json:2: shapes[0].positions: vertex 0: point (1e+20, 0, 0) is outside the supported extent");
}

TEST(ValueBoundsReproducers, JsonCameraValueOf1e20) {
  const std::string e = json_error(std::string(R"({"camera": {"origin": [0, 1, 99999999999999999999],
 "target": [0, 0, 0]}, )") + kShapes + "}");
  EXPECT_CONTAINS(e, "bad.json:1: scene.camera.origin: point (0, 1, 1e+20) is outside the supported extent");
}

TEST(ValueBoundsReproducers, JsonDegenerateCameraAndDirections) {
  EXPECT_CONTAINS(json_error(std::string(R"({"camera": {"origin": [1, 2, 3], "target": [1, 2, 3]}, )") + kShapes + "}"),
                  "camera.target: target: must differ from origin");
  EXPECT_CONTAINS(json_error(std::string(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0], "up": [0, 0, 2]}, )") +
                             kShapes + "}"),
                  "camera.up: up: (0, 0, 2) is parallel to the view direction");
  EXPECT_CONTAINS(json_error(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]}, "shapes": [{"type": "rectangle"}],
 "lights": [{"type": "directional", "direction": [0, 1e-30, 0]}]})"),
                  "lights[0].direction: direction (0, 1e-30, 0): expected its largest |component| in [1e-18, 1e+18]");
  EXPECT_CONTAINS(json_error(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]}, "shapes": [{"type": "rectangle"}],
 "lights": [{"type": "point", "position": [0, 3, 0], "intensity": 1e20}]})"),
                  "lights[0].intensity: colour (1e+20, 1e+20, 1e+20): expected components in [0, 1e+15]");
  EXPECT_CONTAINS(json_error(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
 "shapes": [{"type": "sphere", "radius": 1e30}]})"),
                  "shapes[0].radius: length 1e+30 is outside (0, 1e+09]");
  EXPECT_CONTAINS(json_error(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
 "shapes": [{"type": "rectangle", "transform": {"scale": 1e30}}]})"),
                  "transform: the matrix has entry 1e+30");
}

TEST(ValueBoundsReproducers, JsonTransformMapsVerticesOutside) {
  // Each step and the matrix are in bounds, but the vertices land at 1e12 in world space.
  const SceneDescription d = parse_json_scene(parse_json(std::string(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
 "shapes": [{"type": "rectangle", "name": "big", "transform": {"scale": 1e12}}], "lights": [{"type": "point", "position": [0, 3, 0]}]})"),
                                                         "big.json"), "big.json", "");
  const std::string e = error_of([&] { Scene::build(d, Logger()); });
  EXPECT_CONTAINS(e, "big: vertex 0 in world space (after the shape's transform): point (-1e+12, -1e+12, 0) is outside");
}

std::string pbrt_error(const std::string& world) {
  const std::string text = std::string("LookAt 0 1 5  0 1 0  0 1 0\nCamera \"perspective\"\n") +
                           "Film \"rgb\" \"integer xresolution\" [32] \"integer yresolution\" [24]\nWorldBegin\n" + world +
                           "\nShape \"trianglemesh\" \"point3 P\" [-1 0 -1 1 0 -1 1 0 1] \"integer indices\" [0 1 2]\n";
  return error_of([&] { parse_pbrt_scene(text, "bad.pbrt", ""); });
}

TEST(ValueBoundsReproducers, PbrtDistantLightFrom3p4e38) {
  EXPECT_CONTAINS(pbrt_error(R"(LightSource "distant" "point3 from" [0 3.4e38 0] "point3 to" [0 0 0])"),
                  "bad.pbrt:5:1: LightSource \"distant\": \"from\": point (0, 3.4e+38, 0) is outside the supported extent");
}

TEST(ValueBoundsReproducers, PbrtLookAtEyeAt2147483648) {
  const std::string text = "LookAt 2147483648 1 5  0 1 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n"
                           "Shape \"trianglemesh\" \"point3 P\" [-1 0 -1 1 0 -1 1 0 1] \"integer indices\" [0 1 2]\n";
  EXPECT_CONTAINS(error_of([&] { parse_pbrt_scene(text, "bad.pbrt", ""); }),
                  "bad.pbrt:1:1: LookAt: the eye: point (2.14748e+09, 1, 5) is outside the supported extent");
}

TEST(ValueBoundsReproducers, PbrtScaleTranslateRadiusAndIntensity) {
  EXPECT_CONTAINS(pbrt_error("Scale 1e30 1 1"), "bad.pbrt:5:1: Scale: the matrix has entry 1e+30");
  EXPECT_CONTAINS(pbrt_error("Scale 1e9 1 1\nScale 1e9 1 1"),
                  "bad.pbrt:6:1: Scale: the current transform after it: the matrix has entry 1e+18");
  EXPECT_CONTAINS(pbrt_error("Translate 0 0 5e9"), "bad.pbrt:5:1: Translate: point (0, 0, 5e+09) is outside");
  EXPECT_CONTAINS(pbrt_error(R"(Shape "sphere" "float radius" [1e20])"), "Shape \"sphere\": \"radius\": length 1e+20 is outside");
  const std::string intensity = pbrt_error(R"(LightSource "point" "rgb I" [1 1 1] "float scale" [1e30])");
  EXPECT_CONTAINS(intensity, "bad.pbrt:5:1: LightSource \"point\": I times scale: colour (");
  EXPECT_CONTAINS(intensity, "expected components in [0, 1e+15]");
  EXPECT_CONTAINS(pbrt_error(R"(Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 3e9 0] "integer indices" [0 1 2])"),
                  "bad.pbrt:5:1: vertex 2: point (0, 3e+09, 0) is outside");
}

TEST(ValueBoundsReproducers, PbrtDegenerateCamera) {
  const auto camera_error = [](const std::string& head) {
    return error_of([&] { parse_pbrt_scene(head + "\nWorldBegin\nShape \"sphere\"\n", "cam.pbrt", ""); });
  };
  EXPECT_CONTAINS(camera_error("LookAt 0 0 0  0 0 0  0 1 0\nCamera \"perspective\""),
                  "cam.pbrt:1:1: LookAt: the eye and the look-at point are the same");
  EXPECT_CONTAINS(camera_error("LookAt 0 0 0  0 1 0  0 1 0\nCamera \"perspective\""),
                  "LookAt: the up vector is parallel to the viewing direction");
  EXPECT_CONTAINS(camera_error("Camera \"perspective\" \"float fov\" [180]"), "fov 180 is outside (0, 180)");
}

// A .gltf with one triangle whose POSITION accessor holds `x` as vertex 0's x; `node` is the
// node object, `count` the accessor's element count.
std::filesystem::path write_gltf(const std::filesystem::path& dir, float x, const std::string& node = R"({"mesh": 0})",
                                 const std::string& count = "3") {
  const float p[9] = {x, 0, 0, 0, 0, 1, 0, 1, 0};
  std::string bytes(reinterpret_cast<const char*>(p), sizeof p);
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (size_t i = 0; i < bytes.size(); i += 3) {  // 36 bytes: no padding
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    b64 += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  const auto path = dir / "bad.gltf";
  std::ofstream(path) << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [)" << node << R"(], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
 "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" << b64 << R"("}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" << count << R"(, "type": "VEC3"}]})";
  return path;
}

class ValueBoundsGltf : public testing::TempDirTest {};

TEST_F(ValueBoundsGltf, AccessorValueOf1e20) {
  EXPECT_EQ(error_of([&] { load_gltf_scene(write_gltf(dir_, 1.0f)); }), "");
  const std::string e = error_of([&] { load_gltf_scene(write_gltf(dir_, 1e20f)); });
  EXPECT_CONTAINS(e, "bad.gltf:5: meshes[0].primitives[0].POSITION: accessor 0, vertex 0: point (1e+20, 0, 0) is outside");
}

TEST_F(ValueBoundsGltf, NodeTransformsAndAccessorCounts) {
  EXPECT_CONTAINS(error_of([&] { load_gltf_scene(write_gltf(dir_, 1.0f, R"({"mesh": 0, "translation": [1e20, 0, 0]})")); }),
                  "bad.gltf:2: nodes[0].translation: point (1e+20, 0, 0) is outside");
  EXPECT_CONTAINS(error_of([&] { load_gltf_scene(write_gltf(dir_, 1.0f, R"({"mesh": 0, "scale": [1e30, 1, 1]})")); }),
                  "nodes[0] (scale, rotation, translation): the matrix has entry 1e+30");
  // A count that the 36-byte buffer cannot back is refused before anything is allocated.
  EXPECT_CONTAINS(error_of([&] { load_gltf_scene(write_gltf(dir_, 1.0f, R"({"mesh": 0})", "4000000000")); }),
                  "accessor 0 (4000000000 elements) reads past the end of its buffer view 0 (36 bytes");
}

class ValueBoundsFiles : public testing::TempDirTest {};

TEST_F(ValueBoundsFiles, ObjAndPlyVerticesOutsideTheExtent) {
  EXPECT_CONTAINS(error_of([&] { load_mesh(write("big.obj", "v 0 0 0\nv 1 0 0\nv 0 99999999999999999999 0\nf 1 2 3\n")); }),
                  "vertex 2: point (0, 1e+20, 0) is outside the supported extent");
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n2e9 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_CONTAINS(error_of([&] { load_mesh(write("big.ply", ply)); }), "vertex 1: point (2e+09, 0, 0) is outside");
}

TEST_F(ValueBoundsFiles, EnvironmentMapAndTexturePixels) {
  Image map(4, 2, 3);
  map.at(2, 1, 0) = std::numeric_limits<float>::infinity();
  write_pfm(file("env.pfm"), map);
  const std::string scene = std::string(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]}, )") + kShapes +
                            R"(, "environment": {"file": "env.pfm"}})";
  const SceneDescription d = parse_json_scene(parse_json(scene, "env.json"), "env.json", dir_);
  EXPECT_CONTAINS(error_of([&] { Scene::build(d, Logger()); }), "env.pfm: pixel (2, 1) channel 0 has value inf");
  const std::string textured = std::string(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
 "materials": {"m": {"albedo_texture": "env.pfm"}}, "shapes": [{"type": "rectangle", "material": "m"}]})");
  const SceneDescription t = parse_json_scene(parse_json(textured, "tex.json"), "tex.json", dir_);
  EXPECT_CONTAINS(error_of([&] { Scene::build(t, Logger()); }), "texture: pixel (2, 1) channel 0 has value inf");
}

}  // namespace
}  // namespace nearfar
