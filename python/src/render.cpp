// nearfar.render(), nearfar.RenderResult, nearfar.integrators().
//
// The render runs on its own std::thread while the calling thread waits with the GIL released,
// waking every 50 ms to run Python's signal handlers: when one raises (Ctrl-C ->
// KeyboardInterrupt), the render's own cancel flag is set, the worker is joined and the exception
// propagates. No global state: every call has its own flag, so renders in several Python threads
// (or one after another) are independent. Only the main thread sees signals, as in Python.
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "bindings.h"
#include "convert.h"
#include "nearfar/integrators/registry.h"
#include "nearfar/render/output.h"
#include "nearfar/render/render_loop.h"

namespace nearfar::python {

using namespace nb::literals;

namespace {

// What Python holds as `nearfar.RenderResult`: NumPy arrays owned by Python, plus the statistics.
struct PyRenderResult {
  nb::object image;  // float32 H x W x 3
  nb::dict aovs;     // "albedo", "normal": H x W x 3; "depth": H x W
  nb::object stats;  // dict
  bool cancelled = false;
  size_t pixels_done = 0, pixels_total = 0;
  std::array<int, 4> window{0, 0, 0, 0};
};

// Writes the (possibly modified) arrays of `r` like the CLI writes a render.
void write_result(const PyRenderResult& r, const std::filesystem::path& path, float exposure) {
  RenderResult out;
  out.image = numpy_to_image(nb::cast<FloatArray>(r.image), "RenderResult.image");
  if (out.image.channels != 3)
    throw nb::value_error(concat("RenderResult.image: expected shape (height, width, 3), got ",
                                 out.image.channels, " channel(s)").c_str());
  for (auto [key, value] : r.aovs) {
    const std::string name = nb::cast<std::string>(key);
    out.aovs[name] = numpy_to_image(nb::cast<FloatArray>(value), ("RenderResult.aovs['" + name + "']").c_str());
  }
  nb::gil_scoped_release release;
  write_render_output(path, out, exposure);
}

// Runs render() on a worker thread; see the file comment.
// `progress` (None or a callable(done, total)) is called from this thread between waits;
// with `keep_on_interrupt` a KeyboardInterrupt is swallowed and the finished pixels returned
// (flagged cancelled), as the command line does.
RenderResult render_interruptible(const Scene& scene, Integrator& integrator, const RenderSettings& settings,
                                  nb::object progress = nb::none(), bool keep_on_interrupt = false) {
  std::atomic<bool> cancel{false};
  std::atomic<size_t> progress_done{0}, progress_total{0};
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;
  RenderResult result;
  std::exception_ptr error;

  RenderControl control;
  control.cancel = &cancel;
  if (!progress.is_none())
    control.progress = [&](size_t done, size_t total) {
      progress_total.store(total);
      size_t seen = progress_done.load();
      while (done > seen && !progress_done.compare_exchange_weak(seen, done)) {
      }
    };
  std::thread worker([&] {
    try {
      result = render(scene, integrator, settings, control);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    finished_cv.notify_all();
  });
  // Whatever happens below, the worker must not outlive this frame.
  struct Joiner {
    std::thread& worker;
    std::atomic<bool>& cancel;
    ~Joiner() {
      if (!worker.joinable()) return;
      cancel.store(true);
      nb::gil_scoped_release release;
      worker.join();
    }
  } joiner{worker, cancel};

  for (;;) {
    bool done;
    {
      nb::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      done = finished_cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; });
    }
    if (done) break;
    if (!progress.is_none() && progress_total.load() > 0) progress(progress_done.load(), progress_total.load());
    if (PyErr_CheckSignals() != 0) {  // a handler raised, e.g. KeyboardInterrupt
      cancel.store(true);
      {
        nb::gil_scoped_release release;  // the exception stays pending in this thread's state
        worker.join();
      }
      if (keep_on_interrupt && PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
        PyErr_Clear();
        break;
      }
      throw nb::python_error();
    }
  }
  worker.join();
  if (!progress.is_none() && !error && progress_total.load() > 0) progress(progress_done.load(), progress_total.load());
  if (error) std::rethrow_exception(error);
  return result;
}

}  // namespace

RenderSettings python_render_settings(const Scene& scene, std::optional<int> spp, int64_t seed, int threads,
                                      std::optional<std::array<int, 4>> crop, const std::string& filter,
                                      float filter_radius, bool aovs, float filter_sigma) {
  if (seed < 0) throw nb::value_error(concat("seed must be >= 0, got ", seed).c_str());
  RenderSettings settings;
  settings.spp = spp.value_or(scene.description().render.spp);
  settings.seed = uint64_t(seed);
  settings.threads = threads;
  settings.crop = crop;
  settings.filter = PixelFilter::parse_type(filter);
  settings.filter_radius = filter_radius;
  settings.filter_sigma = filter_sigma;
  PixelFilter check_filter(settings.filter, filter_radius, filter_sigma);  // fails here rather than in the worker
  settings.aovs = aovs;
  check_render_settings(settings, scene);
  return settings;
}

