// The nearfar command line: thin; it parses options and calls the library.
//   nearfar render SCENE -o OUT [-o OUT2] [--integrator NAME] [--spp N] [--seed S] ...
//                  [--workers N | --scheduler ADDRESS]   (a distributed render: Python, Dask)
//   nearfar info SCENE [--json]
//   nearfar convert IN.pbrt|IN.gltf|IN.glb OUT.json
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "nearfar/integrators/memory_estimate.h"
#include "nearfar/integrators/registry.h"
#include "nearfar/render/output.h"
#include "nearfar/render/render_loop.h"
#include "nearfar/scene/convert.h"
#include "nearfar/scene/scene.h"
#include "nearfar/util/log.h"
#include "nearfar/util/memory_budget.h"
#include "nearfar/util/params.h"
#include "nearfar/util/stats.h"
#include "progress_bar.h"
#include "python_tools.h"

namespace {

// The one flag a signal handler may touch; it lives only in this program, not in the library.
std::atomic<bool> g_cancel{false};
void on_interrupt(int) { g_cancel.store(true); }

std::array<int, 4> parse_crop(const std::string& text) {
  std::array<int, 4> c{};
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &c[0], &c[1], &c[2], &c[3], &extra) != 4)
    throw nearfar::Error("--crop: expected x0,y0,x1,y1 (four integers, pixels, x1 and y1 exclusive), got '" + text + "'");
  return c;
}

// --max-memory GB: the budget of util/memory_budget.h for this process (it reads the variable).
void set_max_memory(double gb) {
  if (gb > 0) setenv(nearfar::kMemoryBudgetVariable, nearfar::concat(gb).c_str(), 1);
  nearfar::memory_budget_bytes();  // a bad NEARFAR_MAX_MEMORY_GB fails here, before loading
}

std::string integrator_help() {
  std::string s = "Final-gather method:";
  for (const auto& e : nearfar::list_integrators()) s += "\n  " + e.name + ": " + e.summary;
  return s;
}

int run_render(const std::string& scene_path, const std::vector<std::string>& outputs,
               const std::string& integrator_name, int spp, int64_t seed, int threads,
               const std::string& crop, const std::vector<std::string>& sets,
               const std::string& filter, float filter_radius, float exposure, bool no_aovs,
               const std::string& stats_json, bool quiet) {
  nearfar::Logger log;
  auto scene = nearfar::load_scene(scene_path, log);
  const auto& defaults = scene->description().render;
  nearfar::RenderSettings settings;
  settings.spp = spp > 0 ? spp : defaults.spp;
  settings.seed = uint64_t(seed);
  settings.threads = threads;
  // What the command line leaves unset comes from the scene file (pbrt's cropwindow, PixelFilter).
  if (!crop.empty()) settings.crop = parse_crop(crop);
  else settings.crop = defaults.crop;
  if (!filter.empty() || !defaults.filter) {
    settings.filter = nearfar::PixelFilter::parse_type(filter.empty() ? "box" : filter);
    settings.filter_radius = filter_radius;
  } else {
    settings.filter = defaults.filter->type;
    settings.filter_radius = defaults.filter->radius;
    settings.filter_sigma = defaults.filter->sigma;
  }
  settings.aovs = !no_aovs;
  const std::string name = integrator_name.empty() ? defaults.integrator : integrator_name;
  nearfar::Json params = nearfar::parse_key_values(sets);
  // The scene's max_depth (pbrt's maxdepth) for integrators that have one, unless --set gives it.
  if (defaults.max_depth && !params.contains("max_depth") &&
      nearfar::make_integrator(name, params, "--set")->settings().contains("max_depth"))
    params["max_depth"] = *defaults.max_depth;
  auto integrator = nearfar::make_integrator(name, params, "--set");
  nearfar::check_render_settings(settings, *scene);
  {
    const int w = settings.crop ? (*settings.crop)[2] - (*settings.crop)[0] : scene->camera().width();
    const int h = settings.crop ? (*settings.crop)[3] - (*settings.crop)[1] : scene->camera().height();
    nearfar::check_render_memory(*integrator, size_t(w) * size_t(h), settings.aovs, w, h);
  }
  if (!quiet)
    log.info(nearfar::concat("nearfar: ", scene_path, ": ", scene->triangle_count(), " triangles, ",
                             scene->camera().width(), "x", scene->camera().height(), ", ",
                             settings.spp, " spp, integrator ", name, " ",
                             nearfar::strip_locations(integrator->settings()).dump()));

  nearfar::ProgressBar bar("rendering", !quiet);
  nearfar::RenderControl control;
  control.cancel = &g_cancel;
  control.progress = [&](size_t done, size_t total) { bar.update(done, total); };
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  nearfar::RenderResult result = nearfar::render(*scene, *integrator, settings, control);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  bar.finish();

  for (const auto& out : outputs) {
    nearfar::write_render_output(out, result, exposure);
    if (!quiet) log.info("wrote " + out);
  }
  if (!stats_json.empty()) {
    std::FILE* f = std::fopen(stats_json.c_str(), "w");
    if (!f) throw nearfar::Error(nearfar::SourceLocation{stats_json}, "cannot write statistics file");
    std::fputs(result.stats.dump(2).c_str(), f);
    std::fclose(f);
  }
  if (!quiet) {
    std::cerr << "statistics:\n" << nearfar::format_stats(result.stats);
  }
  if (result.stats.contains("warnings"))
    for (const auto& w : result.stats["warnings"]) log.warn(w.get<std::string>());
  if (result.cancelled) {
    log.warn(nearfar::concat("interrupted: ", result.pixels_done, " of ", result.pixels_total,
                             " pixels finished; unfinished pixels are black in the output"));
    return 130;
  }
  return 0;
}

