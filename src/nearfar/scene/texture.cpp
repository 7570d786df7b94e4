#include "nearfar/scene/texture.h"

#include <cmath>

#include "nearfar/image/image_io.h"
#include "nearfar/scene/value_bounds.h"
#include "nearfar/util/error.h"

namespace nearfar {

Texture::Texture(Image image) : image_(std::move(image)) {
  if (image_.channels != 3 || image_.empty()) throw Error("texture: expected a non-empty RGB image");
  if (const std::string problem = image_values_problem(image_); !problem.empty()) throw Error("texture: " + problem);
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < image_.pixels.size(); ++i) sum[i % 3] += image_.pixels[i];
  const double n = double(image_.width) * image_.height;
  average_ = Rgb(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

Texture Texture::load(const std::filesystem::path& path) { return Texture(read_image(path)); }

Rgb Texture::texel(int x, int y) const {
  x %= image_.width;
  y %= image_.height;
  if (x < 0) x += image_.width;
  if (y < 0) y += image_.height;
  const float* p = &image_.pixels[(size_t(y) * image_.width + x) * 3];
  return {p[0], p[1], p[2]};
}

Rgb Texture::lookup(Vec2f uv) const {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return average_;
  const float fx = uv.x * image_.width - 0.5f;
  const float fy = (1.0f - uv.y) * image_.height - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  // Wrap in float first so that huge uvs do not overflow int.
  const int x0 = int(x0f - std::floor(x0f / image_.width) * image_.width);
  const int y0 = int(y0f - std::floor(y0f / image_.height) * image_.height);
  return (texel(x0, y0) * (1 - tx) + texel(x0 + 1, y0) * tx) * (1 - ty) +
         (texel(x0, y0 + 1) * (1 - tx) + texel(x0 + 1, y0 + 1) * tx) * ty;
}

Rgb Texture::average() const { return average_; }

}  // namespace nearfar
