#include "nearfar/integrators/irradiance_cache/phases.h"

#include "nearfar/integrators/irradiance_cache/record_io.h"
#include "nearfar/scene/image_sampling.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

PrimingState::PrimingState(IrradianceCacheIntegrator& integrator, const Scene& scene, const ImageSampling& image)
    : integrator_(integrator), scene_(scene), image_(image) {
  integrator_.begin_priming(scene_);
  const uint8_t none = 0;
  pass_count_ = int(integrator_.prime_candidates(image_, 0, 0, &none).size());
}

const PrimingState::Band& PrimingState::band(int y0, int y1, const std::atomic<bool>* cancel) {
  if (y0 < 0 || y1 > image_.window_height() || y0 >= y1)
    throw Error(concat("priming rows ", y0, "..", y1, " must lie in 0..", image_.window_height()));
  auto it = bands_.find({y0, y1});
  if (it != bands_.end()) return it->second;
  Band b;
  const size_t n = size_t(y1 - y0) * image_.window_width();
  b.points.resize(n);
  b.valid.assign(n, 0);
  integrator_.find_prime_points(scene_, image_, y0, y1, b.points.data(), b.valid.data(), cancel, &b.rays);
  if (cancel && cancel->load()) throw Error("priming cancelled");  // an incomplete band is never kept
  b.candidates = integrator_.prime_candidates(image_, y0, y1, b.valid.data());
  return bands_.emplace(std::make_pair(y0, y1), std::move(b)).first->second;
}

PrimingState::BandRecords PrimingState::pass_records(int pass, int y0, int y1, const std::atomic<bool>* cancel) {
  if (pass < 0 || pass >= pass_count_) throw Error(concat("priming pass ", pass, " outside 0..", pass_count_ - 1));
  if (pass != passes_added_)
    throw Error(concat("priming pass ", pass, " needs the cache after ", pass, " passes; it holds ", passes_added_));
  const Band& b = band(y0, y1, cancel);
  BandRecords out;
  const std::vector<uint32_t>& candidates = b.candidates[size_t(pass)];
  out.candidates = candidates.size();
  out.point_closest = b.rays.closest;
  out.point_shadow = b.rays.shadow;
  const std::vector<uint32_t> fresh = integrator_.uncovered(b.points.data(), candidates);
  RayCounters rays;
  const std::vector<IrradianceRecord> made =
      integrator_.make_records(scene_, b.points.data(), fresh, image_.seed(), pass, cancel, &rays);
  if (cancel && cancel->load()) throw Error("priming cancelled");
  out.records = encode_irradiance_records(made);
  out.closest = rays.closest;
  out.shadow = rays.shadow;
  return out;
}

void PrimingState::add_pass(const std::vector<std::string_view>& band_records) {
  if (passes_added_ >= pass_count_) throw Error(concat("all ", pass_count_, " priming passes are already added"));
  std::vector<IrradianceRecord> made;
  for (size_t i = 0; i < band_records.size(); ++i) {
    const std::vector<IrradianceRecord> part =
        decode_irradiance_records(band_records[i], concat("records of pass ", passes_added_, ", band ", i));
    made.insert(made.end(), part.begin(), part.end());
  }
  integrator_.add_pass_records(made);
  ++passes_added_;
}

void PrimingState::restart() {
  integrator_.begin_priming(scene_);
  passes_added_ = 0;
}

void PrimingState::finish(size_t prime_points, uint64_t closest, uint64_t shadow) {
  integrator_.set_prime_counters(prime_points, closest, shadow);
}

}  // namespace nearfar