int run_info(const std::string& scene_path, bool as_json) {
  nearfar::Logger log;
  auto scene = nearfar::load_scene(scene_path, log);
  const nearfar::Json info = scene->info();
  if (as_json) {
    std::cout << info.dump(2) << "\n";
    return 0;
  }
  const auto& b = info["bounds"];
  std::printf("scene:        %s\n", scene_path.c_str());
  std::printf("triangles:    %zu (%zu vertices, %zu shapes)\n", scene->triangle_count(),
              info["vertices"].get<size_t>(), info["shapes"].get<size_t>());
  std::printf("materials:    %zu (%zu textures)\n", info["materials"].get<size_t>(), info["textures"].get<size_t>());
  const auto& l = info["lights"];
  std::printf("lights:       %d area, %d directional, %d point, %d environment\n", l["area"].get<int>(),
              l["directional"].get<int>(), l["point"].get<int>(), l["environment"].get<int>());
  std::printf("bounds:       [%g, %g, %g] - [%g, %g, %g]\n", b["lower"][0].get<double>(), b["lower"][1].get<double>(),
              b["lower"][2].get<double>(), b["upper"][0].get<double>(), b["upper"][1].get<double>(), b["upper"][2].get<double>());
  std::printf("camera:       %dx%d\n", scene->camera().width(), scene->camera().height());
  std::printf("memory:       %.1f MiB (geometry, textures, BVH)\n", scene->memory_bytes() / 1048576.0);
  std::printf("load:         %.3f s, BVH build %.3f s\n", scene->timings().load_seconds, scene->timings().build_seconds);
  return 0;
}

