// What the first visible surface of a camera ray looked like, for the AOVs (albedo, normal,
// depth) that the image loop writes beside the radiance.
#pragma once

#include "nearfar/math/vec.h"

namespace nearfar {

struct FirstHit {
  bool valid = false;
  Rgb albedo{0.0f};
  Vec3f normal{0.0f};  // shading normal facing the camera
  float depth = 0;     // distance along the (unit) camera ray
};

}  // namespace nearfar
