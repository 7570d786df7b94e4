// pbrt-v4's transform arguments as nearfar transforms. Errors name the directive `d`.
#pragma once

#include <vector>

#include "nearfar/math/transform.h"
#include "nearfar/scene/pbrt/pbrt_tokenizer.h"

namespace nearfar::pbrt {

// Transform / ConcatTransform: 16 numbers, column by column. Error when singular.
Transform matrix_from(const std::vector<float>& v, const Token& d);
// LookAt eye(3) look(3) up(3): the camera-from-world transform pbrt-v4 multiplies onto the CTM.
// Error when eye == look or up is zero or parallel to the viewing direction.
Transform look_at(const std::vector<float>& v, const Token& d);

}  // namespace nearfar::pbrt