int run_convert(const std::string& in_path, const std::string& out_path, bool quiet) {
  nearfar::Logger log;
  const nearfar::SceneDescription d = nearfar::load_scene_description(in_path);
  for (const auto& w : d.warnings) log.warn(w);
  const nearfar::ConversionReport r = nearfar::convert_scene(d, out_path);
  if (!quiet)
    log.info(nearfar::concat("wrote ", out_path, ": ", r.shapes, " shapes, ", r.triangles, " triangles, ",
                             r.mesh_files, " mesh files in ", r.mesh_dir.string()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nearfar: diffuse global illumination by irradiance decomposition (Arikan et al. 2005)"};
  app.require_subcommand(1);

  auto* render = app.add_subcommand("render", "Render a scene to image files");
  std::string scene_path, integrator, crop, filter, stats_json;
  std::vector<std::string> outputs, sets;
  int spp = 0, threads = 0;
  int64_t seed = 0;
  float filter_radius = 0.5f, exposure = 0.0f;
  double max_memory_gb = 0;
  const std::string max_memory_help =
      "Memory limit in GB (1e9 bytes) for images, textures and decompressed files; default: NEARFAR_MAX_MEMORY_GB, "
      "else 3/4 of the machine's RAM";
  bool no_aovs = false, quiet = false;
  render->add_option("scene", scene_path, "Scene file (.json, .pbrt, .gltf, .glb)")->required()->check(CLI::ExistingFile);
  render->add_option("-o,--output", outputs, "Output image (.exr with AOVs, .pfm, .png); repeat for several")->required();
  render->add_option("-i,--integrator", integrator, integrator_help() + "\n(default: the scene's render.integrator, else path)");
  render->add_option("--spp", spp, "Samples per pixel (default: the scene's render.spp)")->check(CLI::Range(1, 1 << 20));
  render->add_option("--seed", seed, "Random seed; the same seed gives the same image at any thread count")->check(CLI::NonNegativeNumber);
  render->add_option("--threads", threads, "Worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
  render->add_option("--crop", crop, "Render only the window x0,y0,x1,y1 (pixels; x1, y1 exclusive)");
  render->add_option("--set", sets, "Integrator parameter key=value (repeatable), e.g. --set max_depth=8");
  render->add_option("--filter", filter, "Pixel filter: box, tent, gaussian, mitchell or lanczos (default: the scene's, else box)")
      ->check(CLI::IsMember({"box", "tent", "gaussian", "mitchell", "lanczos"}));
  render->add_option("--filter-radius", filter_radius, "Pixel filter radius in pixels")->check(CLI::Range(0.01f, 16.0f));
  render->add_option("--exposure", exposure, "Exposure in stops for PNG output");
  render->add_flag("--no-aovs", no_aovs, "Do not compute the albedo, normal and depth AOVs");
  render->add_option("--stats-json", stats_json, "Write the render statistics to this JSON file");
  render->add_flag("-q,--quiet", quiet, "No progress bar or statistics");
  // A distributed render is Python (Dask): with --workers or --scheduler the whole command goes
  // to `python -m nearfar render` (python/nearfar/cli/render.py), which takes the same options.
  int workers = 0, tasks_per_worker = 4;
  std::string scheduler, shared_path;
  render->add_option("--workers", workers, "Render on a local Dask cluster of N worker processes (Python)")->check(CLI::PositiveNumber);
  render->add_option("--scheduler", scheduler, "Render on the Dask cluster of a running scheduler, e.g. tcp://host:8786 (Python)");
  render->add_option("--shared-path", shared_path, "With --workers/--scheduler: the scene file's path on the workers (nothing is shipped)");
  render->add_option("--tasks-per-worker", tasks_per_worker, "With --workers/--scheduler: row bands and record chunks per worker")->check(CLI::PositiveNumber);
  render->add_option("--max-memory", max_memory_gb, max_memory_help)->check(CLI::PositiveNumber);

  auto* info = app.add_subcommand("info", "Print what a scene file contains");
  std::string info_path;
  bool info_json = false;
  info->add_option("scene", info_path, "Scene file")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", info_json, "Print JSON");
  info->add_option("--max-memory", max_memory_gb, max_memory_help)->check(CLI::PositiveNumber);

  // Python tools: every argument after the subcommand goes to `python -m nearfar <tool>`.
  auto* compare = app.add_subcommand("compare", "Error metrics (relMSE, RMSE, SSIM, FLIP) vs a reference (Python; --help)");
  auto* bench = app.add_subcommand("bench", "Render a spec of scenes x settings; results.json + HTML report (Python; --help)");
  for (auto* tool : {compare, bench}) tool->prefix_command()->set_help_flag();

  auto* convert = app.add_subcommand("convert", "Convert a pbrt-v4 or glTF scene to the native JSON format");
  std::string convert_in, convert_out;
  bool convert_quiet = false;
  convert->add_option("input", convert_in, "Scene file (.pbrt, .gltf, .glb, .json)")->required()->check(CLI::ExistingFile);
  convert->add_option("output", convert_out, "Output JSON; meshes go to binary PLY files in <output stem>_meshes/")->required();
  convert->add_flag("-q,--quiet", convert_quiet, "No summary");
  convert->add_option("--max-memory", max_memory_gb, max_memory_help)->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);
  if (compare->parsed()) return run_python_tool("compare", compare->remaining(), argv[0]);
  if (bench->parsed()) return run_python_tool("bench", bench->remaining(), argv[0]);
  if (render->parsed() && (workers > 0 || !scheduler.empty()))
    return run_python_tool("render", std::vector<std::string>(argv + 2, argv + argc), argv[0]);
  try {
    set_max_memory(max_memory_gb);
    if (render->parsed())
      return run_render(scene_path, outputs, integrator, spp, seed, threads, crop, sets, filter,
                        filter_radius, exposure, no_aovs, stats_json, quiet);
    if (info->parsed()) return run_info(info_path, info_json);
    if (convert->parsed()) return run_convert(convert_in, convert_out, convert_quiet);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
