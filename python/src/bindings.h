// The pieces of the extension module `nearfar._nearfar`, one function per area.
#pragma once

#include <nanobind/nanobind.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nearfar/render/render_loop.h"
#include "nearfar/scene/scene.h"

namespace nearfar::python {

namespace nb = nanobind;

// What Python holds as `nearfar.Scene`: the immutable render-ready scene plus the warnings logged
// while it was built (the Python layer issues them with warnings.warn).
struct PyScene {
  std::unique_ptr<Scene> scene;
  std::vector<std::string> warnings;
  // For scenes from load_dict: the JSON text and the base folder, so that a distributed render
  // can rebuild the same scene on its workers. Empty for scenes from files.
  std::string dict_text, dict_base_dir;
};

// The RenderSettings of nearfar.render()'s arguments, checked against the scene (render.cpp).
RenderSettings python_render_settings(const Scene& scene, std::optional<int> spp, int64_t seed, int threads,
                                      std::optional<std::array<int, 4>> crop, const std::string& filter,
                                      float filter_radius, bool aovs, float filter_sigma = 0);

void bind_scene(nb::module_& m);
void bind_render_job(nb::module_& m);
void bind_render(nb::module_& m);
void bind_image(nb::module_& m);

}  // namespace nearfar::python
