// A perspective pinhole camera. Film coordinates are continuous pixels: (0, 0) is the top-left
// corner of the image, (width, height) the bottom-right; x grows right, y down.
#pragma once

#include "nearfar/accel/ray.h"
#include "nearfar/math/transform.h"
#include "nearfar/scene/scene_description.h"

namespace nearfar {

class Camera {
 public:
  explicit Camera(const CameraDescription& description);
  // A ray from the pinhole through the film point; the direction is unit length.
  Ray generate_ray(Vec2f film_point) const;
  int width() const { return width_; }
  int height() const { return height_; }
  Vec3f origin() const { return origin_; }
  // Camera-space +z (the view direction) in world space.
  Vec3f forward() const { return forward_; }
  // The angle (radians; the chord between unit directions, which is the angle to first order)
  // between the rays through the image centre and one pixel to its right: the world size of a
  // pixel per unit distance there, for footprints and record spacings in pixels.
  float pixel_angle() const;

 private:
  Transform camera_to_world_;
  Vec3f origin_, forward_;
  float tan_half_fov_y_ = 0, aspect_ = 1;
  int width_ = 0, height_ = 0;
};

}  // namespace nearfar
