// validate_mesh on meshes built in memory.
#include "nearfar/scene/loaders/mesh_validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace nearfar {
namespace {

// A unit right triangle plus a second one sharing an edge.
TriangleMesh two_triangles() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.indices = {0, 1, 2, 1, 3, 2};
  return m;
}

std::string error_of(TriangleMesh m) {
  try {
    validate_mesh(m, SourceLocation{"m.ply"});
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

TEST(MeshValidate, CleanMeshIsUnchanged) {
  TriangleMesh m = two_triangles();
  const MeshValidation r = validate_mesh(m, {});
  EXPECT_EQ(r.degenerate_removed, 0u);
  EXPECT_EQ(r.zero_length_normals, 0u);
  EXPECT_EQ(m.indices, two_triangles().indices);
}

TEST(MeshValidate, StructuralErrors) {
  TriangleMesh m = two_triangles();
  m.indices.push_back(0);
  EXPECT_CONTAINS(error_of(m), "not a multiple of 3");
  m = two_triangles();
  m.indices[4] = 4;
  EXPECT_CONTAINS(error_of(m), "m.ply: triangle 1 has vertex index 4, but the mesh has 4 vertices");
  m = two_triangles();
  m.normals.resize(3, Vec3f(0, 0, 1));
  EXPECT_CONTAINS(error_of(m), "3 normals for 4 positions");
  m = two_triangles();
  m.uvs.resize(5);
  EXPECT_CONTAINS(error_of(m), "5 uvs for 4 positions");
}

TEST(MeshValidate, NonFiniteValuesNameTheVertex) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  TriangleMesh m = two_triangles();
  m.positions[2].y = nan;
  EXPECT_CONTAINS(error_of(m), "vertex 2 has a non-finite position");
  m = two_triangles();
  m.normals.assign(4, Vec3f(0, 0, 1));
  m.normals[3].x = inf;
  EXPECT_CONTAINS(error_of(m), "vertex 3 has a non-finite normal");
  m = two_triangles();
  m.uvs.assign(4, Vec2f(0, 0));
  m.uvs[1].y = -inf;
  EXPECT_CONTAINS(error_of(m), "vertex 1 has a non-finite uv");
}

TEST(MeshValidate, DegenerateThresholdIsRelativeToTheMeshSize) {
  // The same shapes at scale 1e-20 and 1e8 (coordinates are bounded by 1e9, value_bounds.h): the
  // sliver (height 1e-13 of the size) goes, the small but well-shaped triangle (1e-4 of the size)
  // stays.
  for (float s : {1e-20f, 1.0f, 1e8f}) {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0.5f * s, 1e-13f * s, 0}, {1e-4f * s, 1e-4f * s, 0}};
    m.indices = {0, 1, 2, 0, 1, 3, 0, 1, 4};
    const MeshValidation r = validate_mesh(m, {});
    EXPECT_EQ(r.degenerate_removed, 1u) << s;
    const std::vector<uint32_t> expected = {0, 1, 2, 0, 1, 4};
    EXPECT_EQ(m.indices, expected) << s;
  }
}

TEST(MeshValidate, ScaleIgnoresUnreferencedVertices) {
  TriangleMesh m = two_triangles();
  m.positions.push_back({1e8f, 0, 0});  // far outlier, referenced by nothing
  EXPECT_EQ(validate_mesh(m, {}).degenerate_removed, 0u);
}

TEST(MeshValidate, PositionsOutsideTheExtentAreErrors) {
  TriangleMesh m = two_triangles();
  m.positions.push_back({1e30f, 0, 0});  // even unreferenced: it would still widen the scene's bounds
  EXPECT_CONTAINS(error_of(m), "vertex 4: point (1e+30, 0, 0) is outside the supported extent");
  m = two_triangles();
  m.positions[1].z = -1.5e9f;
  EXPECT_CONTAINS(error_of(m), "vertex 1: point (");
}

TEST(MeshValidate, NormalsAreNormalisedAndZeroOnesTakeTheirFacesNormals) {
  TriangleMesh m = two_triangles();
  m.normals = {{0, 0, 3}, {0, 0, 1e-30f}, {2, 0, 0}, {0, -0.5f, 0}};
  validate_mesh(m, {});
  EXPECT_EQ(m.normals[0], Vec3f(0, 0, 1));
  EXPECT_EQ(m.normals[1], Vec3f(0, 0, 1));
  EXPECT_EQ(m.normals[3], Vec3f(0, -1, 0));
  // A zero normal on the flat pair: their shared normal; the others are kept as they were.
  m.normals[2] = Vec3f(0, 0, 0);
  MeshValidation r = validate_mesh(m, {});
  EXPECT_EQ(r.zero_length_normals, 1u);
  ASSERT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.normals[2], Vec3f(0, 0, 1));
  EXPECT_EQ(m.normals[3], Vec3f(0, -1, 0));

  // A ridge: vertex 1 shared by a small face and a large one gets the area-weighted mean of
  // their normals, which leans towards the large face's.
  TriangleMesh roof;
  roof.positions = {{0, 0, 0}, {0, 0, 1}, {1, -1, 0}, {-3, -3, 0}, {0, 0, -1}};
  roof.indices = {0, 2, 1, 0, 1, 3};
  roof.normals = {{0, 1, 0}, {0, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  r = validate_mesh(roof, {});
  EXPECT_EQ(r.zero_length_normals, 1u);
  // Twice the faces' areas times their normals (the edges' cross products, counter-clockwise):
  // (0 2 1) -> (-1, -1, 0), (0 1 3) -> (3, -3, 0).
  const Vec3f expected = normalize(Vec3f(-1 + 3, -1 - 3, 0));
  EXPECT_NEAR(roof.normals[1].x, expected.x, 1e-6f);
  EXPECT_NEAR(roof.normals[1].y, expected.y, 1e-6f);
  EXPECT_NEAR(roof.normals[1].z, expected.z, 1e-6f);
  // A vertex that no triangle uses: a unit vector all the same.
  EXPECT_NEAR(length(roof.normals[4]), 1.0f, 1e-6f);

  // Two faces of one vertex that face opposite ways: their sum cancels, the first one's normal.
  TriangleMesh fold;
  fold.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  fold.indices = {0, 1, 2, 0, 2, 1};
  fold.normals = {{0, 0, 0}, {0, 0, 1}, {0, 0, 1}};
  validate_mesh(fold, {});
  EXPECT_EQ(fold.normals[0], Vec3f(0, 0, 1));
}

TEST(MeshValidate, NoTrianglesLeftIsAnError) {
  TriangleMesh m;
  EXPECT_CONTAINS(error_of(m), "no valid triangles");
  m.positions = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};  // all at one point: scale 0
  m.indices = {0, 1, 2};
  EXPECT_CONTAINS(error_of(m), "no valid triangles (1 degenerate removed)");
}

TEST(MeshValidate, SecondRunRemovesNothing) {
  TriangleMesh m = two_triangles();
  m.positions.push_back({2, 0, 0});
  m.indices.insert(m.indices.end(), {0, 1, 4, 2, 2, 3});
  EXPECT_EQ(validate_mesh(m, {}).degenerate_removed, 2u);
  EXPECT_EQ(validate_mesh(m, {}).degenerate_removed, 0u);
  EXPECT_EQ(m.triangle_count(), 2u);
}

}  // namespace
}  // namespace nearfar
