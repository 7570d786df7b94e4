// The extension module `nearfar._nearfar`. The public API is the package `nearfar`
// (python/nearfar/__init__.py), which re-exports these and adds the Python conveniences.
#include "bindings.h"

#include "nearfar/util/error.h"

NB_MODULE(_nearfar, m) {
  namespace nb = nanobind;
  m.doc() = "nearfar: a CPU renderer for diffuse global illumination (the compiled part)";
  m.attr("__version__") = NEARFAR_VERSION;
  // nearfar::Error -> nearfar.Error (a RuntimeError) with the library's message (file:line: ...).
  nb::exception<nearfar::Error>(m, "Error", PyExc_RuntimeError);
  nearfar::python::bind_scene(m);
  nearfar::python::bind_render(m);
  nearfar::python::bind_image(m);
  nearfar::python::bind_render_job(m);
}
