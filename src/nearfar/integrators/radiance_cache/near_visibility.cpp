#include "nearfar/integrators/radiance_cache/near_visibility.h"

#include <algorithm>
#include <cmath>

namespace nearfar {
namespace {

// A piece that fills at least this share of the cells whose centres it covers is opaque there:
// the share is below 1 only through the grid's discretisation of its outline, and treating it
// as partial coverage would let everything behind a large piece leak through by that share.
constexpr float kOpaqueShare = 0.75f;

// How far outside a piece's outline a cell centre may lie and still take the coverage its inner
// cells cannot hold, in cell widths (measured as the sine of the angle to the nearest edge's
// great circle, which is the disk-space distance near the pole).
constexpr float kRimCells = 0.5f;

// Pieces whose form factor is at most this many times the weight of the cell of their centroid
// are splatted as squares instead of rasterised by their outline.
constexpr float kSplatCells = 2.0f;

// The layer tolerance in a rasterised piece's inner cells, relative to its distance.
constexpr float kInnerTolerance = 0.05f;

// Sub-samples per cell side when measuring the cells' area inside the unit disk.
constexpr int kWeightSubsamples = 32;

}  // namespace

NearVisibilityBuffer::NearVisibilityBuffer(int resolution) : n_(std::max(2, resolution)) {
  const size_t cells = size_t(n_) * n_;
  weight_.assign(cells, 0.0f);
  direction_.assign(cells, Vec3f(0, 0, 1));
  coverage_.assign(cells, 0.0f);
  layer_depth_.assign(cells, -INFINITY);
  before_layer_.assign(cells, 0.0f);
  const float cell = 2.0f / float(n_);
  double total = 0;
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i) {
      // The share of the cell inside the disk, and the mean position of that share (the centre
      // for interior cells), whose direction stands for the cell in the coverage tests.
      int inside = 0;
      float su = 0, sv = 0;
      for (int b = 0; b < kWeightSubsamples; ++b)
        for (int a = 0; a < kWeightSubsamples; ++a) {
          const float u = -1.0f + cell * (float(i) + (float(a) + 0.5f) / kWeightSubsamples);
          const float v = -1.0f + cell * (float(j) + (float(b) + 0.5f) / kWeightSubsamples);
          if (u * u + v * v < 1.0f) {
            ++inside;
            su += u;
            sv += v;
          }
        }
      if (inside == 0) continue;
      const size_t c = size_t(j) * n_ + i;
      weight_[c] = float(inside) / float(kWeightSubsamples * kWeightSubsamples) * cell * cell;
      total += weight_[c];
      const float u = su / float(inside), v = sv / float(inside);
      direction_[c] = {u, v, std::sqrt(std::max(0.0f, 1.0f - u * u - v * v))};
    }
  // Normalise to the exact disk measure: the weights are shares of the form factor and sum to 1.
  for (float& w : weight_) w = float(double(w) / total);
}

void NearVisibilityBuffer::reset(Vec3f x, Vec3f n) {
  std::fill(coverage_.begin(), coverage_.end(), 0.0f);
  std::fill(layer_depth_.begin(), layer_depth_.end(), -INFINITY);
  std::fill(before_layer_.begin(), before_layer_.end(), 0.0f);
  covered_ = 0;
  x_ = x;
  frame_ = Frame(n);
}

int NearVisibilityBuffer::cell_of(float u) const {
  return std::clamp(int(std::floor((u + 1.0f) * 0.5f * float(n_))), 0, n_ - 1);
}

