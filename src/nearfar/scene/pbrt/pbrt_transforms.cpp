#include "nearfar/scene/pbrt/pbrt_transforms.h"

#include "nearfar/scene/value_bounds.h"

namespace nearfar::pbrt {

Transform matrix_from(const std::vector<float>& v, const Token& d) {
  // pbrt reads the 16 numbers column by column (its Transform/ConcatTransform transpose them).
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = v[size_t(c) * 4 + size_t(r)];
  Transform t;
  if (!Transform::from_matrix(m, &t)) throw Error(d.where, concat(d.text, ": the matrix is singular"));
  check_transform(t, d.where, d.text);
  return t;
}

Transform look_at(const std::vector<float>& v, const Token& d) {
  const Vec3f eye(v[0], v[1], v[2]), look(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
  check_point(eye, d.where, "LookAt: the eye");
  check_point(look, d.where, "LookAt: the look-at point");
  const Vec3f dir = look - eye;
  if (dir.x == 0 && dir.y == 0 && dir.z == 0) throw Error(d.where, "LookAt: the eye and the look-at point are the same");
  check_direction(dir, d.where, "LookAt: the viewing direction (look - eye)");
  check_direction(up, d.where, "LookAt: the up vector");
  const Vec3f nd = normalize(dir);
  if (length(cross(normalize(up), nd)) < 1e-6f)
    throw Error(d.where, "LookAt: the up vector is parallel to the viewing direction");
  // pbrt-v4's LookAt: world-from-camera has columns right = up x dir, newUp = dir x right, dir, eye
  // (a left-handed camera frame in a right-handed world); the CTM gets its inverse.
  const Vec3f right = normalize(cross(normalize(up), nd));
  const Vec3f new_up = cross(nd, right);
  Mat4 m = Mat4::identity();
  for (int i = 0; i < 3; ++i) {
    m.m[i][0] = right[i];
    m.m[i][1] = new_up[i];
    m.m[i][2] = nd[i];
    m.m[i][3] = eye[i];
  }
  Transform world_from_camera;
  Transform::from_matrix(m, &world_from_camera);
  return world_from_camera.inverse();
}

}  // namespace nearfar::pbrt
