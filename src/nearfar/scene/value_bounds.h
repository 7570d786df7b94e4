// The magnitudes a scene may use, so that its arithmetic stays finite: one module that every loader
// (JSON, OBJ, PLY, pbrt-v4, glTF) and Scene::build call, so that the bounds are the same everywhere.
//
// Why these numbers (float: FLT_MAX = 3.4e38, smallest normal 1.2e-38):
//  - Coordinates |x|, |y|, |z| <= kMaxCoordinate = 1e9. A difference of two points is at most 2e9 a
//    component, its squared length at most 1.2e19, and the fourth powers of distances that
//    solid-angle conversions and form factors form (|d|^4 <= 1.44e38) stay below FLT_MAX; cross
//    products of edges (<= 1.2e19) likewise. Rays then start 9 orders below Embree's own limit on
//    origins and directions (1.8e18, its ray.valid() assertion). At 1e9 float spacing is 64 units,
//    so no scene with useful detail is near the bound.
//  - Directions (vectors given "any length": light directions, camera up, view direction): the
//    largest |component| in [kMinDirectionComponent, kMaxDirectionComponent] = [1e-18, 1e18], so
//    that the squared length (in [1e-36, 3e36]) is a normal, finite float and normalising it loses
//    at most an ulp. Zero-length directions fail here.
//  - Radiometric values (radiance, irradiance, intensity, after their scale factors) in
//    [0, kMaxRadiometric] = [0, 1e15]: a light's power (radiance x area x pi, areas <= ~2.4e19 under
//    the coordinate bound) stays below ~1e35, three orders under FLT_MAX, so sums over thousands
//    of lights and the light-selection distribution stay finite. Real scenes are far below (the
//    sun's radiance is ~2e7 W/m^2/sr).
//  - Transforms: every entry of the matrix and of its inverse finite with magnitude <=
//    kMaxTransformEntry = 1e12. A product of two such matrices (sums of four 1e24 terms) and a
//    bounded point mapped by one (3e21) stay finite, so the world-space check of the vertices
//    (Scene::build) sees a finite value and can reject it by the coordinate bound.
//  - Cameras: eye != target (their difference a valid direction), up a valid direction that is not
//    parallel to the view (the sine of the angle between them >= kMinUpSine = 1e-6, so that the
//    camera frame's cross product is well conditioned), fov in (0, 180) degrees, 1..16384 pixels a
//    side.
// The *_problem functions return "" for an acceptable value, else what is wrong and what was
// expected (no location), so each loader puts its own location in front (file:line, a JSON path,
// a glTF accessor). The check_* forms throw Error(where, what + ": " + problem). Thread-safe.
#pragma once

#include <string>

#include "nearfar/image/image.h"
#include "nearfar/math/transform.h"
#include "nearfar/scene/scene_description.h"
#include "nearfar/util/error.h"

namespace nearfar {

inline constexpr float kMaxCoordinate = 1e9f;
inline constexpr float kMinDirectionComponent = 1e-18f;
inline constexpr float kMaxDirectionComponent = 1e18f;
inline constexpr float kMaxRadiometric = 1e15f;
inline constexpr float kMaxTransformEntry = 1e12f;
inline constexpr double kMinUpSine = 1e-6;
inline constexpr int kMaxImageSide = 16384;

std::string coordinate_problem(double x);
std::string point_problem(Vec3f p);
std::string direction_problem(Vec3f d);
// A length (a radius): in (0, kMaxCoordinate].
std::string length_problem(double r);
std::string radiometric_problem(double x);
std::string radiometric_problem(Rgb c);
std::string transform_problem(const Transform& t);
// The first pixel value of a texture or environment map that is not finite or whose magnitude
// exceeds kMaxRadiometric (negative values are kept: filtered EXRs have small ones).
std::string image_values_problem(const Image& image);
// "origin: ..." / "target: ..." / "up: ..." / "fov: ..." / "resolution: ..." naming the field.
std::string camera_problem(const CameraDescription& c);

void check_point(Vec3f p, const SourceLocation& where, const std::string& what);
void check_direction(Vec3f d, const SourceLocation& where, const std::string& what);
void check_radiometric(Rgb c, const SourceLocation& where, const std::string& what);
void check_transform(const Transform& t, const SourceLocation& where, const std::string& what);
void check_camera(const CameraDescription& c, const SourceLocation& where, const std::string& what);

// The backstop after any loader: the camera, every light, the environment, each shape's emission
// and transform, and each material's albedo. World-space vertices are checked where Scene::build
// transforms them (it would otherwise transform every vertex twice). Throws Error at the part's
// source location.
void check_scene_values(const SceneDescription& d);

}  // namespace nearfar
