// nearfar.Scene, load(), load_dict(): scene files and dicts to render-ready scenes.
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <chrono>

#include "bindings.h"
#include "convert.h"
#include "nearfar/scene/convert.h"
#include "nearfar/scene/json_scene.h"
#include "nearfar/util/timing.h"

namespace nearfar::python {

using namespace nb::literals;

namespace {

std::unique_ptr<PyScene> load(const std::filesystem::path& path) {
  LogCollector logs;
  auto out = std::make_unique<PyScene>();
  {
    nb::gil_scoped_release release;  // loading and the BVH build may take a while
    out->scene = load_scene(path, logs.logger());
  }
  out->warnings = logs.take();
  return out;
}

// `text` is json.dumps() of a dict with the schema of a JSON scene file.
std::unique_ptr<PyScene> load_json_text(const std::string& text, const std::filesystem::path& base_dir) {
  const std::string source = "<dict>";
  LogCollector logs;
  auto out = std::make_unique<PyScene>();
  {
    nb::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    const Json root = parse_python_json(text, source);
    SceneDescription description = parse_json_scene(root, source, base_dir);
    const double parse = seconds_since(start);
    out->scene = Scene::build(std::move(description), logs.logger());
    out->scene->timings().load_seconds += parse;
  }
  out->dict_text = text;
  out->dict_base_dir = base_dir.string();
  out->warnings = logs.take();
  return out;
}

}  // namespace

void bind_scene(nb::module_& m) {
  nb::class_<PyScene>(m, "Scene",
                      "A render-ready scene (immutable; safe to render from several threads at once).\n"
                      "Made by nearfar.load() or nearfar.load_dict().")
      .def_prop_ro("info", [](const PyScene& s) { return json_to_python(s.scene->info()); },
                   "Summary as a dict: triangles, vertices, shapes, materials, textures, lights, bounds, "
                   "camera, memory_bytes, load_seconds, bvh_build_seconds, warnings.")
      .def_prop_ro("triangle_count", [](const PyScene& s) { return s.scene->triangle_count(); })
      .def_prop_ro("resolution",
                   [](const PyScene& s) {
                     return std::make_tuple(s.scene->camera().width(), s.scene->camera().height());
                   },
                   "The camera's image size (width, height) in pixels.")
      .def_prop_ro("source", [](const PyScene& s) { return s.scene->description().source; },
                   "The file the scene came from, or '<dict>'.")
      .def_prop_ro("default_spp", [](const PyScene& s) { return s.scene->description().render.spp; },
                   "Samples per pixel from the scene's 'render' block (used when render() gets spp=None).")
      .def_prop_ro("default_integrator",
                   [](const PyScene& s) { return s.scene->description().render.integrator; },
                   "Integrator from the scene's 'render' block (used when render() gets integrator=None).")
      .def_prop_ro("warnings", [](const PyScene& s) { return s.warnings; },
                   "Warnings logged while the scene was loaded and built.")
      .def_prop_ro("render_defaults",
                   [](const PyScene& s) {
                     const RenderDefaults& d = s.scene->description().render;
                     nb::dict out;
                     out["spp"] = d.spp;
                     out["integrator"] = d.integrator;
                     out["crop"] = d.crop ? nb::cast(*d.crop) : nb::none();
                     out["max_depth"] = d.max_depth ? nb::cast(*d.max_depth) : nb::none();
                     if (d.filter) {
                       static const char* const kNames[] = {"box", "tent", "gaussian", "mitchell", "lanczos"};
                       nb::dict f;
                       f["type"] = kNames[int(d.filter->type)];
                       f["radius"] = d.filter->radius;
                       f["sigma"] = d.filter->sigma;
                       out["filter"] = f;
                     } else {
                       out["filter"] = nb::none();
                     }
                     return out;
                   },
                   "What the scene file asks of a render (pbrt's cropwindow, maxdepth, PixelFilter): a dict of "
                   "spp, integrator, crop, max_depth, filter ({type, radius, sigma}); None where it says nothing.")
      .def_prop_ro("_dict_source",
                   [](const PyScene& s) -> nb::object {
                     if (s.dict_text.empty()) return nb::none();
                     return nb::make_tuple(s.dict_text, s.dict_base_dir);
                   },
                   "(JSON text, base_dir) of a scene made by load_dict, else None (for distributed renders).")
      .def("__repr__", [](const PyScene& s) {
        return concat("<nearfar.Scene '", s.scene->description().source, "': ", s.scene->triangle_count(),
                      " triangles, ", s.scene->camera().width(), "x", s.scene->camera().height(), ">");
      });

  m.def("convert_scene",
        [](const std::filesystem::path& in, const std::filesystem::path& out) {
          SceneDescription d;
          ConversionReport r;
          {
            nb::gil_scoped_release release;
            d = load_scene_description(in);
            r = convert_scene(d, out);
          }
          nb::dict report;
          report["shapes"] = r.shapes;
          report["mesh_files"] = r.mesh_files;
          report["triangles"] = r.triangles;
          report["mesh_dir"] = r.mesh_dir.string();
          report["warnings"] = d.warnings;
          return report;
        },
        "input"_a, "output"_a,
        "Converts a pbrt-v4, glTF or JSON scene to the native JSON format (as `nearfar convert`); returns "
        "a dict of shapes, mesh_files, triangles, mesh_dir, warnings. Raises nearfar.Error.");
  m.def("load", &load, "path"_a,
        "Loads a scene file (any supported format, by extension) and builds it. Raises nearfar.Error.");
  m.def("load_json_text", &load_json_text, "text"_a, "base_dir"_a,
        "Builds a scene from JSON text with the schema of a scene file (what nearfar.load_dict sends); "
        "relative paths inside are resolved against base_dir. Raises nearfar.Error.");
}

}  // namespace nearfar::python
