#include "nearfar/integrators/radiance_cache/far_field_index.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "nearfar/integrators/radiance_cache/far_interpolation.h"
#include "nearfar/integrators/radiance_cache/far_range_weights.h"
#include "nearfar/math/rng.h"

namespace nearfar {

namespace {
constexpr size_t kMaxCellsPerRecord = 4096;

// x^p, by multiplication for a small whole p (the default 4: std::pow took ~5% of the image
// phase, once per covering record and look-up).
float power(float x, float p) {
  if (p == std::floor(p) && p >= 0 && p <= 8) {
    float y = 1;
    for (int i = 0; i < int(p); ++i) y *= x;
    return y;
  }
  return std::pow(x, p);
}
// exp(-3 d^2 / s^2) within R, s = R cos^p (cos between the shading normal and the record's,
// at least 0.01): a record's reach narrows for a point tilted from it. p = normal_power.
float gaussian_weight(const FarFieldRecord& r, Vec3f x, Vec3f n, float normal_power) {
  const float d2 = length_squared(x - r.position);
  if (d2 >= r.radius * r.radius) return 0.0f;
  const float cos_n = std::max(dot(n, r.normal), 0.01f);
  const float s = r.radius * power(cos_n, normal_power);
  return std::exp(-3.0f * d2 / (s * s));
}
// x - P, shortened to kMaxExtrapolation cluster radii: the fitted gradient is only known where
// the record's rays started, and its noise grows with the distance it is carried.
Vec3f extrapolation_offset(const FarFieldRecord& r, Vec3f x) {
  const Vec3f offset = x - r.position;
  const float limit = ShGradientFit::kMaxExtrapolation * r.cluster_radius, d = length(offset);
  return d > limit ? offset * (limit / d) : offset;
}
}  // namespace

uint64_t FarFieldIndex::key(int64_t x, int64_t y, int64_t z) const {
  return hash_combine(x, y, z);
}

FarFieldIndex::FarFieldIndex(const std::vector<FarFieldRecord>& records, FarInterpolation interpolation,
                             float cell_prior, float normal_power, float range_sigma)
    : records_(records), interpolation_(interpolation), normal_power_(normal_power), range_sigma_(range_sigma) {
  if (records.empty()) return;
  if (!records[0].coverage.empty()) {
    // Each record's cells premultiplied by their weights (rays that saw the cell + the prior):
    // (k L, k) per cell, so that the look-up blends every cell in one contiguous pass.
    const size_t cells = records[0].directions.size();
    cell_blend_.resize(records.size() * cells * 4);
    for (size_t i = 0; i < records.size(); ++i)
      for (size_t c = 0; c < cells; ++c) {
        const float k = records[i].coverage[c] + cell_prior;
        float* out = &cell_blend_[(i * cells + c) * 4];
        out[0] = records[i].directions[c].x * k;
        out[1] = records[i].directions[c].y * k;
        out[2] = records[i].directions[c].z * k;
        out[3] = k;
      }
  }
  std::vector<float> radii;
  for (const auto& r : records) radii.push_back(r.radius);
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  cell_ = std::max(1e-6f, radii[radii.size() / 2]);
  for (uint32_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const Vec3f lo = (r.position - Vec3f(r.radius)) / cell_, hi = (r.position + Vec3f(r.radius)) / cell_;
    const int64_t x0 = int64_t(std::floor(lo.x)), y0 = int64_t(std::floor(lo.y)), z0 = int64_t(std::floor(lo.z));
    const int64_t x1 = int64_t(std::floor(hi.x)), y1 = int64_t(std::floor(hi.y)), z1 = int64_t(std::floor(hi.z));
    const double cells = double(x1 - x0 + 1) * double(y1 - y0 + 1) * double(z1 - z0 + 1);
    if (cells > double(kMaxCellsPerRecord)) {
      large_.push_back(i);
      continue;
    }
    for (int64_t x = x0; x <= x1; ++x)
      for (int64_t y = y0; y <= y1; ++y)
        for (int64_t z = z0; z <= z1; ++z) grid_[key(x, y, z)].push_back(i);
  }
}

template <typename Visit>
void FarFieldIndex::for_each_covering(Vec3f x, Vec3f n, Visit&& visit) const {
  auto consider = [&](uint32_t i) {
    if (const float w = gaussian_weight(records_[i], x, n, normal_power_); w > 0) visit(records_[i], w);
  };
  const Vec3f c = x / cell_;
  auto it = grid_.find(key(int64_t(std::floor(c.x)), int64_t(std::floor(c.y)), int64_t(std::floor(c.z))));
  if (it != grid_.end())
    for (uint32_t i : it->second) consider(i);
  for (uint32_t i : large_) consider(i);
}

size_t FarFieldIndex::nearest(Vec3f x) const {
  size_t best = 0;
  float best_d = INFINITY;
  // Rare (points that no influence sphere covers): a linear scan keeps the index simple.
  for (size_t i = 0; i < records_.size(); ++i) {
    const float d = length_squared(records_[i].position - x) / (records_[i].radius * records_[i].radius);
    if (d < best_d) { best_d = d; best = i; }
  }
  return best;
}

ShRgb FarFieldIndex::radiance(Vec3f x, Vec3f n, bool* fallback, std::vector<Rgb>* directions) const {
  *fallback = false;
  ShRgb out;
  if (directions) directions->clear();
  if (records_.empty()) return out;
  const bool with_map = directions && !records_[0].directions.empty();
  if (with_map) directions->assign(records_[0].directions.size(), Rgb(0.0f));
  // The covering records and their Gaussian weights, found once: the linear fit reads them
  // twice (its moments, then the corrected weights). Per-thread scratch, cleared per call.
  thread_local CoveringRecords covering;
  covering.clear();
  for_each_covering(x, n, [&](const FarFieldRecord& r, float w) { covering.emplace_back(&r, w); });
  apply_range_weights(&covering, n, range_sigma_);
  if (interpolation_ == FarInterpolation::kLinear) {
    TangentLinearWeights slope(x, n);
    for (const auto& [r, w] : covering) slope.add(r->position, r->cluster_radius, w);
    slope.solve();
    for (auto& [r, w] : covering) w = slope.weight(r->position, w);
  }
  // by_cell: each cell blended with its own weights (cell_blend_), into per-thread scratch.
  const bool by_cell = with_map && !cell_blend_.empty();
  thread_local std::vector<float> blend;
  if (by_cell) blend.assign(4 * directions->size(), 0.0f);
  float wsum = 0;
  for (const auto& [r, w] : covering) {
    const ShRgb at_x = extrapolate(r->radiance, r->gradient, extrapolation_offset(*r, x));
    for (int k = 0; k < kShCoefficients; ++k) out.c[k] += at_x.c[k] * w;
    if (by_cell) {
      const float* in = &cell_blend_[size_t(r - records_.data()) * blend.size()];
      for (size_t k = 0; k < blend.size(); ++k) blend[k] += in[k] * w;
    } else if (with_map) {
      // Every cell, contiguous (it vectorises; cheaper than the list of the cells needed).
      float* sum = &(*directions)[0].x;
      const float* in = &r->directions[0].x;
      const size_t floats = 3 * r->directions.size();
      for (size_t k = 0; k < floats; ++k) sum[k] += in[k] * w;
    }
    wsum += w;
  }
  // The linear factors sum to the Gaussian weights' sum before clamping, so one stays positive;
  // only rounding could leave none.
  if (covering.empty() || !(wsum > 0)) {
    *fallback = true;
    const FarFieldRecord& r = records_[nearest(x)];
    if (with_map) *directions = r.directions;
    return r.radiance;
  }
  for (int k = 0; k < kShCoefficients; ++k) out.c[k] /= wsum;
  if (by_cell) {
    for (size_t c = 0; c < directions->size(); ++c)
      (*directions)[c] = Rgb(blend[4 * c], blend[4 * c + 1], blend[4 * c + 2]) / blend[4 * c + 3];
  } else if (with_map) {
    for (Rgb& v : *directions) v /= wsum;
  }
  return out;
}

}  // namespace nearfar