namespace {

std::unique_ptr<PyRenderResult> render_scene(const PyScene& py_scene, const std::optional<std::string>& integrator_name,
                                             std::optional<int> spp, int64_t seed, int threads,
                                             std::optional<std::array<int, 4>> crop, const std::string& filter,
                                             float filter_radius, bool aovs, const std::string& params_json,
                                             nb::object progress, bool keep_on_interrupt, float filter_sigma) {
  const Scene& scene = *py_scene.scene;
  const RenderSettings settings =
      python_render_settings(scene, spp, seed, threads, crop, filter, filter_radius, aovs, filter_sigma);
  const std::string name = integrator_name.value_or(scene.description().render.integrator);
  auto integrator = make_integrator(name, parse_python_json(params_json, "python"), "python");

  RenderResult result = render_interruptible(scene, *integrator, settings, progress, keep_on_interrupt);

  auto out = std::make_unique<PyRenderResult>();
  out->image = image_to_numpy(std::move(result.image), false);
  for (auto& [aov, image] : result.aovs) out->aovs[nb::str(aov.data(), aov.size())] = image_to_numpy(std::move(image), true);
  out->stats = json_to_python(result.stats);
  out->cancelled = result.cancelled;
  out->pixels_done = result.pixels_done;
  out->pixels_total = result.pixels_total;
  out->window = result.window;
  return out;
}

}  // namespace

void bind_render(nb::module_& m) {
  nb::class_<PyRenderResult>(m, "RenderResult", "The outcome of nearfar.render().")
      .def_prop_ro("image", [](const PyRenderResult& r) { return r.image; },
                   "Linear RGB, float32, shape (height, width, 3) of the rendered window.")
      .def_prop_ro("aovs", [](const PyRenderResult& r) { return r.aovs; },
                   "Auxiliary images (empty when render(aovs=False)): 'albedo' and 'normal' "
                   "(height, width, 3), 'depth' (height, width); float32.")
      .def_prop_ro("stats", [](const PyRenderResult& r) { return r.stats; },
                   "Statistics as a dict: 'phases' (seconds per phase), 'counters' (e.g. 'rays.total'), "
                   "'integrator', 'settings', 'spp', 'seed', 'cancelled'.")
      .def_ro("cancelled", &PyRenderResult::cancelled, "True when not every pixel was finished.")
      .def_ro("pixels_done", &PyRenderResult::pixels_done)
      .def_ro("pixels_total", &PyRenderResult::pixels_total)
      .def_prop_ro("window",
                   [](const PyRenderResult& r) { return std::make_tuple(r.window[0], r.window[1], r.window[2], r.window[3]); },
                   "(x0, y0, x1, y1) rendered, x1 and y1 exclusive.")
      .def("write", &write_result, "path"_a, "exposure"_a = 0.0f,
           "Writes the image by extension like the command line: .exr (RGB plus the AOV layers), "
           ".pfm (RGB), .png (8-bit sRGB after `exposure` stops). Parent folders are created.")
      .def("__repr__", [](const PyRenderResult& r) {
        return concat("<nearfar.RenderResult ", r.window[2] - r.window[0], "x", r.window[3] - r.window[1],
                      ", ", r.pixels_done, "/", r.pixels_total, " pixels", r.cancelled ? ", cancelled" : "", ">");
      });

  m.def("assemble_result",
        [](nb::object image, nb::dict aovs, nb::object stats, bool cancelled, size_t pixels_done, size_t pixels_total,
           std::array<int, 4> window) {
          auto out = std::make_unique<PyRenderResult>();
          out->image = image;
          out->aovs = aovs;
          out->stats = stats;
          out->cancelled = cancelled;
          out->pixels_done = pixels_done;
          out->pixels_total = pixels_total;
          out->window = window;
          return out;
        },
        "image"_a, "aovs"_a, "stats"_a, "cancelled"_a, "pixels_done"_a, "pixels_total"_a, "window"_a,
        "A RenderResult from arrays made elsewhere (a distributed render stitches its tiles into them).");
  m.def("render", &render_scene, "scene"_a, "integrator"_a.none(), "spp"_a.none(), "seed"_a, "threads"_a,
        "crop"_a.none(), "filter"_a, "filter_radius"_a, "aovs"_a, "params_json"_a, "progress"_a = nb::none(),
        "keep_on_interrupt"_a = false, "filter_sigma"_a = 0.0f,
        "Renders `scene`; `params_json` is a JSON object of integrator parameters. Releases the GIL; "
        "a KeyboardInterrupt (Ctrl-C) cancels the render and propagates (with keep_on_interrupt: the "
        "finished pixels are returned, flagged cancelled). `progress`: None or callable(done, total) pixels. "
        "See nearfar.render().");
  m.def("integrators", [] {
        std::vector<std::string> names;
        for (const auto& e : list_integrators()) names.push_back(e.name);
        return names;
      },
      "Names of the available integrators.");
}

}  // namespace nearfar::python
