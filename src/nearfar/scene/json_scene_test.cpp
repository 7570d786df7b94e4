// The native JSON scene format: every documented key, and bad input with file and line.
#include "nearfar/scene/json_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "nearfar/math/vec.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

SceneDescription parse(const std::string& text) {
  return parse_json_scene(parse_json(text, "scene.json"), "scene.json", ".");
}

// The message of the Error that parsing `text` throws ("" when it does not throw).
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kCamera = R"("camera": {"origin": [0, 0, 5], "target": [0, 0, 0]})";

TEST(JsonScene, EveryCameraKey) {
  const auto d = parse(R"({
    "camera": {"origin": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "fov": 55, "resolution": [320, 200]},
    "shapes": [{"type": "rectangle"}]})");
  EXPECT_EQ(d.camera.origin, Vec3f(1, 2, 3));
  EXPECT_EQ(d.camera.target, Vec3f(0, 1, 0));
  EXPECT_EQ(d.camera.up, Vec3f(0, 0, 1));
  EXPECT_EQ(d.camera.fov_y_degrees, 55);
  EXPECT_EQ(d.camera.width, 320);
  EXPECT_EQ(d.camera.height, 200);
}

TEST(JsonScene, ShapesMaterialsLightsEnvironmentRender) {
  const auto d = parse(std::string("{") + kCamera + R"(,
    "materials": {"red": {"albedo": [0.8, 0.1, 0.1]}, "grey": {"albedo": 0.3}},
    "shapes": [
      {"type": "triangles", "name": "tri", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1, 2],
       "normals": [0,0,1, 0,0,1, 0,0,1], "uvs": [0,0, 1,0, 0,1], "material": "red"},
      {"type": "rectangle", "emission": [1, 2, 3], "two_sided": true, "material": {"albedo": 0.9},
       "transform": [{"scale": 2}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1, 0]}]},
      {"type": "box", "inward": true, "material": "grey"},
      {"type": "sphere", "center": [1, 1, 1], "radius": 0.5, "subdivisions": 1},
      {"type": "disk", "segments": 8, "transform": {"matrix": [1,0,0,5, 0,1,0,0, 0,0,1,0, 0,0,0,1]}}],
    "lights": [
      {"type": "directional", "direction": [0, -1, 0], "irradiance": [3, 3, 3], "angular_diameter": 0.53},
      {"type": "point", "position": [0, 2, 0], "intensity": 5}],
    "environment": {"radiance": [0.1, 0.2, 0.3], "scale": 2},
    "render": {"spp": 32, "integrator": "path"}})");
  ASSERT_EQ(d.shapes.size(), 5u);
  EXPECT_EQ(d.shapes[0].name, "tri");
  EXPECT_EQ(d.shapes[0].mesh.normals.size(), 3u);
  EXPECT_EQ(d.shapes[0].mesh.uvs.size(), 3u);
  EXPECT_EQ(d.materials[size_t(d.shapes[0].material)].albedo, Rgb(0.8f, 0.1f, 0.1f));
  EXPECT_EQ(d.shapes[1].emission, Rgb(1, 2, 3));
  EXPECT_TRUE(d.shapes[1].two_sided_emission);
  EXPECT_FLOAT_EQ(d.materials[size_t(d.shapes[1].material)].albedo.x, 0.9f);
  // scale 2, then rotate +90 about x (y -> z), then translate y by 1: (1, 1, 0) -> (2, 1, 2).
  const Vec3f p = d.shapes[1].to_world.point({1, 1, 0});
  EXPECT_NEAR(p.x, 2, 1e-5);
  EXPECT_NEAR(p.y, 1, 1e-5);
  EXPECT_NEAR(p.z, 2, 1e-5);
  EXPECT_EQ(d.shapes[2].mesh.triangle_count(), 12u);
  EXPECT_EQ(d.shapes[3].mesh.triangle_count(), 80u);
  EXPECT_NEAR(length(d.shapes[3].mesh.positions[0] - Vec3f(1, 1, 1)), 0.5f, 1e-5);
  EXPECT_EQ(d.shapes[4].to_world.point({0, 0, 0}), Vec3f(5, 0, 0));
  ASSERT_EQ(d.lights.size(), 2u);
  EXPECT_EQ(d.lights[0].directional.irradiance, Rgb(3.0f));
  EXPECT_FLOAT_EQ(d.lights[0].directional.angular_diameter_degrees, 0.53f);
  EXPECT_EQ(d.lights[1].point.intensity, Rgb(5.0f));
  ASSERT_TRUE(d.environment.has_value());
  EXPECT_EQ(d.environment->radiance, Rgb(0.2f, 0.4f, 0.6f));
  EXPECT_EQ(d.render.spp, 32);
}

TEST(JsonScene, MeshFilesAndTexturesResolveAgainstTheSceneFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "nearfar_json_scene_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  std::ofstream(dir / "scene.json") << std::string("{") + kCamera +
      R"(, "shapes": [{"type": "mesh", "file": "tri.obj", "material": "m"}],
          "materials": {"m": {"albedo": 0.5}}})";
  const auto d = load_json_scene(dir / "scene.json");
  ASSERT_EQ(d.shapes.size(), 1u);
  EXPECT_EQ(d.shapes[0].mesh.triangle_count(), 1u);
  EXPECT_EQ(d.shapes[0].mesh.uvs.size(), 3u);
}

