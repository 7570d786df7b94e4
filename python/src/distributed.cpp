// nearfar._nearfar.RenderJob and the scene loads that record their files: the steps of a render
// that nearfar.distributed runs as Dask tasks on several processes (render/render_job.h,
// radiance_cache/phases.h, irradiance_cache/phases.h). Every call that computes releases the GIL.
// Blobs cross as Python bytes; a job is used by one task at a time (the Python side locks it).
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <chrono>

#include "bindings.h"
#include "convert.h"
#include "nearfar/integrators/irradiance_cache/phases.h"
#include "nearfar/integrators/radiance_cache/phases.h"
#include "nearfar/render/render_job.h"
#include "nearfar/scene/json_scene.h"
#include "nearfar/util/file_trail.h"
#include "nearfar/util/timing.h"

namespace nearfar::python {

using namespace nb::literals;

namespace {

struct PyRenderJob {
  nb::object scene_owner;  // the nearfar.Scene the job renders (kept alive)
  std::unique_ptr<RenderJob> job;
  std::unique_ptr<PrimingState> priming;
  std::string method;  // "radiance_cache", "irradiance_cache" or "whole" (prepare() on each process)

  RadianceCacheIntegrator& radiance_cache() {
    if (method != "radiance_cache") throw Error("this render job's integrator is not radiance_cache");
    return dynamic_cast<RadianceCacheIntegrator&>(job->integrator());
  }
  IrradianceCacheIntegrator& irradiance_cache() {
    if (method != "irradiance_cache") throw Error("this render job's integrator is not irradiance_cache");
    return dynamic_cast<IrradianceCacheIntegrator&>(job->integrator());
  }
  PrimingState& priming_state() {
    if (!priming) throw Error("the irradiance cache's priming has not begun (call ic_prepare_gi first)");
    return *priming;
  }
};

std::unique_ptr<PyRenderJob> make_job(nb::object scene_object, const std::optional<std::string>& integrator_name,
                                      std::optional<int> spp, int64_t seed, int threads,
                                      std::optional<std::array<int, 4>> crop, const std::string& filter,
                                      float filter_radius, bool aovs, const std::string& params_json,
                                      float filter_sigma) {
  const PyScene& py_scene = nb::cast<const PyScene&>(scene_object);
  const Scene& scene = *py_scene.scene;
  const RenderSettings settings =
      python_render_settings(scene, spp, seed, threads, crop, filter, filter_radius, aovs, filter_sigma);
  const std::string name = integrator_name.value_or(scene.description().render.integrator);
  auto out = std::make_unique<PyRenderJob>();
  out->scene_owner = scene_object;
  out->job = std::make_unique<RenderJob>(scene, name, parse_python_json(params_json, "python"), settings);
  Integrator& integrator = out->job->integrator();
  // The exact types: irradiance_cache_records wraps an irradiance cache it does not expose, and
  // is prepared whole on each process.
  if (dynamic_cast<RadianceCacheIntegrator*>(&integrator)) out->method = "radiance_cache";
  else if (dynamic_cast<IrradianceCacheIntegrator*>(&integrator)) out->method = "irradiance_cache";
  else out->method = "whole";
  return out;
}

std::vector<std::string_view> views(const std::vector<nb::bytes>& blobs) {
  std::vector<std::string_view> out;
  out.reserve(blobs.size());
  for (const nb::bytes& b : blobs) out.emplace_back(b.c_str(), b.size());
  return out;
}

nb::bytes to_bytes(const std::string& s) { return nb::bytes(s.data(), s.size()); }

nb::dict region_to_python(RegionPixels&& p, bool aovs, double seconds) {
  nb::dict d;
  d["image"] = image_to_numpy(std::move(p.image), false);
  if (aovs) {
    d["albedo"] = image_to_numpy(std::move(p.albedo), false);
    d["normal"] = image_to_numpy(std::move(p.normal), false);
    d["depth"] = image_to_numpy(std::move(p.depth), true);
  }
  d["pixels_done"] = p.pixels_done;
  d["rays_closest"] = p.closest;
  d["rays_shadow"] = p.shadow;
  d["samples_dropped"] = p.dropped_samples;
  d["samples_aov_dropped"] = p.dropped_aov_samples;
  d["seconds"] = seconds;
  return d;
}

// Loads under a FileTrail: the scene and every file it read (absolute, lexically normal paths).
nb::tuple load_recording_files(const std::filesystem::path& path, const std::optional<std::string>& dict_text) {
  LogCollector logs;
  auto out = std::make_unique<PyScene>();
  std::vector<std::string> files;
  {
    nb::gil_scoped_release release;
    FileTrail trail;
    if (dict_text) {
      const auto start = std::chrono::steady_clock::now();
      const Json root = parse_python_json(*dict_text, "<dict>");
      SceneDescription description = parse_json_scene(root, "<dict>", path);
      const double parse = seconds_since(start);
      out->scene = Scene::build(std::move(description), logs.logger());
      out->scene->timings().load_seconds += parse;
      out->dict_text = *dict_text;
      out->dict_base_dir = path.string();
    } else {
      out->scene = load_scene(path, logs.logger());
    }
    for (const auto& f : trail.files()) files.push_back(f.string());
  }
  out->warnings = logs.take();
  return nb::make_tuple(std::move(out), files);
}

}  // namespace

void bind_render_job(nb::module_& m) {
  nb::class_<PyRenderJob>(m, "RenderJob",
                          "One render cut into steps for a distributed render (nearfar.distributed): each process "
                          "makes its own from the same scene and arguments as nearfar.render().")
      .def("__init__",
           [](PyRenderJob* self, nb::object scene, const std::optional<std::string>& integrator, std::optional<int> spp,
              int64_t seed, int threads, std::optional<std::array<int, 4>> crop, const std::string& filter,
              float filter_radius, bool aovs, const std::string& params_json, float filter_sigma) {
             new (self) PyRenderJob(std::move(*make_job(scene, integrator, spp, seed, threads, crop, filter,
                                                        filter_radius, aovs, params_json, filter_sigma)));
           },
           "scene"_a, "integrator"_a.none(), "spp"_a.none(), "seed"_a, "threads"_a, "crop"_a.none(), "filter"_a,
           "filter_radius"_a, "aovs"_a, "params_json"_a, "filter_sigma"_a = 0.0f)
      .def_ro("method", &PyRenderJob::method,
              "How the build is spread: 'radiance_cache', 'irradiance_cache', or 'whole' (prepare() on each process).")
      .def_prop_ro("integrator_name", [](const PyRenderJob& j) { return j.job->integrator().name(); })
      .def_prop_ro("integrator_settings", [](const PyRenderJob& j) { return json_to_python(j.job->integrator().settings()); })
      .def_prop_ro("window", [](const PyRenderJob& j) { return j.job->image().window(); })
      .def_prop_ro("spp", [](const PyRenderJob& j) { return j.job->settings().spp; })
      .def_prop_ro("threads", [](const PyRenderJob& j) { return j.job->threads(); })
      .def("build_stats", [](PyRenderJob& j) { return json_to_python(j.job->stats().to_json()); },
           "The build phases' times on this process ('prepare', 'gi_solution', ...).")
      .def("report", [](const PyRenderJob& j) { return json_to_python(j.job->report()); },
           "The integrator's counters as a render adds them after the image (dict like RenderResult.stats).")
      .def("prepare",
           [](PyRenderJob& j) {
             nb::gil_scoped_release release;
             j.job->prepare(nullptr);
           },
           "The integrator's whole prepare() on this process.")
      .def("render_region",
           [](PyRenderJob& j, std::array<int, 4> region) {
             RegionPixels p;
             const auto start = std::chrono::steady_clock::now();
             const uint64_t refused_before = j.job->scene().refused_rays();
             {
               nb::gil_scoped_release release;
               p = j.job->render(region, nullptr);
             }
             nb::dict d = region_to_python(std::move(p), j.job->settings().aovs, seconds_since(start));
             d["rays_refused"] = j.job->scene().refused_rays() - refused_before;
             return d;
           },
           "region"_a,
           "Renders (x0, y0, x1, y1) in image pixels: dict of 'image' (and 'albedo', 'normal', 'depth'), "
           "'pixels_done', 'rays_closest', 'rays_shadow', 'rays_refused', 'samples_dropped', "
           "'samples_aov_dropped', 'seconds'.")
      // radiance_cache (radiance_cache/phases.h)
      .def("rc_prepare_gi",
           [](PyRenderJob& j) {
             RadianceCacheIntegrator& rc = j.radiance_cache();
             nb::gil_scoped_release release;
             PrepareContext context = j.job->context(nullptr);
             j.job->run([&] { rc.prepare_gi_solution(j.job->scene(), context); });
           },
           "Step 0 on each process: alpha and the GI solution (rebuilt from the seed).")
      .def("rc_collect",
           [](PyRenderJob& j, int y0, int y1) {
             j.radiance_cache();
             std::string blob;
             {
               nb::gil_scoped_release release;
               j.job->run([&] { blob = collect_shading_points_rows(j.job->scene(), j.job->image(), y0, y1); });
             }
             return to_bytes(blob);
           },
           "y0"_a, "y1"_a, "Step 1: the shading points of window rows [y0, y1).")
      .def("rc_cluster",
           [](PyRenderJob& j, const std::vector<nb::bytes>& bands, int chunk_count) {
             RadianceCacheIntegrator& rc = j.radiance_cache();
             const auto band_views = views(bands);
             ClusteredPoints c;
             const auto start = std::chrono::steady_clock::now();
             {
               nb::gil_scoped_release release;
               j.job->run([&] { c = cluster_into_chunks(rc, j.job->scene(), band_views, chunk_count); });
             }
             const double seconds = seconds_since(start);
             nb::list chunks;
             for (const auto& s : c.chunks) chunks.append(to_bytes(s));
             nb::dict meta;
             meta["shading_points"] = c.shading_points;
             meta["pixel_footprint"] = c.pixel_footprint;
             meta["clusters"] = c.clusters;
             meta["seconds"] = seconds;
             return nb::make_tuple(chunks, meta);
           },
           "bands"_a, "chunk_count"_a,
           "Step 2 (one process): clusters of every band's points, in chunks: (list of chunk blobs, meta dict). "
           "Needs rc_prepare_gi (alpha).")
      .def("rc_fit",
           [](PyRenderJob& j, nb::bytes chunk) {
             RadianceCacheIntegrator& rc = j.radiance_cache();
             const std::string_view view(chunk.c_str(), chunk.size());
             FittedChunk f;
             {
               nb::gil_scoped_release release;
               j.job->run([&] { f = fit_chunk(rc, j.job->scene(), view, j.job->image().seed(), nullptr); });
             }
             return nb::make_tuple(to_bytes(f.records), f.stats.rays, f.stats.aborted_clusters);
           },
           "chunk"_a, "Step 3: a chunk's records: (records blob, far-field rays, clusters split by near hits).")
      .def("rc_install",
           [](PyRenderJob& j, const std::vector<nb::bytes>& records, uint64_t rays, uint64_t aborted,
              size_t shading_points, double pixel_footprint) {
             RadianceCacheIntegrator& rc = j.radiance_cache();
             const auto record_views = views(records);
             nb::gil_scoped_release release;
             FarFieldStats stats;
             stats.rays = rays;
             stats.aborted_clusters = aborted;
             install_far_field(rc, j.job->scene(), record_views, stats, shading_points, pixel_footprint);
             PrepareContext context = j.job->context(nullptr);
             j.job->run([&] { rc.prepare_near_field(j.job->scene(), context); });
           },
           "records"_a, "rays"_a, "aborted"_a, "shading_points"_a, "pixel_footprint"_a,
           "Step 4 on each process: every chunk's records (in chunk order), then the near field.")
      // irradiance_cache (irradiance_cache/phases.h)
      .def("ic_prepare_gi",
           [](PyRenderJob& j) {
             IrradianceCacheIntegrator& ic = j.irradiance_cache();
             nb::gil_scoped_release release;
             PrepareContext context = j.job->context(nullptr);
             j.job->run([&] { ic.prepare_gi_solution(j.job->scene(), context); });
             j.priming = std::make_unique<PrimingState>(ic, j.job->scene(), j.job->image());
           },
           "Step 0 on each process: the GI solution (rebuilt from the seed) and an empty cache.")
      .def_prop_ro("ic_pass_count",
                   [](PyRenderJob& j) {
                     // Known before the GI solution: a state made here is replaced by ic_prepare_gi.
                     if (!j.priming)
                       j.priming = std::make_unique<PrimingState>(j.irradiance_cache(), j.job->scene(), j.job->image());
                     return j.priming->pass_count();
                   },
                   "The number of priming passes.")
      .def_prop_ro("ic_passes_added", [](PyRenderJob& j) { return j.priming_state().passes_added(); })
      .def("ic_pass",
           [](PyRenderJob& j, int pass, int y0, int y1) {
             PrimingState& state = j.priming_state();
             PrimingState::BandRecords r;
             {
               nb::gil_scoped_release release;
               j.job->run([&] { r = state.pass_records(pass, y0, y1, nullptr); });
             }
             nb::dict d;
             d["records"] = to_bytes(r.records);
             d["candidates"] = r.candidates;
             d["rays_closest"] = r.closest;
             d["rays_shadow"] = r.shadow;
             d["point_rays_closest"] = r.point_closest;
             d["point_rays_shadow"] = r.point_shadow;
             return d;
           },
           "pass"_a, "y0"_a, "y1"_a, "The records priming pass `pass` makes in window rows [y0, y1) (dict).")
      .def("ic_add_pass",
           [](PyRenderJob& j, const std::vector<nb::bytes>& bands) {
             PrimingState& state = j.priming_state();
             const auto band_views = views(bands);
             nb::gil_scoped_release release;
             state.add_pass(band_views);
           },
           "bands"_a, "Adds the next pass's records: every band's blob, in band order.")
      .def("ic_restart", [](PyRenderJob& j) { j.priming_state().restart(); }, "An empty cache (no pass added).")
      .def("ic_finish",
           [](PyRenderJob& j, size_t prime_points, uint64_t closest, uint64_t shadow) {
             j.priming_state().finish(prime_points, closest, shadow);
           },
           "prime_points"_a, "rays_closest"_a, "rays_shadow"_a, "The priming counters, totalled over every task.");

  m.def("format_stats", [](const std::string& stats_json) { return format_stats(parse_python_json(stats_json, "stats")); },
        "stats_json"_a, "The command line's summary of RenderResult.stats (given as JSON text).");
  m.def("load_recording_files", &load_recording_files, "path"_a, "dict_text"_a.none(),
        "Loads a scene file (or, with dict_text, JSON text whose relative paths resolve against `path`) and "
        "returns (Scene, files read): what a distributed render ships to its workers.");
}

}  // namespace nearfar::python
