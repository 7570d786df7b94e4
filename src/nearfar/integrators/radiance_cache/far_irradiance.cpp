#include "nearfar/integrators/radiance_cache/far_irradiance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nearfar/math/equal_area.h"

namespace nearfar {
namespace {

// Points per side of a region for its first moment (midpoint rule) and for its reach (a grid
// that includes the region's edges).
constexpr int kMomentSamples = 24;
constexpr int kReachSamples = 12;
// Added to the reach found on that grid, whose spacing (1/12 of the region) can miss the
// farthest point by far less than this (radians).
constexpr double kReachMargin = 0.01;

// The region [u0, u1) x [v0, v1) of the equal-area square (solid angle 4 pi of its area).
MapIrradiance::Region describe(double u0, double v0, double u1, double v1) {
  MapIrradiance::Region r;
  double m[3] = {0, 0, 0};
  for (int b = 0; b < kMomentSamples; ++b)
    for (int a = 0; a < kMomentSamples; ++a) {
      const Vec3f w = equal_area_square_to_sphere({float(u0 + (u1 - u0) * (a + 0.5) / kMomentSamples),
                                                   float(v0 + (v1 - v0) * (b + 0.5) / kMomentSamples)});
      m[0] += w.x;
      m[1] += w.y;
      m[2] += w.z;
    }
  const double scale = 4.0 * kPi * (u1 - u0) * (v1 - v0) / double(kMomentSamples * kMomentSamples);
  r.moment = Vec3f(float(m[0] * scale), float(m[1] * scale), float(m[2] * scale));
  const float len = length(r.moment);
  r.axis = len > 0 ? r.moment / len : Vec3f(0, 0, 1);
  double reach = 0;
  for (int b = 0; b <= kReachSamples; ++b)
    for (int a = 0; a <= kReachSamples; ++a) {
      const Vec3f w = equal_area_square_to_sphere(
          {float(u0 + (u1 - u0) * a / kReachSamples), float(v0 + (v1 - v0) * b / kReachSamples)});
      reach = std::max(reach, std::acos(std::clamp(double(dot(w, r.axis)), -1.0, 1.0)));
    }
  reach += kReachMargin;
  r.sin_reach = reach >= 0.5 * kPi ? 2.0f : float(std::sin(reach));
  return r;
}

}  // namespace

MapIrradiance::MapIrradiance(int resolution) : resolution_(resolution), subdivision_(subdivision(std::max(1, resolution))) {
  if (resolution < 1) throw std::invalid_argument("MapIrradiance: resolution must be >= 1");
  const double h = 1.0 / resolution, g = h / subdivision_;
  sub_solid_angle_ = float(4.0 * kPi * g * g);
  const size_t count = size_t(resolution) * resolution;
  const size_t per_cell = size_t(subdivision_) * subdivision_;
  sub_stride_ = (per_cell + kLanes - 1) / kLanes * kLanes;
  cells_.reserve(count);
  // Padding lanes hold the zero vector: max(0, n . 0) adds nothing.
  sub_x_.assign(count * sub_stride_, 0.0f);
  sub_y_.assign(count * sub_stride_, 0.0f);
  sub_z_.assign(count * sub_stride_, 0.0f);
  for (int j = 0; j < resolution; ++j)
    for (int i = 0; i < resolution; ++i) {
      const size_t base = cells_.size() * sub_stride_;
      cells_.push_back(describe(i * h, j * h, (i + 1) * h, (j + 1) * h));
      for (int b = 0; b < subdivision_; ++b)
        for (int a = 0; a < subdivision_; ++a) {
          const Vec3f w = equal_area_square_to_sphere({float(i * h + (a + 0.5) * g), float(j * h + (b + 0.5) * g)});
          const size_t k = base + size_t(b) * subdivision_ + size_t(a);
          sub_x_[k] = w.x;
          sub_y_[k] = w.y;
          sub_z_[k] = w.z;
        }
    }
}

float MapIrradiance::weight(uint32_t c, Vec3f n) const {
  const Region& cell = cells_[c];
  const float along = dot(n, cell.axis);
  if (along >= cell.sin_reach) return dot(n, cell.moment);  // wholly above n's horizon: exact
  if (along <= -cell.sin_reach) return 0.0f;                 // wholly below
  return crossed_weight<false>(c, n, n);
}

template <bool kMasked>
float MapIrradiance::crossed_weight(uint32_t c, Vec3f n, Vec3f ng) const {
  // The midpoint rule on the cell's sub-cells, kLanes partial sums (kMasked: the sub-cells
  // below ng's horizon left out; a template, so that the plain sum stays branch-free).
  const size_t base = size_t(c) * sub_stride_;
  const float* x = &sub_x_[base];
  const float* y = &sub_y_[base];
  const float* z = &sub_z_[base];
  float lanes[kLanes] = {};
  for (size_t s = 0; s < sub_stride_; s += kLanes)
    for (int k = 0; k < kLanes; ++k) {
      const size_t i = s + size_t(k);
      const float cosine = std::max(0.0f, n.x * x[i] + n.y * y[i] + n.z * z[i]);
      if constexpr (kMasked) {
        lanes[k] += ng.x * x[i] + ng.y * y[i] + ng.z * z[i] > 0.0f ? cosine : 0.0f;
      } else {
        lanes[k] += cosine;
      }
    }
  float sum = 0;
  for (float l : lanes) sum += l;
  return sum * sub_solid_angle_;
}

void MapIrradiance::weights(Vec3f n, Vec3f ng, std::vector<Weight>* out) const {
  out->clear();
  // The weights of all cells sum exactly to the clamped cosine's integral over ng's hemisphere,
  // pi (1 + n . ng) / 2 (pi when n = ng; the isotropic sky on a plane tilted by the angle
  // between them): the quadrature's error along the horizons is taken out by scaling the
  // crossed cells' weights to that sum (a constant map is then exact). Each cell is classified
  // once. A shading normal within ~0.1 degree of ng takes ng's horizon as its own.
  const bool masked = dot(n, ng) < 1.0f - 1e-6f;
  thread_local std::vector<uint32_t> crossed_entries;  // indices into *out
  crossed_entries.clear();
  float exact = 0, crossed = 0;
  for (uint32_t c = 0; c < uint32_t(cells_.size()); ++c) {
    const Region& cell = cells_[c];
    const float along = dot(n, cell.axis);
    if (along <= -cell.sin_reach) continue;  // wholly below n's horizon
    const float along_ng = masked ? dot(ng, cell.axis) : along;
    if (along_ng <= -cell.sin_reach) continue;  // wholly below the surface
    float w;
    if (along >= cell.sin_reach && along_ng >= cell.sin_reach) {
      w = dot(n, cell.moment);
      exact += w;
    } else {
      w = masked ? crossed_weight<true>(c, n, ng) : crossed_weight<false>(c, n, n);
      crossed += w;
      crossed_entries.push_back(uint32_t(out->size()));
    }
    out->push_back({c, w});
  }
  if (!(crossed > 0)) return;
  const float total = masked ? 0.5f * kPi * (1.0f + std::max(-1.0f, dot(n, ng))) : kPi;
  const float scale = std::max(0.0f, total - exact) / crossed;
  for (uint32_t i : crossed_entries) (*out)[i].weight *= scale;
}

Rgb MapIrradiance::irradiance(const Rgb* cells, Vec3f n, Vec3f ng, float* cell_weights) const {
  thread_local std::vector<Weight> w;
  weights(n, ng, &w);
  if (cell_weights) std::fill(cell_weights, cell_weights + size_t(resolution_) * size_t(resolution_), 0.0f);
  Rgb sum(0.0f);
  for (const Weight& x : w) {
    sum += cells[x.cell] * x.weight;
    if (cell_weights) cell_weights[x.cell] = x.weight;
  }
  return sum;
}

}  // namespace nearfar
