#include "nearfar/scene/image_sampling.h"

#include "nearfar/scene/camera.h"

namespace nearfar {

ImageSampling::ImageSampling(const Camera& camera, uint64_t seed, const std::optional<std::array<int, 4>>& crop,
                             FilterType filter, float filter_radius, float filter_sigma)
    : camera_(camera),
      seed_(seed),
      window_(crop.value_or(std::array<int, 4>{0, 0, camera.width(), camera.height()})),
      filter_(filter, filter_radius, filter_sigma) {}

CameraSample ImageSampling::sample(int px, int py, int s) const {
  CameraSample cs{Sampler(seed_, uint32_t(px), uint32_t(py), uint32_t(s)), Vec2f{}, 1.0f, Ray{}};
  const Vec2f offset = filter_.sample(cs.sampler.get_2d(), &cs.weight);
  cs.film = {px + 0.5f + offset.x, py + 0.5f + offset.y};
  cs.ray = camera_.generate_ray(cs.film);
  return cs;
}

}  // namespace nearfar