void NearVisibilityBuffer::deposit(size_t c, float share, bool inner, Deposit* d) {
  // The piece's depth in this cell: along the cell's direction to the piece's plane, kept within
  // the piece's own range of distances (a splat's cells need not look at the piece itself).
  float depth = 0.5f * (d->distance + d->far_distance);
  const float denom = dot(d->plane_normal, frame_.to_world(direction_[c]));
  if (denom > 0) {
    const float t = d->plane_offset / denom;
    if (std::isfinite(t)) depth = std::clamp(t, d->distance, d->far_distance);
  }
  // A piece farther than the cell's current layer by more than the tolerance starts a new layer:
  // everything the cell holds so far lies in front of it.
  // Cells inside a rasterised outline hold that piece alone and have its exact depth: only the
  // rims and splats of same-surface neighbours overlap them, at nearly the same depth, so a
  // tight tolerance there keeps close layers apart (a panel under a ceiling).
  const float tolerance = inner ? std::min(d->tolerance, kInnerTolerance * d->distance) : d->tolerance;
  if (depth > layer_depth_[c] + tolerance) {
    layer_depth_[c] = depth;
    before_layer_[c] = coverage_[c];
  }
  const float open = 1.0f - before_layer_[c];
  const float added = std::min(share * open, 1.0f - coverage_[c]);
  d->capacity += weight_[c] * share;
  d->won += weight_[c] * share * open;
  if (added > 0) {
    coverage_[c] += added;
    covered_ += weight_[c] * added;
  }
}

float NearVisibilityBuffer::add(const Vec3f* vertices, int count, float form_factor, float distance,
                                float layer_tolerance) {
  if (count < 3 || !(form_factor > 0)) return 0.0f;
  Deposit state{distance, layer_tolerance};
  {
    // The piece's plane, oriented away from x: depth t along a unit direction w is
    // offset / dot(normal, w).
    Vec3f normal = cross(vertices[1] - vertices[0], vertices[2] - vertices[0]);
    float offset = dot(normal, vertices[0] - x_);
    if (offset < 0) {
      normal = -normal;
      offset = -offset;
    }
    state.plane_normal = normal;
    state.plane_offset = offset;
    for (int k = 0; k < count; ++k) state.far_distance = std::max(state.far_distance, length(vertices[k] - x_));
    state.far_distance = std::max(state.far_distance, distance);
  }
  Vec3f u[4];
  Vec3f centroid(0.0f);
  for (int k = 0; k < count; ++k) {
    const Vec3f d = vertices[k] - x_;
    const float len = length(d);
    if (!(len > 0)) return 0.0f;
    u[k] = frame_.to_local(d / len);
    centroid += u[k];
  }
  centroid = normalize(centroid);
  // Pieces up to a few cells in size are splatted as squares: their outline matters less than
  // that neighbouring small pieces tile the cells as they tile the surface.
  const float home = weight_[size_t(cell_of(centroid.y)) * n_ + size_t(cell_of(centroid.x))];
  if (form_factor <= kSplatCells * home || home == 0) return splat(centroid, form_factor, &state);

  // Great-circle edge normals (unit), oriented so that directions inside the polygon have
  // dot >= 0. Degenerate edges (coincident directions) bound nothing and are left out.
  Vec3f edge[4];
  int edges = 0;
  float orientation = 0;
  for (int k = 0; k < count; ++k) {
    const Vec3f e = cross(u[k], u[(k + 1) % count]);
    const float len = length(e);
    if (len < 1e-7f) continue;
    edge[edges++] = e / len;
    orientation += dot(e, centroid);
  }
  if (orientation < 0)
    for (int k = 0; k < edges; ++k) edge[k] = -edge[k];

  // The disk-space bounding box of the outline: points along each arc, enough that the chords
  // between them bulge far less than a cell (an arc of angle a gets about a n / 2 chords).
  float u0 = 1, u1 = -1, v0 = 1, v1 = -1;
  for (int k = 0; k < count; ++k) {
    const Vec3f a = u[k], b = u[(k + 1) % count];
    const float angle = std::acos(std::clamp(dot(a, b), -1.0f, 1.0f));
    const int steps = std::clamp(int(std::ceil(angle * float(n_) * 0.5f)), 1, 64);
    for (int s = 0; s < steps; ++s) {
      const float t = float(s) / float(steps);
      Vec3f p = a * (1 - t) + b * t;
      const float pl = length(p);
      if (pl > 0) p = p / pl;
      u0 = std::min(u0, p.x); u1 = std::max(u1, p.x);
      v0 = std::min(v0, p.y); v1 = std::max(v1, p.y);
    }
  }
  const float rim = kRimCells * 2.0f / float(n_);
  const int i0 = cell_of(u0 - rim), i1 = cell_of(u1 + rim), j0 = cell_of(v0 - rim), j1 = cell_of(v1 + rim);

  // Inner cells: centre direction inside the spherical polygon. Rim cells: outside, but within
  // about half a cell of its outline. The piece's measure F is spread over the inner cells, and
  // what they cannot hold (a thin or sliver piece covers more than its cell centres say) over the
  // rim, so that the coverage it adds is F whatever its shape.
  thread_local std::vector<uint32_t> inner, outer;
  inner.clear();
  outer.clear();
  float inner_weight = 0, rim_weight = 0;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const uint32_t c = uint32_t(j) * uint32_t(n_) + uint32_t(i);
      if (weight_[c] == 0) continue;
      const Vec3f d = direction_[c];
      float nearest = 1;
      for (int k = 0; k < edges; ++k) nearest = std::min(nearest, dot(edge[k], d));
      if (nearest >= 0) {
        inner.push_back(c);
        inner_weight += weight_[c];
      } else if (nearest > -rim) {
        outer.push_back(c);
        rim_weight += weight_[c];
      }
    }
  if (inner.empty() && outer.empty()) return splat(centroid, form_factor, &state);
  // The piece's density in its inner and rim cells. A piece that nearly fills its inner cells is
  // opaque there (the shortfall is the grid's discretisation of its outline; partial coverage
  // would let everything behind a large piece leak through by that share).
  float inner_share = inner_weight > 0 ? std::min(1.0f, form_factor / inner_weight) : 0.0f;
  if (inner_share >= kOpaqueShare) inner_share = 1.0f;
  const float rest = std::max(0.0f, form_factor - inner_share * inner_weight);
  const float rim_share = rim_weight > 0 ? std::min(1.0f, rest / rim_weight) : 0.0f;
  for (uint32_t c : inner) deposit(c, inner_share, true, &state);
  if (rim_share > 0)
    for (uint32_t c : outer) deposit(c, rim_share, false, &state);
  return state.visible();
}