TEST(JsonScene, UnknownKeyNamesLineAndClosestKey) {
  const std::string e = error_of("{\n" + std::string(kCamera) + ",\n\"shapes\": [{\"type\": \"rectangle\",\n \"materal\": \"x\"}]}");
  EXPECT_NE(e.find("scene.json:4"), std::string::npos) << e;
  EXPECT_NE(e.find("materal"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'material'"), std::string::npos) << e;
}

TEST(JsonScene, WrongTypesAndRangesAreErrors) {
  EXPECT_NE(error_of(R"({"camera": {"origin": [0, 0], "target": [0, 0, 0]}, "shapes": [{"type": "rectangle"}]})")
                .find("expected 3 numbers"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "rectangle", "material": {"albedo": -1}}]})")
                .find(">= 0"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "cone"}]})").find("expected one of"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "rectangle", "material": "nope"}]})")
                .find("unknown material"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": []})").find("no shapes"), std::string::npos);
  EXPECT_NE(error_of(R"({"shapes": [{"type": "rectangle"}]})").find("camera"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "rectangle"}], "lights": [{"type": "laser"}]})")
                .find("expected one of"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "rectangle", "transform": {"scale": 0}}]})")
                .find("non-zero"), std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"origin": [0, 0, 5], "target": [0, 0, 5]}, "shapes": [{"type": "rectangle"}]})")
                .find("must differ"), std::string::npos);
}

TEST(JsonScene, MalformedJsonNamesLineAndColumn) {
  const std::string e = error_of("{\n  \"camera\": {\n    \"origin\": [0, 0, 5],,\n  }\n}");
  EXPECT_NE(e.find("scene.json:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
}

TEST(JsonScene, InlineMeshErrorsAreClear) {
  auto with_triangles = [](const std::string& body) {
    return error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "triangles", )" + body + "}]}");
  };
  EXPECT_NE(with_triangles(R"("positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0, 1, 7])").find("vertex index 7"), std::string::npos);
  EXPECT_NE(with_triangles(R"("positions": [0,0,0, 1,0,0, 0,1], "indices": [0, 1, 2])").find("triples"), std::string::npos);
  EXPECT_NE(with_triangles(R"("positions": [0,0,0, 0,0,0, 0,0,0], "indices": [0, 1, 2])").find("no valid triangles"), std::string::npos);
}

TEST(JsonScene, MissingFilesAreErrorsNamingThem) {
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "mesh", "file": "no/such.obj"}]})")
                .find("no/such.obj"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + R"(, "shapes": [{"type": "rectangle", "material": {"albedo_texture": "none.png"}}]})")
                .find("none.png"), std::string::npos);
  try {
    load_json_scene("/nonexistent/scene.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json"), std::string::npos);
  }
}

TEST(JsonScene, RenderCropMaxDepthAndFilter) {
  const std::string shapes = R"(, "shapes": [{"type": "rectangle"}], )";
  auto d = parse(std::string("{") + kCamera + shapes +
                 R"("render": {"crop": [1, 2, 30, 40], "max_depth": 3, "filter": {"type": "mitchell", "radius": 2}}})");
  ASSERT_TRUE(d.render.crop && d.render.max_depth && d.render.filter);
  EXPECT_EQ(*d.render.crop, (std::array<int, 4>{1, 2, 30, 40}));
  EXPECT_EQ(*d.render.max_depth, 3);
  EXPECT_EQ(d.render.filter->type, FilterType::kMitchell);
  EXPECT_FLOAT_EQ(d.render.filter->radius, 2.0f);
  d = parse(std::string("{") + kCamera + shapes + R"("render": {}})");
  EXPECT_FALSE(d.render.crop || d.render.max_depth || d.render.filter);
  EXPECT_NE(error_of(std::string("{") + kCamera + shapes + R"("render": {"crop": [5, 0, 5, 4]}})").find("x0 < x1"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + shapes + R"("render": {"crop": [0.5, 0, 5, 4]}})").find("four integers"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kCamera + shapes + R"("render": {"filter": {"type": "sinc"}}})").find("unknown value 'sinc'"),
            std::string::npos);
}

TEST(JsonScene, NonFiniteNumbersAreRejected) {
  // JSON has no NaN literal; a huge exponent overflows to infinity and must not pass.
  EXPECT_NE(error_of(R"({"camera": {"origin": [0, 0, 1e999], "target": [0, 0, 0]}, "shapes": [{"type": "rectangle"}]})"),
            "");
}

TEST(JsonScene, MirroringTransformKeepsFrontFaces) {
  // scale(-1, 1, 1) mirrors the rectangle; the built scene must keep its emission facing +z.
  auto scene = testing::scene_from_json(R"({
    "camera": {"origin": [0, 0, 3], "target": [0, 0, 0], "fov": 10, "resolution": [4, 4]},
    "shapes": [{"type": "rectangle", "emission": 1, "transform": {"scale": [-1, 1, 1]}}]})");
  const auto result = testing::render_scene(*scene, "path", Json::object(), 1);
  EXPECT_FLOAT_EQ(result.image.at(2, 2, 0), 1.0f);
}

}  // namespace
}  // namespace nearfar
