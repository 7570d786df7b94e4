#include "nearfar/render/render_job.h"

#include <algorithm>
#include <thread>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/registry.h"
#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

int resolve_threads(int threads) {
  return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

RenderJob::RenderJob(const Scene& scene, const std::string& integrator, const Json& params,
                     const RenderSettings& settings)
    : scene_(scene),
      settings_((check_render_settings(settings, scene), settings)),
      integrator_(make_integrator(integrator, params, "render job")),
      image_(scene.camera(), settings.seed, settings.crop, settings.filter, settings.filter_radius,
             settings.filter_sigma),
      threads_(resolve_threads(settings.threads)),
      arena_(threads_) {}

RenderJob::~RenderJob() = default;

PrepareContext RenderJob::context(const std::atomic<bool>* cancel) { return PrepareContext{image_, cancel, stats_, settings_.spp}; }

void RenderJob::prepare(const std::atomic<bool>* cancel) {
  ScopedTimer timer(stats_, "prepare");
  PrepareContext ctx = context(cancel);
  run([&] { integrator_->prepare(scene_, ctx); });
}

RegionPixels RenderJob::render(const std::array<int, 4>& region, const std::atomic<bool>* cancel) {
  const auto& w = image_.window();
  if (region[0] < w[0] || region[1] < w[1] || region[2] > w[2] || region[3] > w[3] || region[0] >= region[2] ||
      region[1] >= region[3])
    throw Error(concat("region ", region[0], ",", region[1], ",", region[2], ",", region[3],
                       " must be a non-empty part of the window ", w[0], ",", w[1], ",", w[2], ",", w[3]));
  RenderControl control;
  control.cancel = cancel;
  RegionPixels out;
  run([&] { out = render_region(scene_, *integrator_, image_, settings_, region, control); });
  return out;
}

Json RenderJob::report() const {
  Stats stats;
  integrator_->report(stats);
  return stats.to_json();
}

}  // namespace nearfar
