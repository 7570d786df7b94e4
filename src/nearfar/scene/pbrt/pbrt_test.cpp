// The pbrt-v4 importer: parsing, the transformation state, camera handedness and fov, light
// units, materials, shapes and error messages, on small purpose-built scenes with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "nearfar/image/image_io.h"
#include "nearfar/scene/convert.h"
#include "nearfar/scene/pbrt/pbrt_scene.h"
#include "nearfar/scene/pbrt/pbrt_spectrum.h"
#include "nearfar/scene/pbrt/ply_writer.h"
#include "nearfar/math/rng.h"
#include "tests/render_helpers.h"

namespace nearfar {
namespace {

using testing::channel_stats;
using testing::render_scene;

// A fresh directory for files a test writes.
std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("nearfar_pbrt_test_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

SceneDescription pbrt(const std::string& text, const std::filesystem::path& dir = ".") {
  return parse_pbrt_scene(text, "test.pbrt", dir);
}

std::unique_ptr<Scene> build(SceneDescription d) { return Scene::build(std::move(d), testing::quiet_logger()); }

// The message of the Error that `f` throws ("" when it does not throw).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

bool any_warning(const SceneDescription& d, const std::string& part) {
  for (const auto& w : d.warnings)
    if (contains(w, part)) return true;
  return false;
}

Vec3f shape_point(const SceneDescription& d, size_t shape, Vec3f p) { return d.shapes.at(shape).to_world.point(p); }

void expect_near(Vec3f a, Vec3f b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

const char* kTriangle = R"(Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2])";
// A camera whose image right is the world's right (pbrt's default camera, identity CTM, is
// mirrored with respect to a right-handed world, and the importer then mirrors the scene):
// scenes that check world positions use this one.
const std::string kCamera = "Scale -1 1 1\nCamera \"perspective\"\n";

// ---- the transformation state --------------------------------------------------------------------

TEST(PbrtTransforms, CtmComposesLikePbrt) {
  // CTM = Translate * Scale: object points are scaled first.
  auto d = pbrt(kCamera + std::string("WorldBegin\nTranslate 1 2 3\nScale 2 2 2\n") + kTriangle);
  expect_near(shape_point(d, 0, {1, 0, 0}), {3, 2, 3});
  // Rotate is right-handed about its axis: +x by 90 degrees about +z goes to +y.
  d = pbrt(kCamera + std::string("WorldBegin\nRotate 90 0 0 1\n") + kTriangle);
  expect_near(shape_point(d, 0, {1, 0, 0}), {0, 1, 0});
  // Transform takes 16 numbers column by column (the translation is the last four but one).
  d = pbrt(kCamera + std::string("WorldBegin\nTransform [1 0 0 0  0 1 0 0  0 0 1 0  5 6 7 1]\n") + kTriangle);
  expect_near(shape_point(d, 0, {0, 0, 0}), {5, 6, 7});
  // ConcatTransform post-multiplies; Identity resets.
  d = pbrt(kCamera + std::string("WorldBegin\nTranslate 1 0 0\nConcatTransform [2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1]\n") + kTriangle +
           "\nIdentity\n" + kTriangle);
  expect_near(shape_point(d, 0, {1, 1, 1}), {3, 2, 2});
  expect_near(shape_point(d, 1, {1, 1, 1}), {1, 1, 1});
}

TEST(PbrtTransforms, AttributesAndNamedCoordinateSystems) {
  auto d = pbrt(std::string(R"(
    Scale -1 1 1
    LookAt 0 0 0  0 0 1  0 1 0
    Camera "perspective"
    WorldBegin
    AttributeBegin
      Translate 10 0 0
      CoordinateSystem "moved"
    AttributeEnd
    )") + kTriangle + R"(
    TransformBegin
      CoordSysTransform "moved"
      )" + kTriangle + R"(
    TransformEnd
    AttributeBegin
      CoordSysTransform "camera"
      Translate 0 0 5
      )" + kTriangle + R"(
    AttributeEnd
    )");
  ASSERT_EQ(d.shapes.size(), 3u);
  expect_near(shape_point(d, 0, {0, 0, 0}), {0, 0, 0});   // AttributeEnd restored the CTM
  expect_near(shape_point(d, 1, {0, 0, 0}), {10, 0, 0});  // the named system
  // "camera" is world-from-camera: 5 units in front of the camera.
  expect_near(shape_point(d, 2, {0, 0, 0}), {0, 0, 5});
}

TEST(PbrtTransforms, ObjectInstancesAreFlattened) {
  auto d = pbrt(kCamera + std::string(R"(
    WorldBegin
    ObjectBegin "tri"
      Translate 0 0 1
      )") + kTriangle + R"(
    ObjectEnd
    )" + kTriangle + R"(
    AttributeBegin
      Translate 5 0 0
      ObjectInstance "tri"
    AttributeEnd
    Translate 0 7 0
    ObjectInstance "tri"
    )");
  ASSERT_EQ(d.shapes.size(), 3u);
  expect_near(shape_point(d, 1, {0, 0, 0}), {5, 0, 1});  // instance transform * definition CTM
  expect_near(shape_point(d, 2, {0, 0, 0}), {0, 7, 1});
  // ObjectBegin implies AttributeBegin: the Translate inside does not leak out.
  expect_near(shape_point(d, 0, {0, 0, 0}), {0, 0, 0});
}

// ---- the camera ----------------------------------------------------------------------------------

// A black room with one small emitting square off to one side; returns the mean of the left and
// right image halves.
std::pair<double, double> left_right(const std::string& camera_lines, float emitter_x) {
  const std::string text = camera_lines + R"(
    Film "rgb" "integer xresolution" 32 "integer yresolution" 16
    Camera "perspective" "float fov" 40
    WorldBegin
    AttributeBegin
      AreaLightSource "diffuse" "rgb L" [1 1 1] "bool twosided" true
      Translate )" + std::to_string(emitter_x) + R"( 0 5
      Shape "bilinearmesh" "point3 P" [-0.5 -0.5 0  0.5 -0.5 0  -0.5 0.5 0  0.5 0.5 0]
    AttributeEnd)";
  auto scene = build(pbrt(text));
  const auto result = render_scene(*scene, "path", Json{{"max_depth", 1}}, 4);
  double left = 0, right = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) (x < 16 ? left : right) += result.image.at(x, y, 0);
  return {left, right};
}

// pbrt's raster x grows with camera-space +x. LookAt 0 0 0 -> 0 0 1 (up +y) puts camera +x at
// world +x, which is the viewer's *left* in a right-handed world: pbrt draws an object at world
// +x on the right of its image, and so must nearfar (the importer mirrors the world).
TEST(PbrtCamera, CameraSpacePlusXIsImageRight) {
  const auto [left, right] = left_right("LookAt 0 0 0  0 0 1  0 1 0", 1.0f);
  EXPECT_GT(right, 10 * (left + 1e-3));
  const auto [left2, right2] = left_right("LookAt 0 0 0  0 0 1  0 1 0", -1.0f);
  EXPECT_GT(left2, 10 * (right2 + 1e-3));
}

// The Bitterli scenes begin with "Scale -1 1 1" before LookAt: camera-space +x is then world -x,
// and the object at world +x moves to the left of the image (as in pbrt).
TEST(PbrtCamera, ScaleMinusOneBeforeLookAtFlipsTheImage) {
  const auto [left, right] = left_right("Scale -1 1 1\nLookAt 0 0 0  0 0 1  0 1 0", 1.0f);
  EXPECT_GT(left, 10 * (right + 1e-3));
}

// pbrt-v4's fov spans the shorter image axis.
TEST(PbrtCamera, FovIsForTheShorterAxis) {
  auto wide = pbrt(std::string("Film \"rgb\" \"integer xresolution\" 200 \"integer yresolution\" 100\n"
                               "Camera \"perspective\" \"float fov\" 30\nWorldBegin\n") + kTriangle);
  EXPECT_FLOAT_EQ(wide.camera.fov_y_degrees, 30.0f);
  auto tall = pbrt(std::string("Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 200\n"
                               "Camera \"perspective\" \"float fov\" 30\nWorldBegin\n") + kTriangle);
  EXPECT_NEAR(tall.camera.fov_y_degrees, 2 * std::atan(2 * std::tan(15 * kPi / 180)) * 180 / kPi, 1e-4);
  EXPECT_EQ(tall.camera.width, 100);
  EXPECT_EQ(tall.camera.height, 200);
}

// The same, rendered: a portrait camera with fov 40 sees exactly x in [-tan 20, tan 20] at
// distance 1. An emitter 0.9 as wide leaves the edge columns dark; one 1.02 as wide fills it all.
TEST(PbrtCamera, PortraitFovRendersTheHorizontalExtent) {
  auto render_width = [](float fraction) {
    const float half = std::tan(20 * kPi / 180) * fraction;
    const std::string text = concat(R"(
      LookAt 0 0 0  0 0 1  0 1 0
      Film "rgb" "integer xresolution" 20 "integer yresolution" 40
      Camera "perspective" "float fov" 40
      WorldBegin
      AreaLightSource "diffuse" "rgb L" [1 1 1] "bool twosided" true
      Shape "bilinearmesh" "point3 P" [)", -half, " -10 1 ", half, " -10 1 ", -half, " 10 1 ", half, " 10 1]");
    auto scene = build(pbrt(text));
    return render_scene(*scene, "path", Json{{"max_depth", 0}}, 16).image;
  };
  const Image narrow = render_width(0.9f), wide = render_width(1.02f);
  double edge = 0, centre = 0;
  for (int y = 0; y < 40; ++y) {
    edge += narrow.at(0, y, 0) + narrow.at(19, y, 0);
    centre += narrow.at(10, y, 0);
  }
  EXPECT_NEAR(centre / 40, 1.0, 1e-6);
  EXPECT_LT(edge / 80, 0.2);  // the outer 10% of the width is not covered
  EXPECT_NEAR(channel_stats(wide, 0).min, 1.0, 1e-6);
}

TEST(PbrtCamera, FilmSamplerAndDefaults) {
  auto d = pbrt(std::string("Sampler \"halton\" \"integer pixelsamples\" 7\nWorldBegin\n") + kTriangle);
  EXPECT_EQ(d.render.spp, 7);
  EXPECT_EQ(d.camera.width, 1280);  // pbrt-v4's default film
  EXPECT_EQ(d.camera.height, 720);
  EXPECT_FLOAT_EQ(d.camera.fov_y_degrees, 90.0f);
  d = pbrt(std::string("Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 50 "
                       "\"float cropwindow\" [0.25 0.75 0 0.5]\nWorldBegin\n") + kTriangle);
  ASSERT_TRUE(d.render.crop);
  EXPECT_EQ(*d.render.crop, (std::array<int, 4>{25, 0, 75, 25}));  // ceil(resolution * window), as pbrt-v4
  EXPECT_FALSE(d.render.max_depth);
  EXPECT_FALSE(d.render.filter);
}

TEST(PbrtCamera, PixelBoundsWinOverCropWindowAndAreClamped) {
  const std::string film = "Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 50 ";
  auto d = pbrt(film + "\"integer pixelbounds\" [10 20 5 45] \"float cropwindow\" [0 1 0 1]\nWorldBegin\n" + kTriangle);
  ASSERT_TRUE(d.render.crop);
  EXPECT_EQ(*d.render.crop, (std::array<int, 4>{10, 5, 20, 45}));
  EXPECT_TRUE(any_warning(d, "\"cropwindow\" is ignored since \"pixelbounds\" is also given"));
  d = pbrt(film + "\"integer pixelbounds\" [-5 200 0 10]\nWorldBegin\n" + kTriangle);
  EXPECT_EQ(*d.render.crop, (std::array<int, 4>{0, 0, 100, 10}));
  EXPECT_TRUE(any_warning(d, "pixelbounds extend beyond the 100x50 image; clamped"));
  EXPECT_THROW(pbrt(film + "\"float cropwindow\" [0.5 0.5 0 1]\nWorldBegin\n" + kTriangle), Error);  // empty
  EXPECT_THROW(pbrt(film + "\"integer pixelbounds\" [20 10 0 10]\nWorldBegin\n" + kTriangle), Error);  // degenerate
}

TEST(PbrtCamera, MaxDepthAndPixelFiltersAreApplied) {
  auto d = pbrt(std::string("Integrator \"volpath\" \"integer maxdepth\" 3\nWorldBegin\n") + kTriangle);
  ASSERT_TRUE(d.render.max_depth);
  EXPECT_EQ(*d.render.max_depth, 3);
  d = pbrt(std::string("Integrator \"path\"\nWorldBegin\n") + kTriangle);
  EXPECT_EQ(*d.render.max_depth, 5);  // pbrt-v4's default
  struct Case { const char* directive; FilterType type; float radius, sigma; };
  for (const Case& c : {Case{"PixelFilter \"box\"", FilterType::kBox, 0.5f, 0},
                        Case{"PixelFilter \"gaussian\"", FilterType::kGaussian, 1.5f, 0.5f},
                        Case{"PixelFilter \"gaussian\" \"float sigma\" 0.8 \"float xradius\" 2 \"float yradius\" 2", FilterType::kGaussian, 2.0f, 0.8f},
                        Case{"PixelFilter \"triangle\"", FilterType::kTent, 2.0f, 0},
                        Case{"PixelFilter \"triangle\" \"float xradius\" 1 \"float yradius\" 1", FilterType::kTent, 1.0f, 0},
                        Case{"PixelFilter \"mitchell\"", FilterType::kMitchell, 2.0f, 0},
                        Case{"PixelFilter \"sinc\"", FilterType::kLanczos, 4.0f, 0}}) {
    d = pbrt(std::string(c.directive) + "\nWorldBegin\n" + kTriangle);
    ASSERT_TRUE(d.render.filter) << c.directive;
    EXPECT_EQ(d.render.filter->type, c.type) << c.directive;
    EXPECT_FLOAT_EQ(d.render.filter->radius, c.radius) << c.directive;
    EXPECT_FLOAT_EQ(d.render.filter->sigma, c.sigma) << c.directive;
    EXPECT_FALSE(any_warning(d, "pixel filter")) << c.directive;
  }
  d = pbrt(std::string("PixelFilter \"box\" \"float xradius\" 1 \"float yradius\" 2\nWorldBegin\n") + kTriangle);
  EXPECT_FLOAT_EQ(d.render.filter->radius, 2.0f);
  EXPECT_TRUE(any_warning(d, "different x and y radii"));
  d = pbrt(std::string("PixelFilter \"mitchell\" \"float B\" 0.5\nWorldBegin\n") + kTriangle);
  EXPECT_TRUE(any_warning(d, "Mitchell filter B and C other than 1/3"));
  EXPECT_THROW(pbrt(std::string("PixelFilter \"cubic\"\nWorldBegin\n") + kTriangle), Error);
}

// ---- light units ----------------------------------------------------------------------------------

// pbrt-v4 normalises light spectra to 1 nit, and for an rgb spectrum only the illuminant part: a
// distant light's irradiance on a perpendicular plane is rgb * scale (* illuminance, if given).
TEST(PbrtLights, DistantLightIrradiance) {
  auto d = pbrt(kCamera + std::string(R"(WorldBegin
    LightSource "distant" "rgb L" [2 1 0.5] "float scale" 1.5 "point3 from" [0 0 10] "point3 to" [0 0 0]
    LightSource "distant" "rgb L" [1 1 1] "float illuminance" 7)") + "\n" + kTriangle);
  ASSERT_EQ(d.lights.size(), 2u);
  EXPECT_EQ(d.lights[0].type, LightDescription::Type::kDirectional);
  expect_near(d.lights[0].directional.irradiance, {3, 1.5f, 0.75f});
  expect_near(normalize(d.lights[0].directional.direction), {0, 0, -1});  // travels from -> to
  expect_near(d.lights[1].directional.irradiance, {7, 7, 7});
  expect_near(normalize(d.lights[1].directional.direction), {0, 0, 1});  // default from 0 0 0 to 0 0 1
}

// A diffuse plane of albedo 0.5 lit head-on by that light: L = rho E / pi, exactly.
TEST(PbrtLights, DistantLightRendersRhoEOverPi) {
  auto scene = build(pbrt(R"(
    LookAt 0 0 5  0 0 0  0 1 0
    Film "rgb" "integer xresolution" 8 "integer yresolution" 8
    Camera "perspective" "float fov" 10
    WorldBegin
    LightSource "distant" "rgb L" [2 2 2] "float scale" 1.5 "point3 from" [0 0 1] "point3 to" [0 0 0]
    Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
    Shape "bilinearmesh" "point3 P" [-10 -10 0  10 -10 0  -10 10 0  10 10 0])"));
  const auto s = channel_stats(render_scene(*scene, "path", Json{{"max_depth", 1}}, 4).image, 0);
  EXPECT_NEAR(s.min, 0.5 * 3 / kPi, 1e-4);
  EXPECT_NEAR(s.max, 0.5 * 3 / kPi, 1e-4);
}

TEST(PbrtLights, PointSpotAndBlackbody) {
  auto d = pbrt(kCamera + std::string(R"(WorldBegin
    Translate 0 1 0
    LightSource "point" "rgb I" [1 2 3] "float scale" 2 "point3 from" [1 0 0]
    LightSource "point" "rgb I" [1 1 1] "float power" 100
    LightSource "spot" "rgb I" [4 4 4] "point3 from" [0 0 0] "point3 to" [0 0 -1] "float coneangle" 20 "float conedeltaangle" 4
    LightSource "point" "blackbody I" [6500])") + "\n" + kTriangle);
  ASSERT_EQ(d.lights.size(), 4u);
  expect_near(d.lights[0].point.position, {1, 1, 0});
  expect_near(d.lights[0].point.intensity, {2, 4, 6});
  expect_near(d.lights[1].point.intensity, Rgb(100 / (4 * kPi)), 1e-4f);  // power in W over 4 pi sr
  EXPECT_EQ(d.lights[2].type, LightDescription::Type::kSpot);
  expect_near(d.lights[2].spot.position, {0, 1, 0});
  expect_near(normalize(d.lights[2].spot.direction), {0, 0, -1});
  EXPECT_FLOAT_EQ(d.lights[2].spot.cone_angle_degrees, 20);
  EXPECT_FLOAT_EQ(d.lights[2].spot.cone_delta_degrees, 4);
  // A blackbody light has luminance 1 (times scale) whatever its temperature.
  EXPECT_NEAR(luminance(d.lights[3].point.intensity), 1.0, 2e-3);
  EXPECT_GT(d.lights[3].point.intensity.z, 0.9f);  // 6500 K is close to white
}

TEST(PbrtLights, BlackbodyColours) {
  // CIE illuminant A is a 2856 K Planckian radiator: x = 0.44757, y = 0.40745.
  const Vec2f a = pbrt::blackbody_chromaticity(2856);
  EXPECT_NEAR(a.x, 0.44757, 3e-3);
  EXPECT_NEAR(a.y, 0.40745, 3e-3);
  const Vec2f d65ish = pbrt::blackbody_chromaticity(6504);  // the Planckian locus near D65
  EXPECT_NEAR(d65ish.x, 0.3135, 3e-3);
  EXPECT_NEAR(d65ish.y, 0.3236, 3e-3);
  const Rgb warm = pbrt::blackbody_rgb(2000);
  EXPECT_GT(warm.x, warm.y);
  EXPECT_GT(warm.y, warm.z);
  EXPECT_NEAR(luminance(warm), 1.0, 2e-3);
}

// The spot light: full intensity inside cone - delta, smoothstep to zero at the cone.
TEST(PbrtLights, SpotLightFalloff) {
  SpotLightDescription s;
  s.position = {0, 0, 0};
  s.direction = {0, 0, 1};
  s.intensity = Rgb(2.0f);
  s.cone_angle_degrees = 30;
  s.cone_delta_degrees = 10;
  const SpotLight light(s);
  auto at = [&](float degrees) {
    const float t = degrees * kPi / 180;
    return light.intensity({std::sin(t), 0, std::cos(t)}).x;
  };
  EXPECT_FLOAT_EQ(at(0), 2);
  EXPECT_FLOAT_EQ(at(19.9f), 2);
  EXPECT_EQ(at(30.1f), 0);
  // Half way in cosine between cos 30 and cos 20 the smoothstep is 1/2.
  const float c = 0.5f * (std::cos(30 * kPi / 180) + std::cos(20 * kPi / 180));
  EXPECT_NEAR(light.intensity({std::sqrt(1 - c * c), 0, c}).x, 1.0, 1e-4);
  EXPECT_NEAR(light.power(), luminance(Rgb(2.0f)) * 2 * kPi * ((1 - std::cos(20 * kPi / 180)) +
                                                             0.5 * (std::cos(20 * kPi / 180) - std::cos(30 * kPi / 180))),
              1e-4);
}

// Area lights: L * scale leaves the front face (pbrt's normal side), both with twosided;
// ReverseOrientation flips the side. Seen head-on the pixel value is L exactly.
TEST(PbrtLights, AreaLightRadianceAndSides) {
  auto seen = [](const std::string& attributes, float camera_z) {
    const std::string text = concat("LookAt 0 0 ", camera_z, R"(  0 0 0  0 1 0
      Film "rgb" "integer xresolution" 4 "integer yresolution" 4
      Camera "perspective" "float fov" 10
      WorldBegin
      AttributeBegin
      )", attributes, R"(
        Shape "trianglemesh" "point3 P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] "integer indices" [0 1 2 0 2 3]
      AttributeEnd)");
    auto scene = build(pbrt(text));
    return channel_stats(render_scene(*scene, "path", Json{{"max_depth", 0}}, 1).image, 1).mean;
  };
  const std::string light = R"(AreaLightSource "diffuse" "rgb L" [1 2 3] "float scale" 2)";
  EXPECT_NEAR(seen(light, 5), 4.0, 1e-5);   // counter-clockwise from +z: the normal is +z
  EXPECT_NEAR(seen(light, -5), 0.0, 1e-6);  // the back
  EXPECT_NEAR(seen(light + " \"bool twosided\" true", -5), 4.0, 1e-5);
  EXPECT_NEAR(seen("ReverseOrientation\n" + light, 5), 0.0, 1e-6);
  EXPECT_NEAR(seen("ReverseOrientation\n" + light, -5), 4.0, 1e-5);
  // A mirroring transform keeps the emitting side with the (transformed) normal.
  EXPECT_NEAR(seen("Scale 1 1 -1\n" + light, -5), 4.0, 1e-5);
}

TEST(PbrtLights, AreaLightFollowsShadingNormalsAndPower) {
  // Vertex normals facing -z decide the side, as pbrt faces the geometric normal to them.
  auto d = pbrt(R"(WorldBegin
    AreaLightSource "diffuse" "rgb L" [1 1 1] "float power" 10
    Shape "trianglemesh" "point3 P" [0 0 0 2 0 0 0 2 0] "integer indices" [0 1 2] "normal N" [0 0 -1 0 0 -1 0 0 -1])");
  ASSERT_EQ(d.shapes.size(), 1u);
  const auto& m = d.shapes[0].mesh;
  const Vec3f ng = cross(m.positions[m.indices[1]] - m.positions[m.indices[0]], m.positions[m.indices[2]] - m.positions[m.indices[0]]);
  EXPECT_LT(ng.z, 0);
  // "power" 10 W over area 2, one-sided: L = P / (pi A).
  expect_near(d.shapes[0].emission, Rgb(10 / (kPi * 2)), 1e-5f);
}

TEST(PbrtLights, InfiniteLights) {
  auto d = pbrt(std::string("WorldBegin\nLightSource \"infinite\" \"rgb L\" [0.5 1 2] \"float scale\" 2\n") + kTriangle);
  ASSERT_TRUE(d.environment.has_value());
  expect_near(d.environment->radiance, {1, 2, 4});
  EXPECT_TRUE(d.environment->map.empty());
  // No L: the colour space's illuminant, radiance 1; illuminance E makes L = E / pi.
  d = pbrt(std::string("WorldBegin\nLightSource \"infinite\" \"float illuminance\" 3.14159265\n") + kTriangle);
  expect_near(d.environment->radiance, Rgb(1.0f), 1e-5f);
  // A missing map: a constant with a warning.
  d = pbrt(std::string("WorldBegin\nLightSource \"infinite\" \"string filename\" \"nothere.exr\"\n") + kTriangle);
  EXPECT_TRUE(d.environment->map.empty());
  expect_near(d.environment->radiance, Rgb(1.0f));
  EXPECT_TRUE(any_warning(d, "test.pbrt:2:1: LightSource \"infinite\": environment map \"nothere.exr\": file not found"));
}

// An equal-area map that is 1 on the upper hemisphere (z > 0 in light space, the inscribed
// diamond) and 0 below, turned z-up to y-up as the Bitterli scenes do: a plane facing up sees
// L = 1 over its hemisphere, so Lo = rho (up to the pixels on the horizon).
TEST(PbrtLights, EqualAreaEnvironmentMap) {
  const auto dir = temp_dir("equal_area");
  const int n = 64;
  Image map(n, n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool upper = std::fabs(2 * (x + 0.5f) / n - 1) + std::fabs(2 * (y + 0.5f) / n - 1) < 1;
      for (int c = 0; c < 3; ++c) map.at(x, y, c) = upper ? 1.0f : 0.0f;
    }
  write_pfm(dir / "sky.pfm", map);
  auto d = pbrt(R"(
    LookAt 0 5 0  0 0 0  0 0 1
    Film "rgb" "integer xresolution" 8 "integer yresolution" 8
    Camera "perspective" "float fov" 10
    WorldBegin
    AttributeBegin
      Rotate -90 1 0 0
      LightSource "infinite" "string filename" "sky.pfm"
    AttributeEnd
    Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
    Shape "bilinearmesh" "point3 P" [-10 0 -10  10 0 -10  -10 0 10  10 0 10])", dir);
  ASSERT_TRUE(d.environment.has_value());
  EXPECT_EQ(d.environment->mapping, EnvironmentDescription::Mapping::kEqualArea);
  auto scene = build(std::move(d));
  const auto s = channel_stats(render_scene(*scene, "path", Json{{"max_depth", 1}}, 256).image, 0);
  EXPECT_NEAR(s.mean, 0.5, 4 * s.standard_error + 0.01);
}

// The equal-area environment: sample() and escaped_pdf() agree, pdf = pdf_uv / (4 pi), and
// E[L / pdf] is the integral of L over the sphere, 4 pi times the mean pixel (every pixel covers
// the same solid angle).
TEST(PbrtLights, EqualAreaEnvironmentSamplingIsConsistent) {
  const int n = 32;
  Image map(n, n, 3);
  Pcg32 rng(5);
  double mean = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float v = rng.next_float() < 0.1f ? 20 * rng.next_float() : rng.next_float();
      for (int c = 0; c < 3; ++c) map.at(x, y, c) = v;
      mean += v;
    }
  mean /= n * n;
  EnvironmentDescription d;
  d.radiance = Rgb(1.0f);
  d.mapping = EnvironmentDescription::Mapping::kEqualArea;
  d.to_world = Transform::rotate(-90, {1, 0, 0});
  const EnvironmentLight light(d, map, 1.0f);
  double sum = 0;
  int mismatches = 0;
  const int samples = 200000;
  for (int i = 0; i < samples; ++i) {
    LightSample ls;
    ASSERT_TRUE(light.sample({0, 0, 0}, {rng.next_float(), rng.next_float()}, &ls));
    // The direction maps back to the sampled pixel, except within float error of its edges.
    const float pdf = light.escaped_pdf(ls.wi);
    const bool same = std::fabs(pdf - ls.pdf) <= 1e-3f * ls.pdf && light.escaped_radiance(ls.wi).x == ls.radiance.x;
    mismatches += !same;
    sum += ls.radiance.x / ls.pdf;
  }
  EXPECT_LT(mismatches, samples / 200);
  // Importance sampling by luminance makes L / pdf constant here (grey map): no noise at all.
  EXPECT_NEAR(sum / samples, 4 * kPi * mean, 1e-4 * 4 * kPi * mean);
}

// A non-square map is read as pbrt-v3's latitude-longitude map (+z up in light space: the top
// half of the rows is the upper hemisphere). Lit by its upper half, turned z-up to y-up, a plane
// facing up gets Lo = rho.
TEST(PbrtLights, LatLongEnvironmentMap) {
  const auto dir = temp_dir("latlong");
  Image map(64, 32, 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) map.at(x, y, c) = 1.0f;
  write_pfm(dir / "sky.pfm", map);
  auto d = pbrt(R"(
    LookAt 0 5 0  0 0 0  0 0 1
    Film "rgb" "integer xresolution" 8 "integer yresolution" 8
    Camera "perspective" "float fov" 10
    WorldBegin
    AttributeBegin
      Rotate -90 1 0 0
      LightSource "infinite" "string filename" "sky.pfm"
    AttributeEnd
    Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
    Shape "bilinearmesh" "point3 P" [-10 0 -10  10 0 -10  -10 0 10  10 0 10])", dir);
  ASSERT_TRUE(d.environment.has_value());
  EXPECT_EQ(d.environment->mapping, EnvironmentDescription::Mapping::kEquirect);
  EXPECT_TRUE(any_warning(d, "non-square environment maps"));
  auto scene = build(std::move(d));
  const auto s = channel_stats(render_scene(*scene, "path", Json{{"max_depth", 1}}, 256).image, 0);
  EXPECT_NEAR(s.mean, 0.5, 4 * s.standard_error + 0.005);
}

// Sampled spectra: a constant reflectance spectrum is that grey; an emission spectrum has
// luminance 1 (times scale), whatever its shape, as pbrt-v4 normalises light spectra.
TEST(PbrtLights, SampledSpectra) {
  auto d = pbrt(kCamera + std::string(R"(WorldBegin
    LightSource "point" "spectrum I" [400 1  500 3  600 2  700 0.5] "float scale" 3
    Material "diffuse" "spectrum reflectance" [300 0.4  800 0.4])") + "\n" + kTriangle);
  EXPECT_NEAR(luminance(d.lights.at(0).point.intensity), 3.0, 5e-3);
  const Rgb rho = d.materials.at(0).albedo;
  EXPECT_NEAR(rho.x, 0.4, 1e-3);
  EXPECT_NEAR(rho.y, 0.4, 1e-3);
  EXPECT_NEAR(rho.z, 0.4, 1e-3);
  // Named optical constants are not colours.
  const std::string e = error_of([] {
    pbrt(std::string("WorldBegin\nMaterial \"diffuse\" \"spectrum reflectance\" \"metal-Au-eta\"\n") + kTriangle);
  });
  EXPECT_TRUE(contains(e, "test.pbrt:2:20: Material \"diffuse\": parameter \"spectrum reflectance\": the named spectrum \"metal-Au-eta\" is an optical constant")) << e;
}

// ---- materials and textures ------------------------------------------------------------------------

TEST(PbrtMaterials, DiffuseAndApproximations) {
  const auto dir = temp_dir("materials");
  Image tex(2, 2, 3);
  write_pfm(dir / "tex.pfm", tex);
  auto d = pbrt(std::string(R"(WorldBegin
    Texture "t" "spectrum" "imagemap" "string filename" "tex.pfm" "float scale" 0.5
    Texture "missing" "spectrum" "imagemap" "string filename" "missing.tga"
    Texture "s" "spectrum" "scale" "texture tex" "t" "float scale" 0.5
    Texture "m" "spectrum" "mix" "rgb tex1" [0 0 0] "rgb tex2" [1 1 1] "float amount" 0.25
    MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.8 0.1 0.1]
    MakeNamedMaterial "plastic" "string type" "coateddiffuse" "rgb reflectance" [0.2 0.3 0.4] "float roughness" 0.1
    MakeNamedMaterial "metal" "string type" "conductor" "rgb eta" [0.2 0.2 0.2] "rgb k" [3 3 3]
    MakeNamedMaterial "silver" "string type" "conductor" "spectrum eta" "metal-Ag-eta" "spectrum k" "metal-Ag-k"
    MakeNamedMaterial "glass" "string type" "dielectric" "float eta" 1.5
    MakeNamedMaterial "textured" "string type" "diffuse" "texture reflectance" "t"
    MakeNamedMaterial "scaled" "string type" "diffuse" "texture reflectance" "s"
    MakeNamedMaterial "gone" "string type" "diffuse" "texture reflectance" "missing"
    MakeNamedMaterial "mixed" "string type" "diffuse" "texture reflectance" "m"
    NamedMaterial "red")") + "\n" + kTriangle + R"(
    NamedMaterial "plastic")" + "\n" + kTriangle + R"(
    NamedMaterial "metal")" + "\n" + kTriangle + R"(
    NamedMaterial "silver")" + "\n" + kTriangle + R"(
    NamedMaterial "glass")" + "\n" + kTriangle + R"(
    NamedMaterial "textured")" + "\n" + kTriangle + R"(
    NamedMaterial "scaled")" + "\n" + kTriangle + R"(
    NamedMaterial "gone")" + "\n" + kTriangle + R"(
    NamedMaterial "mixed")" + "\n" + kTriangle + R"(
    Material "interface")" + "\n" + kTriangle + "\n", dir);
  ASSERT_EQ(d.shapes.size(), 9u);  // the interface shape is invisible in pbrt: dropped
  auto albedo = [&](size_t shape) { return d.materials.at(size_t(d.shapes[shape].material)).albedo; };
  auto texture = [&](size_t shape) { return d.materials.at(size_t(d.shapes[shape].material)).albedo_texture; };
  expect_near(albedo(0), {0.8f, 0.1f, 0.1f});
  expect_near(albedo(1), {0.2f, 0.3f, 0.4f});
  const float f0 = (0.8f * 0.8f + 9) / (1.2f * 1.2f + 9);  // ((n-1)^2 + k^2) / ((n+1)^2 + k^2)
  expect_near(albedo(2), Rgb(f0));
  expect_near(albedo(3), {0.972f, 0.960f, 0.915f});
  expect_near(albedo(4), Rgb(0.04f));
  expect_near(albedo(5), Rgb(0.5f));
  EXPECT_EQ(texture(5), dir / "tex.pfm");
  expect_near(albedo(6), Rgb(0.25f));
  EXPECT_EQ(texture(6), dir / "tex.pfm");
  expect_near(albedo(7), Rgb(0.5f));  // missing file: a constant
  EXPECT_TRUE(texture(7).empty());
  expect_near(albedo(8), Rgb(0.25f));
  EXPECT_TRUE(any_warning(d, "test.pbrt:3:5: Texture \"missing\": image \"missing.tga\" not found"));
  // One warning lists every material that became diffuse.
  int listed = 0;
  for (const auto& w : d.warnings)
    if (contains(w, "materials rendered as diffuse with their base reflectance")) {
      ++listed;
      EXPECT_TRUE(contains(w, "plastic (coateddiffuse)")) << w;
      EXPECT_TRUE(contains(w, "metal (conductor)")) << w;
      EXPECT_TRUE(contains(w, "glass (dielectric)")) << w;
    }
  EXPECT_EQ(listed, 1);
}

// ---- shapes -------------------------------------------------------------------------------------------

double area(const SceneDescription& d, size_t shape) {
  const auto& m = d.shapes.at(shape).mesh;
  double a = 0;
  for (size_t i = 0; i < m.indices.size(); i += 3)
    a += 0.5 * length(cross(m.positions[m.indices[i + 1]] - m.positions[m.indices[i]],
                            m.positions[m.indices[i + 2]] - m.positions[m.indices[i]]));
  return a;
}

TEST(PbrtShapes, QuadricsAndPatches) {
  auto d = pbrt(R"(WorldBegin
    Shape "sphere" "float radius" 2
    Shape "disk" "float radius" 1 "float innerradius" 0.5 "float height" 3
    Shape "cylinder" "float radius" 1 "float zmin" 0 "float zmax" 2
    Shape "bilinearmesh" "point3 P" [0 0 0 1 0 0 0 1 0 1 1 0] "point2 uv" [0 0 1 0 0 1 1 1]
    Shape "bilinearmesh" "point3 P" [0 0 0 1 0 0 0 1 0 1 1 1])");
  ASSERT_EQ(d.shapes.size(), 5u);
  EXPECT_NEAR(area(d, 0), 4 * kPi * 4, 0.01 * 4 * kPi * 4);
  EXPECT_NEAR(area(d, 1), kPi * 0.75, 0.01 * kPi * 0.75);
  EXPECT_NEAR(area(d, 2), 2 * kPi * 2, 0.01 * 2 * kPi * 2);
  EXPECT_EQ(d.shapes[3].mesh.triangle_count(), 2u);  // planar patch
  EXPECT_NEAR(area(d, 3), 1.0, 1e-6);
  EXPECT_GT(d.shapes[4].mesh.triangle_count(), 2u);  // a curved patch is tessellated
  // Orientation: the sphere's front faces point outwards, the disk's along +z.
  const auto& s = d.shapes[0].mesh;
  const Vec3f a = s.positions[s.indices[0]], b = s.positions[s.indices[1]], c = s.positions[s.indices[2]];
  EXPECT_GT(dot(cross(b - a, c - a), a + b + c), 0);
  const auto& k = d.shapes[1].mesh;
  EXPECT_GT(cross(k.positions[k.indices[1]] - k.positions[k.indices[0]], k.positions[k.indices[2]] - k.positions[k.indices[0]]).z, 0);
}

TEST(PbrtShapes, PlyMeshesBinaryAndAscii) {
  const auto dir = temp_dir("ply");
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  write_ply(dir / "quad.ply", m);
  write_text(dir / "ascii.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                                "property list uchar int vertex_indices\nend_header\n"
                                "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n");
  auto d = pbrt(kCamera + R"(WorldBegin
    Shape "plymesh" "string filename" "quad.ply"
    Shape "plymesh" "string filename" "ascii.ply"
    Translate 0 0 1
    Shape "plymesh" "string filename" "quad.ply")", dir);
  ASSERT_EQ(d.shapes.size(), 3u);
  EXPECT_EQ(d.shapes[0].mesh.indices, m.indices);
  EXPECT_EQ(d.shapes[0].mesh.normals.size(), 4u);
  EXPECT_EQ(d.shapes[0].mesh.uvs.size(), 4u);
  EXPECT_EQ(d.shapes[1].mesh.triangle_count(), 2u);  // the quad, fanned
  EXPECT_FLOAT_EQ(d.shapes[1].mesh.uvs[2].y, 1.0f);
  expect_near(shape_point(d, 2, {0, 0, 0}), {0, 0, 1});
}

TEST(PbrtShapes, IncludeAndImport) {
  const auto dir = temp_dir("include");
  std::filesystem::create_directories(dir / "sub");
  write_text(dir / "sub" / "geometry.pbrt", std::string("Translate 1 0 0\n") + kTriangle + "\n");
  write_text(dir / "sub" / "more.pbrt", std::string(kTriangle) + "\n");
  write_text(dir / "main.pbrt", kCamera + "WorldBegin\nInclude \"sub/geometry.pbrt\"\nImport \"sub/more.pbrt\"\n");
  auto d = load_pbrt_scene(dir / "main.pbrt");
  ASSERT_EQ(d.shapes.size(), 2u);
  // Include does not open a scope: the Translate carries on.
  expect_near(shape_point(d, 1, {0, 0, 0}), {1, 0, 0});
}

// ---- warnings and errors -------------------------------------------------------------------------------

TEST(PbrtErrors, UnknownDirectivesAndParametersWarnWithLines) {
  auto d = pbrt(std::string("WorldBegin\nFrobnicate \"x\" [1 2 3] true\n") + kTriangle +
                "\nShape \"sphere\" \"float radius\" 1 \"float wobble\" 2\n");
  EXPECT_TRUE(any_warning(d, "test.pbrt:2:1: unknown directive 'Frobnicate' ignored"));
  EXPECT_TRUE(any_warning(d, "test.pbrt:4:33: Shape \"sphere\": unknown or unsupported parameter \"float wobble\" ignored"));
  EXPECT_EQ(d.shapes.size(), 2u);
}

TEST(PbrtErrors, MalformedInputNamesFileAndLine) {
  auto err = [](const std::string& text) { return error_of([&] { pbrt(text); }); };
  // Truncated files.
  EXPECT_TRUE(contains(err("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0"),
                       "test.pbrt:2:33: Shape \"trianglemesh\": \"point3 P\": '[' is never closed"));
  EXPECT_TRUE(contains(err("WorldBegin\nShape \"trianglemesh\" \"point3 P"), "test.pbrt:2:22: unterminated string"));
  EXPECT_TRUE(contains(err("WorldBegin\nTranslate 1 2"), "test.pbrt:2:1: Translate: expected 3 numbers, got the end of the file"));
  EXPECT_TRUE(contains(err("WorldBegin\nShape"), "test.pbrt:2:1: Shape: expected the shape type"));
  // Wrong types.
  EXPECT_TRUE(contains(err("Camera \"perspective\" \"float fov\" \"wide\""), "test.pbrt:1:34: Camera \"perspective\": \"float fov\": expected numbers, got string \"wide\""));
  EXPECT_TRUE(contains(err("Camera \"perspective\" \"string fov\" \"wide\"\nWorldBegin\n"), "test.pbrt:1:22: Camera \"perspective\": parameter \"string fov\": wrong type: expected float"));
  EXPECT_TRUE(contains(err("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2.5]"),
                       "'2.5' is not an integer"));
  EXPECT_TRUE(contains(err("Camera \"perspective\" \"flaot fov\" 30"), "unknown parameter type 'flaot' in \"flaot fov\" (did you mean 'float'?)"));
  EXPECT_TRUE(contains(err("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0]"), "expected a multiple of 3 numbers, got 5"));
  EXPECT_TRUE(contains(err("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 3]"),
                       "test.pbrt:2:53: Shape \"trianglemesh\": parameter \"integer indices\": index 3 (entry 2) is outside [0, 3)"));
  EXPECT_TRUE(contains(err("WorldBegin\n[ 1 ]"), "test.pbrt:2:1: expected a directive"));
  // Missing files and names.
  EXPECT_TRUE(contains(err("WorldBegin\nInclude \"nope.pbrt\""), "test.pbrt:2:1: Include: file not found"));
  EXPECT_TRUE(contains(err(std::string("WorldBegin\nNamedMaterial \"redd\"\n") + kTriangle), "test.pbrt:2:1: NamedMaterial: no material named \"redd\""));
  EXPECT_TRUE(contains(err("WorldBegin\nShape \"plymesh\" \"string filename\" \"none.ply\""), "test.pbrt:2:17: Shape \"plymesh\": file not found"));
  EXPECT_TRUE(contains(err(std::string("WorldBegin\nMaterial \"diffuse\" \"texture reflectance\" \"tx\"\n") + kTriangle),
                       "test.pbrt:2:20: no spectrum texture named \"tx\""));
  EXPECT_TRUE(contains(err("WorldBegin\nObjectInstance \"ghost\""), "test.pbrt:2:1: ObjectInstance: no object named \"ghost\""));
  EXPECT_TRUE(contains(err("Camera \"orthographic\"\nWorldBegin\n"), "test.pbrt:1:1: Camera \"orthographic\" is not supported"));
}

TEST(PbrtErrors, BadPlyFileNamesTheShape) {
  const auto dir = temp_dir("badply");
  write_text(dir / "cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n\x01\x02");
  const std::string e = error_of([&] { pbrt("WorldBegin\nShape \"plymesh\" \"string filename\" \"cut.ply\"", dir); });
  EXPECT_TRUE(contains(e, "test.pbrt:2:1: Shape \"plymesh\": ")) << e;
  EXPECT_TRUE(contains(e, "cut.ply")) << e;
}

// ---- conversion to the native format -------------------------------------------------------------------

TEST(PbrtConvert, RoundTripsThroughJson) {
  const auto dir = temp_dir("convert");
  auto d = pbrt(std::string(R"(
    LookAt 0 0 0  0 0 1  0 1 0
    Film "rgb" "integer xresolution" 16 "integer yresolution" 8 "float cropwindow" [0 0.5 0.25 1]
    Camera "perspective" "float fov" 30
    Integrator "path" "integer maxdepth" 7
    PixelFilter "gaussian" "float sigma" 0.4
    WorldBegin
    LightSource "spot" "rgb I" [4 4 4] "point3 from" [0 3 3] "point3 to" [0 0 3]
    MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.8 0.1 0.1]
    NamedMaterial "red"
    AttributeBegin
      AreaLightSource "diffuse" "rgb L" [2 2 2]
      Translate 0 0 4
      Shape "sphere" "float radius" 0.5
    AttributeEnd
    Translate 0 -1 0
    )") + kTriangle + "\nTranslate 0 0 1\n" + kTriangle);
  const ConversionReport r = convert_scene(d, dir / "scene.json");
  EXPECT_EQ(r.shapes, 3u);
  EXPECT_EQ(r.mesh_files, 2u);  // the two triangles share one file
  auto back = load_scene_description(dir / "scene.json");
  ASSERT_EQ(back.shapes.size(), 3u);
  ASSERT_EQ(back.lights.size(), 1u);
  EXPECT_EQ(back.lights[0].type, LightDescription::Type::kSpot);
  expect_near(back.camera.origin, d.camera.origin);
  expect_near(back.camera.target, d.camera.target);
  EXPECT_FLOAT_EQ(back.camera.fov_y_degrees, d.camera.fov_y_degrees);
  EXPECT_EQ(back.camera.width, 16);
  // The render defaults from Film, Integrator and PixelFilter survive the conversion.
  ASSERT_TRUE(back.render.crop && back.render.max_depth && back.render.filter);
  EXPECT_EQ(*back.render.crop, (std::array<int, 4>{0, 2, 8, 8}));
  EXPECT_EQ(*back.render.max_depth, 7);
  EXPECT_EQ(back.render.filter->type, FilterType::kGaussian);
  EXPECT_FLOAT_EQ(back.render.filter->radius, 1.5f);
  EXPECT_FLOAT_EQ(back.render.filter->sigma, 0.4f);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.shapes[i].mesh.triangle_count(), d.shapes[i].mesh.triangle_count());
    expect_near(back.shapes[i].to_world.point({1, 2, 3}), d.shapes[i].to_world.point({1, 2, 3}), 1e-4f);
    EXPECT_EQ(back.shapes[i].emission, d.shapes[i].emission);
  }
  // Both render the same image.
  auto a = build(std::move(d)), b = build(std::move(back));
  const Image ia = render_scene(*a, "path", Json{{"max_depth", 2}}, 4).image;
  const Image ib = render_scene(*b, "path", Json{{"max_depth", 2}}, 4).image;
  ASSERT_EQ(ia.pixels.size(), ib.pixels.size());
  for (size_t i = 0; i < ia.pixels.size(); ++i) ASSERT_NEAR(ia.pixels[i], ib.pixels[i], 1e-4f * (1 + ia.pixels[i]));
}

// The JSON format's additions: spot lights and the environment mapping.
TEST(ImportJsonScene, SpotLightsAndEnvironmentMapping) {
  const auto dir = temp_dir("json");
  write_pfm(dir / "sky.pfm", Image(4, 4, 3));
  write_text(dir / "s.json", R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
    "shapes": [{"type": "rectangle"}],
    "lights": [{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 3,
                "cone_angle": 25, "cone_delta": 5}],
    "environment": {"file": "sky.pfm", "mapping": "equal_area"}})");
  const auto d = load_scene_description(dir / "s.json");
  ASSERT_EQ(d.lights.size(), 1u);
  EXPECT_EQ(d.lights[0].type, LightDescription::Type::kSpot);
  EXPECT_EQ(d.lights[0].spot.intensity, Rgb(3.0f));
  EXPECT_FLOAT_EQ(d.lights[0].spot.cone_angle_degrees, 25);
  EXPECT_FLOAT_EQ(d.lights[0].spot.cone_delta_degrees, 5);
  EXPECT_EQ(d.environment->mapping, EnvironmentDescription::Mapping::kEqualArea);
  write_text(dir / "bad.json", R"({
    "camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
    "shapes": [{"type": "rectangle"}],
    "environment": {"radiance": 1, "mapping": "octahedral"}})");
  const std::string e = error_of([&] { load_scene_description(dir / "bad.json"); });
  EXPECT_TRUE(contains(e, "bad.json:4: scene.environment.mapping: unknown value 'octahedral'")) << e;
  EXPECT_TRUE(contains(e, "equirect, equal_area")) << e;
}

}  // namespace
}  // namespace nearfar