float NearVisibilityBuffer::add_disk(Vec3f w, Vec3f normal, float form_factor, float distance, float far_distance,
                                     float layer_tolerance) {
  if (!(form_factor > 0)) return 0.0f;
  Deposit state{distance, layer_tolerance};
  state.far_distance = std::max(distance, far_distance);
  // Depths along each cell to the disk's plane through the point at `distance` towards w.
  state.plane_normal = dot(normal, w) < 0 ? -normal : normal;
  state.plane_offset = dot(state.plane_normal, w * (0.5f * (distance + far_distance)));
  return splat(frame_.to_local(w), form_factor, &state);
}

float NearVisibilityBuffer::splat(Vec3f centroid, float form_factor, Deposit* deposit_state) {
  // A disk-space square of the piece's projected area (F pi) centred on its centroid direction,
  // box-filtered into the cells it overlaps (Aqsis' square splat).
  const float half = 0.5f * std::sqrt(form_factor * kPi);
  const float cell = 2.0f / float(n_);
  const float u0 = centroid.x - half, u1 = centroid.x + half, v0 = centroid.y - half, v1 = centroid.y + half;
  for (int j = cell_of(v0); j <= cell_of(v1); ++j)
    for (int i = cell_of(u0); i <= cell_of(u1); ++i) {
      const size_t c = size_t(j) * n_ + size_t(i);
      if (weight_[c] == 0) continue;
      const float cu0 = -1.0f + cell * float(i), cv0 = -1.0f + cell * float(j);
      const float ou = std::min(u1, cu0 + cell) - std::max(u0, cu0);
      const float ov = std::min(v1, cv0 + cell) - std::max(v0, cv0);
      if (ou <= 0 || ov <= 0) continue;
      deposit(c, std::min(1.0f, ou * ov / (cell * cell)), false, deposit_state);
    }
  return deposit_state->visible();
}

}  // namespace nearfar
