#include "nearfar/scene/camera.h"

#include <cmath>

namespace nearfar {

Camera::Camera(const CameraDescription& d)
    : camera_to_world_(Transform::look_at(d.origin, d.target, d.up)),
      origin_(d.origin),
      forward_(normalize(d.target - d.origin)),
      tan_half_fov_y_(std::tan(0.5f * d.fov_y_degrees * kPi / 180.0f)),
      aspect_(float(d.width) / float(d.height)),
      width_(d.width),
      height_(d.height) {}

Ray Camera::generate_ray(Vec2f film_point) const {
  const float x = (2.0f * film_point.x / float(width_) - 1.0f) * tan_half_fov_y_ * aspect_;
  const float y = (1.0f - 2.0f * film_point.y / float(height_)) * tan_half_fov_y_;
  Ray ray;
  ray.origin = origin_;
  ray.direction = normalize(camera_to_world_.vector({x, y, 1.0f}));
  return ray;
}

float Camera::pixel_angle() const {
  const Vec2f c{0.5f * float(width_), 0.5f * float(height_)};
  return length(generate_ray({c.x + 1, c.y}).direction - generate_ray(c).direction);
}

}  // namespace nearfar
