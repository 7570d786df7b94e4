// One render cut into steps that run as tasks on several processes (a distributed render,
// python/nearfar/distributed/). Every process makes its own RenderJob from the same scene,
// integrator name, parameters and settings; it runs the integrator's build, either whole
// (prepare(): path, gather and the others, whose build is cheap or rebuilt from the seed) or in
// the phases of radiance_cache/phases.h and irradiance_cache/phases.h, and then renders regions
// of the window. The same inputs give the same pixels as render() (render_loop.h) on one process.
#pragma once

#include <tbb/task_arena.h>

#include <array>
#include <atomic>
#include <memory>
#include <string>

#include "nearfar/render/render_loop.h"
#include "nearfar/render/render_region.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/util/stats.h"

namespace nearfar {

class Integrator;
class Scene;
struct PrepareContext;

class RenderJob {
 public:
  // Checks the settings against the scene and the parameters (throws Error). `scene` must
  // outlive the job.
  RenderJob(const Scene& scene, const std::string& integrator, const Json& params, const RenderSettings& settings);
  ~RenderJob();

  const Scene& scene() const { return scene_; }
  Integrator& integrator() { return *integrator_; }
  const Integrator& integrator() const { return *integrator_; }
  const ImageSampling& image() const { return image_; }
  const RenderSettings& settings() const { return settings_; }
  // The build phases' times ("gi_solution", ...) of this process.
  Stats& stats() { return stats_; }
  int threads() const { return threads_; }

  // Runs f in the job's task arena (settings.threads threads, 0: all cores).
  template <class F>
  void run(F&& f) {
    arena_.execute(std::forward<F>(f));
  }
  // A prepare context over the job's image sampling and statistics.
  PrepareContext context(const std::atomic<bool>* cancel);

  // The integrator's whole prepare() in the arena, timed as "prepare".
  void prepare(const std::atomic<bool>* cancel);
  // render_region in the arena.
  RegionPixels render(const std::array<int, 4>& region, const std::atomic<bool>* cancel);
  // integrator.report() into fresh statistics: what a render adds once the image is done.
  Json report() const;

 private:
  const Scene& scene_;
  RenderSettings settings_;
  std::unique_ptr<Integrator> integrator_;
  ImageSampling image_;
  Stats stats_;
  int threads_ = 1;
  tbb::task_arena arena_;
};

}  // namespace nearfar
