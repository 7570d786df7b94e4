// Helpers for scene tests: build a scene from a JSON string, render it, and compare pixel
// statistics with analytic answers.
#pragma once

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "nearfar/integrators/registry.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/json_scene.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/log.h"

namespace nearfar::testing {

inline Logger quiet_logger() {
  return Logger([](LogLevel, const std::string&) {}, LogLevel::kError);
}

inline std::unique_ptr<Scene> scene_from_json(const std::string& text) {
  const Json root = parse_json(text, "<test>");
  return Scene::build(parse_json_scene(root, "<test>", "."), quiet_logger());
}

inline RenderResult render_scene(const Scene& scene, const std::string& integrator, const Json& params,
                                 int spp, int threads = 0, uint64_t seed = 7) {
  auto in = make_integrator(integrator, params, "<test>");
  RenderSettings settings;
  settings.spp = spp;
  settings.threads = threads;
  settings.seed = seed;
  return render(scene, *in, settings, RenderControl{});
}

struct ChannelStats {
  double mean = 0, standard_error = 0, min = 0, max = 0;
};

// Mean over pixels of channel c, with the standard error of that mean from the pixel spread.
inline ChannelStats channel_stats(const Image& image, int c) {
  const size_t n = size_t(image.width) * image.height;
  double sum = 0, sum2 = 0, lo = 1e30, hi = -1e30;
  for (size_t i = 0; i < n; ++i) {
    const double v = image.pixels[i * image.channels + c];
    sum += v;
    sum2 += v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  ChannelStats s;
  s.mean = sum / n;
  const double var = std::max(0.0, sum2 / n - s.mean * s.mean);
  s.standard_error = std::sqrt(var / n);
  s.min = lo;
  s.max = hi;
  return s;
}

// A small Cornell-like box: white walls, red and green sides, an area light in the ceiling and a
// sphere; the camera inside the front wall.
inline std::string cornell_box_json(int width, int height) {
  return R"({
  "camera": {"origin": [0, 1, 0.95], "target": [0, 1, 0], "fov": 75, "resolution": [)" +
         std::to_string(width) + ", " + std::to_string(height) + R"(]},
  "materials": {"white": {"albedo": 0.75}, "red": {"albedo": [0.7, 0.1, 0.1]}, "green": {"albedo": [0.1, 0.7, 0.1]}},
  "shapes": [
    {"type": "box", "inward": true, "material": "white", "transform": {"translate": [0, 1, 0]}},
    {"type": "rectangle", "material": "red", "transform": [{"scale": 0.999}, {"rotate": [90, 0, 1, 0]}, {"translate": [-0.999, 1, 0]}]},
    {"type": "rectangle", "material": "green", "transform": [{"scale": 0.999}, {"rotate": [-90, 0, 1, 0]}, {"translate": [0.999, 1, 0]}]},
    {"type": "rectangle", "emission": 10, "transform": [{"scale": 0.25}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.99, 0]}]},
    {"type": "sphere", "radius": 0.35, "center": [0.3, 0.35, 0.2], "material": "white", "subdivisions": 3}]})";
}

// Mean over pixels and channels of (a - r)^2 / (r^2 + 0.01): relative MSE, the error measure
// of the bench reports (bench/, nearfar.compare).
inline double relative_mse(const Image& a, const Image& reference) {
  double sum = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double r = reference.pixels[i], d = a.pixels[i] - r;
    sum += d * d / (r * r + 1e-2);
  }
  return sum / double(a.pixels.size());
}

inline double mean_of(const Image& image) {
  double s = 0;
  for (float v : image.pixels) s += v;
  return s / double(image.pixels.size());
}

// The image averaged over 3x3 pixel blocks: noise drops ninefold, bias stays.
inline Image block_average(const Image& image) {
  Image out(image.width / 3, image.height / 3, 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int dy = 0; dy < 3; ++dy)
          for (int dx = 0; dx < 3; ++dx) s += image.at(3 * x + dx, 3 * y + dy, c);
        out.at(x, y, c) = float(s / 9);
      }
  return out;
}

}  // namespace nearfar::testing
