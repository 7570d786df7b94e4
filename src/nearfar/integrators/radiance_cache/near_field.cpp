#include "nearfar/integrators/radiance_cache/near_field.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "nearfar/gi/direct_light.h"
#include "nearfar/gi/secondary_radiance.h"
#include "nearfar/integrators/radiance_cache/near_cell_budget.h"
#include "nearfar/integrators/radiance_cache/near_hierarchy.h"
#include "nearfar/integrators/radiance_cache/near_piece_sum.h"
#include "nearfar/integrators/radiance_cache/near_visibility.h"
#include "nearfar/math/form_factor.h"
#include "nearfar/math/frame.h"
#include "nearfar/math/sampling.h"
#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

struct Piece {
  Vec3f p[3];
  Vec2f bary[3];  // (b1, b2) of each corner in the parent triangle
};

float corner_reach(const Piece& piece) {
  const Vec3f c = (piece.p[0] + piece.p[1] + piece.p[2]) / 3.0f;
  return std::max({length(piece.p[0] - c), length(piece.p[1] - c), length(piece.p[2] - c)});
}

// Splits the longest edge until every corner is within max_reach of the centroid, handing each
// final piece to `emit` in a fixed (depth-first) order.
template <class Emit>
void split_piece(const Piece& piece, float max_reach, int depth, Emit&& emit) {
  if (depth >= 24 || corner_reach(piece) <= max_reach) {
    emit(piece);
    return;
  }
  int e = 0;
  float longest = -1;
  for (int i = 0; i < 3; ++i) {
    const float l = length_squared(piece.p[(i + 1) % 3] - piece.p[i]);
    if (l > longest) { longest = l; e = i; }
  }
  const int i0 = e, i1 = (e + 1) % 3;
  const Vec3f m = (piece.p[i0] + piece.p[i1]) * 0.5f;
  const Vec2f mb = (piece.bary[i0] + piece.bary[i1]) * 0.5f;
  // Both halves keep the parent's winding.
  Piece a = piece, b = piece;
  a.p[i1] = m; a.bary[i1] = mb;
  b.p[i0] = m; b.bary[i0] = mb;
  split_piece(a, max_reach, depth + 1, emit);
  split_piece(b, max_reach, depth + 1, emit);
}

// A near piece that passed the culls, clipped to the tangent plane, with its form factor and the
// distance from the receiver to its nearest point (the compositing order).
// With the hierarchy, a candidate may be a node drawn as a disk (node >= 0): its direction and
// depth range stand in for the polygon.
struct Candidate {
  float distance;
  uint32_t piece;  // the piece, or piece_count() + node for a node (the sort key)
  float form_factor;
  ClippedPolygon polygon;
  float reach = 0;  // raster only: the piece's corner reach, or the node's radius
  int32_t node = -1;
  Vec3f direction{0.0f};
  float far_distance = 0;
};

// Per-thread buffers of the near-field evaluation, reused from query to query.
struct Scratch {
  std::vector<uint32_t> ids, nodes;
  std::vector<Candidate> candidates;
  std::unique_ptr<NearVisibilityBuffer> buffer;
  PieceParts parts;
  NearCellBudget budget;
};

Scratch& thread_scratch() {
  thread_local Scratch scratch;
  return scratch;
}

// How much farther than a cell's current layer a piece may lie there and still belong to it.
// Depths are per cell (along the cell's direction to the piece's plane), so neighbours on one
// surface meet at about the same depth; what separates them is the depth the surface spans
// across a cell (2 / resolution radians at distance d; large at grazing angles) and, for pieces
// smaller than a cell, their own size. Two cell spans were chosen by the near term's error
// against the ray-traced reference (docs/integrators.md): one over-occluded the displaced floor
// (grazing bumps), four under-occluded the dragon.
float layer_tolerance(float reach, float distance, int resolution) {
  const float cell = distance * (2.0f / float(resolution));
  return 2 * cell + 2 * std::min(reach, cell);
}

// A seed for the reference rays of one query: a function of the query alone, so that the
// image does not depend on which thread asks.
uint64_t query_key(Vec3f x, Vec3f n) {
  uint32_t bits[6];
  const float values[6] = {x.x, x.y, x.z, n.x, n.y, n.z};
  std::memcpy(bits, values, sizeof(bits));
  uint64_t h = 0x9e3779b97f4a7c15ull;
  for (uint32_t b : bits) h = (h ^ b) * 0x100000001b3ull;
  return h;
}

Vec3f polygon_centroid(const ClippedPolygon& poly) {
  Vec3f c(0.0f);
  for (int i = 0; i < poly.count; ++i) c += poly.v[i];
  return c / float(poly.count);
}

}  // namespace

int piece_sample_count(float area, float full_area, int samples_per_piece) {
  if (!(area < full_area)) return samples_per_piece;  // also a NaN area, or a full_area of 0
  return std::clamp(int(std::ceil(float(samples_per_piece) * area / full_area)), 1, samples_per_piece);
}

NearField::NearField(const Scene& scene, float alpha, const SecondaryRadiance* source, PieceRadiance mode,
                     int samples_per_piece, uint64_t seed, NearFieldSettings settings)
    : scene_(scene), alpha_(alpha), source_(source), mode_(mode), samples_(samples_per_piece), seed_(seed),
      settings_(settings) {
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  const float full_length = kFullSampleLengthFraction * length(scene.bounds().diagonal());
  full_sample_area_ = full_length * full_length;
  const float piece_size = settings_.piece_size_fraction > 0
                               ? std::min(alpha, settings_.piece_size_fraction * length(scene.bounds().diagonal()))
                               : alpha;
  // Pieces per block of triangles in parallel, laid out in triangle order: the piece list (and
  // every piece id) is what a serial loop over the triangles makes. One pass counts each
  // block's pieces, a second cuts them again straight into place (no per-block copies: on the
  // 10M-triangle floor those were 600 MB written and read once).
  const size_t triangles = scene.triangle_count();
  constexpr size_t kBlock = 4096;
  const size_t blocks = (triangles + kBlock - 1) / kBlock;
  auto triangle_piece = [&](size_t t) {
    Piece p;
    for (int k = 0; k < 3; ++k) p.p[k] = pos[idx[3 * t + k]];
    p.bary[0] = {0, 0};
    p.bary[1] = {1, 0};
    p.bary[2] = {0, 1};
    return p;
  };
  std::vector<size_t> first(blocks + 1, 0);
  tbb::parallel_for(size_t(0), blocks, [&](size_t blk) {
    size_t count = 0;
    for (size_t t = blk * kBlock; t < std::min(triangles, (blk + 1) * kBlock); ++t)
      split_piece(triangle_piece(t), 0.5f * piece_size, 0, [&](const Piece&) { ++count; });
    first[blk + 1] = count;
  });
  for (size_t blk = 0; blk < blocks; ++blk) first[blk + 1] += first[blk];
  const size_t n = first[blocks];
  parent_.resize(n);
  corners_.resize(3 * n);
  centroid_bary_.resize(n);
  normal_.resize(n);
  tbb::parallel_for(size_t(0), blocks, [&](size_t blk) {
    size_t i = first[blk];
    for (size_t t = blk * kBlock; t < std::min(triangles, (blk + 1) * kBlock); ++t)
      split_piece(triangle_piece(t), 0.5f * piece_size, 0, [&](const Piece& p) {
        parent_[i] = uint32_t(t);
        for (int k = 0; k < 3; ++k) corners_[3 * i + size_t(k)] = p.p[k];
        centroid_bary_[i] = (p.bary[0] + p.bary[1] + p.bary[2]) * (1.0f / 3.0f);
        normal_[i] = normalize(cross(p.p[1] - p.p[0], p.p[2] - p.p[0]));
        ++i;
      });
  });
  hierarchy_ = std::make_unique<NearHierarchy>(corners_.data(), normal_);
  if (settings_.max_solid_angle > 0) {
    node_state_ = std::make_unique<std::atomic<uint8_t>[]>(hierarchy_->node_count());
    for (size_t i = 0; i < hierarchy_->node_count(); ++i) node_state_[i].store(0, std::memory_order_relaxed);
    node_radiance_.assign(hierarchy_->node_count(), Rgb(0.0f));
    node_uniform_.assign(hierarchy_->node_count(), 0);
  }
  if (settings_.mode == NearVisibility::kAssumed && settings_.max_solid_angle == 0 &&
      settings_.cluster_distance > 0) {
    cluster_state_ = std::make_unique<std::atomic<uint8_t>[]>(hierarchy_->node_count());
    for (size_t i = 0; i < hierarchy_->node_count(); ++i) cluster_state_[i].store(0, std::memory_order_relaxed);
    cluster_sum_.resize(hierarchy_->node_count());
  }
  if (settings_.mode == NearVisibility::kRays) ray_query();
  leaf_state_ = std::make_unique<std::atomic<uint8_t>[]>(hierarchy_->node_count());
  for (size_t i = 0; i < hierarchy_->node_count(); ++i) leaf_state_[i].store(0, std::memory_order_relaxed);
  leaf_radiance_.assign(hierarchy_->node_count(), Rgb(0.0f));
  state_ = std::make_unique<std::atomic<uint8_t>[]>(n);
  for (size_t i = 0; i < n; ++i) state_[i].store(0, std::memory_order_relaxed);
  radiance_.assign(n, Rgb(0.0f));
}

NearField::~NearField() = default;

size_t NearField::hierarchy_bytes() const {
  size_t bytes = hierarchy_->node_count() * (1 + sizeof(Rgb));  // the small leaves' shared radiance
  if (node_state_) bytes += hierarchy_->node_count() * (2 + sizeof(Rgb));
  else if (clusters()) bytes += hierarchy_->node_count() * (1 + sizeof(ClusterSum));
  return bytes;
}

size_t NearField::query_bytes() const {
  return hierarchy_->memory_bytes() + (query_ ? query_->memory_bytes() : 0);
}

const EmbreePointQuery& NearField::ray_query() const {
  std::call_once(query_once_, [&] {
    std::vector<uint32_t> indices(corners_.size());  // trivial: the corners are three per piece
    for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint32_t(i);
    query_ = std::make_unique<EmbreePointQuery>(corners_, indices);
  });
  return *query_;
}

Rgb NearField::piece_sample(uint32_t piece, int s, RayCounters& rays) const {
  const Vec2f b = centroid_bary_[piece];
  SurfaceHit hit = scene_.surface_point(parent_[piece], b.x, b.y);
  const Vec3f* v = &corners_[3 * piece];
  hit.p = (v[0] + v[1] + v[2]) / 3.0f;
  const Vec3f wo = hit.ng;  // the front side, which the receiver sees (cull 1)
  Sampler sampler(seed_, piece, 0x9ea4u, uint32_t(s));
  if (mode_ == PieceRadiance::kGiSolution) return source_->outgoing(hit, wo, scene_, sampler, rays, /*include_emission=*/false);
  const Rgb albedo = scene_.material(hit.material).albedo_at(hit.uv);
  return sample_direct_light(scene_, hit, hit.ns, hit.ng, albedo, sampler, rays, /*use_mis=*/false);
}

Rgb NearField::compute_piece_radiance(uint32_t piece, RayCounters& rays) const {
  const int samples = piece_sample_count(piece_area(piece), full_sample_area_, samples_);
  Rgb sum(0.0f);
  for (int s = 0; s < samples; ++s) sum += piece_sample(piece, s, rays);
  return sum / float(samples);
}

Rgb NearField::leaf_radiance(uint32_t leaf, RayCounters& rays) const {
  if (leaf_state_[leaf].load(std::memory_order_acquire) == 2) return leaf_radiance_[leaf];
  uint32_t begin, end;
  hierarchy_->piece_range(leaf, &begin, &end);
  const float area = hierarchy_->node(leaf).area;
  const int samples = piece_sample_count(area, full_sample_area_, samples_);
  Rgb sum(0.0f);
  // Sample s at the piece that holds the point (s + 1/2) / samples of the leaf's area, its
  // pieces in the leaf's (id) order: a function of the leaf alone.
  uint32_t k = begin;
  float below = 0;  // the area of the pieces before k
  for (int s = 0; s < samples; ++s) {
    const float target = area * (float(s) + 0.5f) / float(samples);
    for (;;) {
      const float a = piece_area(hierarchy_->order()[k]);
      if (k + 1 >= end || below + a > target) break;
      below += a;
      ++k;
    }
    sum += piece_sample(hierarchy_->order()[k], s, rays);
  }
  const Rgb value = sum / float(samples);
  uint8_t expected = 0;
  if (leaf_state_[leaf].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
    leaf_radiance_[leaf] = value;
    leaf_state_[leaf].store(2, std::memory_order_release);
    computed_ += end - begin;
  }
  return value;  // as piece_radiance: a racing thread computed the same value
}

Rgb NearField::piece_radiance(uint32_t piece, RayCounters& rays) const {
  // A piece of a shared leaf never becomes ready on its own, so the common case (a piece
  // already computed) is one load.
  if (state_[piece].load(std::memory_order_acquire) == 2) return radiance_[piece];
  const uint32_t leaf = hierarchy_->leaf_of(piece);
  if (hierarchy_->node(leaf).area < full_sample_area_) return leaf_radiance(leaf, rays);
  const Rgb value = compute_piece_radiance(piece, rays);
  uint8_t expected = 0;
  if (state_[piece].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
    radiance_[piece] = value;
    state_[piece].store(2, std::memory_order_release);
    ++computed_;
  }
  // Another thread may be writing the same value; ours is identical (same seed).
  return value;
}

NearFieldContribution NearField::evaluate(Vec3f x, Vec3f n, const FarRadiance* far, RayCounters& rays) const {
  if (settings_.mode == NearVisibility::kRays)
    return evaluate_with_rays(x, n, far, settings_.reference_rays, query_key(x, n), rays);
  NearFieldContribution out;
  Scratch& scratch = thread_scratch();
  const float plane_eps = 1e-4f * alpha_;
  using Choice = NearHierarchy::Choice;
  out.triangles = int(hierarchy_->cut(
      x, n, alpha_, [&](uint32_t piece) { return passes_culls(piece, x, n, plane_eps); },
      [&](const NearHierarchy::View& v) {
        if (clusters())
          return cluster_candidate(v) && ((v.height > v.node.radius && cone_allows_cluster(v, n, plane_eps)) ||
                                          grazing_cluster(v, n))
                     ? Choice::kTake
                     : Choice::kOpen;
        if (!(settings_.max_solid_angle > 0)) return Choice::kOpen;
        const Choice choice = NearHierarchy::disk_choice(v, settings_.max_solid_angle);
        return choice == Choice::kTake && !node_is_uniform(v.index, rays) ? Choice::kOpen : choice;
      },
      &scratch.ids, &scratch.nodes));
  const bool raster = settings_.mode == NearVisibility::kRaster;
  scratch.candidates.clear();
  if (!raster && (clusters() || scratch.nodes.empty())) {
    // Assumed visibility and no disks (the common case): each piece adds its whole form factor,
    // in the order the candidates below would (the same sums), without storing them; then each
    // node taken as one point. With the far field's cell budget, every piece's far field and
    // light go through it (near_cell_budget.h).
    NearCellBudget* budget = far && far->budget && far->map ? &scratch.budget : nullptr;
    if (budget) budget->reset(far->budget, far->resolution);
    for (uint32_t t : scratch.ids) {
      const Vec3f* v = &corners_[3 * t];
      float f;
      Vec3f w;  // towards the (clipped) piece's centroid
      ClippedPolygon polygon;
      const bool small = small_piece_form_factor(t, x, n, &f, &w);
      if (!small) {
        polygon = clip_to_tangent_plane(v[0], v[1], v[2], x, n);
        f = polygon_form_factor(x, n, polygon.v.data(), polygon.count);
        if (!(f > 0)) continue;  // clipped away
        w = normalize(polygon_centroid(polygon) - x);
      }
      if (!(f > 0)) continue;  // edge-on
      ++out.contributing;
      out.unoccluded_f += f;
      out.sum_f += f;
      add_piece(far, x, n, small ? nullptr : &polygon, f, w, piece_radiance(t, rays) * (kPi * f),
                settings_.split_form_factor, &scratch.parts, budget, &out.irradiance, &out.hidden);
    }
    for (uint32_t i : scratch.nodes) {
      const NearHierarchy::Node& node = hierarchy_->node(i);
      const Vec3f to_c = node.centroid - x;
      const float d2 = length_squared(to_c);
      const Vec3f w = to_c / std::sqrt(d2);
      const float cos_r = dot(n, w);
      // A grazing group (grazing_cluster) may have pieces below the tangent plane or facing away:
      // its sums are then clamped as a whole, not piece by piece.
      const float share = alpha_share(i, x, w);
      const float f = share * dot(node.normal_sum, -w) * cos_r / (kPi * d2);
      if (!(f > 0) || !(cos_r > 0)) continue;
      const ClusterSum sum = cluster_sum(i, rays);
      ++out.contributing;
      ++out.nodes;
      out.unoccluded_f += f;
      out.sum_f += f;
      const Rgb light = max(Rgb(0.0f), Rgb(dot(sum.r, -w), dot(sum.g, -w), dot(sum.b, -w))) * (share * cos_r / d2);
      add_piece(far, x, n, nullptr, f, w, light, settings_.split_form_factor, &scratch.parts, budget, &out.irradiance,
                &out.hidden);
    }
    if (budget) {
      const NearCellBudget::Sums sums = budget->finish(*far);
      out.hidden = sums.hidden;
      out.irradiance = sums.light;
      out.sum_f = sums.sum_f;
    }
    return out;
  }
  for (uint32_t t : scratch.ids) {
    const Vec3f a = corners_[3 * t], b = corners_[3 * t + 1], c = corners_[3 * t + 2];
    Candidate candidate;
    candidate.polygon = clip_to_tangent_plane(a, b, c, x, n);
    candidate.form_factor = polygon_form_factor(x, n, candidate.polygon.v.data(), candidate.polygon.count);
    if (!(candidate.form_factor > 0)) continue;
    candidate.piece = t;
    if (raster) {
      candidate.distance = length(closest_point_on_triangle(x, a, b, c) - x);
      const Vec3f centre = (a + b + c) / 3.0f;
      candidate.reach = std::max({length(a - centre), length(b - centre), length(c - centre)});
    } else {
      candidate.distance = 0;
    }
    scratch.candidates.push_back(candidate);
  }
  for (uint32_t i : scratch.nodes) {
    // A node as a disk (Bunnell's singularity-free form): F = cos_r A_proj / (pi d^2 + A_proj),
    // A_proj = sum_i A_i n_i . (-w), the pieces' area projected towards the receiver.
    const NearHierarchy::Node& node = hierarchy_->node(i);
    const Vec3f to_centre = node.centroid - x;
    const float d = length(to_centre);
    const Vec3f w = to_centre / d;
    const float projected = dot(node.normal_sum, -w);
    const float cos_r = dot(n, w);
    Candidate candidate;
    candidate.form_factor = cos_r * projected / (kPi * d * d + projected);
    if (!(candidate.form_factor > 0)) continue;
    candidate.node = int32_t(i);
    candidate.piece = uint32_t(piece_count() + i);
    candidate.direction = w;
    const float to_bound = length(node.centre - x);
    candidate.distance = std::max(0.0f, to_bound - node.radius);
    candidate.far_distance = to_bound + node.radius;
    candidate.reach = node.radius;
    scratch.candidates.push_back(candidate);
  }
  out.contributing = int(scratch.candidates.size());
  if (raster) {
    // Nearest first; ties by piece id, so that the order (and the image) is deterministic.
    std::sort(scratch.candidates.begin(), scratch.candidates.end(), [](const Candidate& p, const Candidate& q) {
      return p.distance != q.distance ? p.distance < q.distance : p.piece < q.piece;
    });
    if (!scratch.buffer || scratch.buffer->resolution() != settings_.resolution)
      scratch.buffer = std::make_unique<NearVisibilityBuffer>(settings_.resolution);
    scratch.buffer->reset(x, n);
  }
  for (const Candidate& candidate : scratch.candidates) {
    out.unoccluded_f += candidate.form_factor;
    float f = candidate.form_factor;
    const bool node = candidate.node >= 0;
    if (raster) {
      const float tolerance = layer_tolerance(candidate.reach, candidate.distance, settings_.resolution);
      if (node)
        f *= scratch.buffer->add_disk(candidate.direction, hierarchy_->node(uint32_t(candidate.node)).normal, f,
                                      candidate.distance, candidate.far_distance, tolerance);
      else
        f *= scratch.buffer->add(candidate.polygon.v.data(), candidate.polygon.count, f, candidate.distance,
                                 tolerance);
    }
    if (!(f > 0)) continue;
    out.sum_f += f;
    if (node) {
      ++out.nodes;
      out.irradiance += node_radiance(uint32_t(candidate.node), rays) * (kPi * f);
    } else {
      out.irradiance += piece_radiance(candidate.piece, rays) * (kPi * f);
    }
    if (far) {
      const Vec3f w = node ? candidate.direction : normalize(polygon_centroid(candidate.polygon) - x);
      out.hidden += max(Rgb(0.0f), far->towards(w)) * (kPi * f);
    }
  }
  return out;
}

bool NearField::small_piece_form_factor(uint32_t piece, Vec3f x, Vec3f n, float* f, Vec3f* w) const {
  const Vec3f* v = &corners_[3 * piece];
  // Wholly above the tangent plane (nothing to clip)...
  if (!(dot(v[0] - x, n) > 0 && dot(v[1] - x, n) > 0 && dot(v[2] - x, n) > 0)) return false;
  const Vec3f c = (v[0] + v[1] + v[2]) * (1.0f / 3.0f);
  const Vec3f to_c = c - x;
  const float d2 = length_squared(to_c);
  const float reach2 = std::max({length_squared(v[0] - c), length_squared(v[1] - c), length_squared(v[2] - c)});
  // ... and small for its distance. Cull 1 keeps x in front of the piece's winding normal, as
  // the rule needs.
  if (!(d2 >= kThreePointDistance * kThreePointDistance * reach2)) return false;
  *w = to_c / std::sqrt(d2);
  *f = d2 >= kCentroidRuleDistance * kCentroidRuleDistance * reach2
           ? triangle_form_factor_centroid(x, n, v[0], v[1], v[2])
           : triangle_form_factor_three_point(x, n, v[0], v[1], v[2]);
  return true;
}

bool NearField::cone_allows_cluster(const NearHierarchy::View& v, Vec3f n, float plane_eps) const {
  const NearHierarchy::Node& node = v.node;
  if (!(node.cone_cos > 0)) return false;
  // Every piece faces x by a margin: its normal is within angle(N, x - centre) + cone + asin(r/d)
  // of the direction to x from any point of the node, so x lies in front of its plane by at
  // least (d - r) cos of that (cull 1 passes whole).
  const float cos_w = -dot(node.normal, v.to_centre) / v.distance;
  const float sin_w = std::sqrt(std::max(0.0f, 1.0f - cos_w * cos_w));
  const float cos_wc = cos_w * node.cone_cos - sin_w * node.cone_sin;  // angle(N, x - centre) + cone
  if (!(cos_wc > 0)) return false;
  const float sin_wc = sin_w * node.cone_cos + cos_w * node.cone_sin;
  const float sin_d = node.radius / v.distance, cos_d = std::sqrt(1.0f - sin_d * sin_d);
  if (!((cos_wc * cos_d - sin_wc * sin_d) * (v.distance - node.radius) > plane_eps)) return false;
  // No piece is the receiver's own surface (cull 2): every normal is at least angle(N, n) - cone
  // from n.
  const float cos_n = dot(node.normal, n);
  const float sin_n = std::sqrt(std::max(0.0f, 1.0f - cos_n * cos_n));
  if (!(cos_n < node.cone_cos) || !(cos_n * node.cone_cos + sin_n * node.cone_sin < kCoplanarCos))
    return false;
  return true;  // with cluster_candidate's height test: cull 3 passes, nothing to clip
}

bool NearField::grazing_cluster(const NearHierarchy::View& v, Vec3f n) const {
  const NearHierarchy::Node& node = v.node;
  // The bounds below need x well outside the node's sphere (the default near_cluster_distance
  // keeps d >= 4 r; a smaller setting could reach a node around x).
  if (!(v.distance > 2 * node.radius)) return false;
  // The largest receiver cosine over the node: its box's top above the tangent plane over the
  // nearest distance.
  const Vec3f& e = node.half_extent;
  const float reach_along_n = std::abs(n.x) * e.x + std::abs(n.y) * e.y + std::abs(n.z) * e.z;
  const float cos_r = std::clamp((v.height + reach_along_n) / (v.distance - node.radius), 0.0f, 1.0f);
  // The largest cosine of a piece towards x: its normal is at least angle(N, x - centre) - cone
  // - asin(r / d) from the direction to x; 1 without a cone or where that is not positive.
  float cos_t = 1;
  if (node.cone_cos > -1) {
    const float cos_w = -dot(node.normal, v.to_centre) / v.distance;
    const float angle = std::acos(std::clamp(cos_w, -1.0f, 1.0f)) - std::acos(std::clamp(node.cone_cos, -1.0f, 1.0f)) -
                        std::asin(std::min(1.0f, node.radius / v.distance));
    if (angle > 0) cos_t = std::cos(angle);
  }
  return cos_r * cos_t <= kGrazingClusterBound;
}

float NearField::alpha_share(uint32_t i, Vec3f x, Vec3f w) const {
  const NearHierarchy::Node& node = hierarchy_->node(i);
  if (length(node.centre - x) + node.radius <= alpha_) return 1;  // wholly within alpha
  const Vec3f& e = node.half_extent;
  const float extent = std::abs(w.x) * e.x + std::abs(w.y) * e.y + std::abs(w.z) * e.z;
  uint32_t begin, end;
  hierarchy_->piece_range(i, &begin, &end);
  const float along = dot(node.centre - x, w) - kStraddleShift * std::sqrt(2 * node.area / float(end - begin));
  if (!(extent > 0)) return along <= alpha_ ? 1.0f : 0.0f;
  return std::clamp((alpha_ - (along - extent)) / (2 * extent), 0.0f, 1.0f);
}

NearField::ClusterSum NearField::cluster_sum(uint32_t node, RayCounters& rays) const {
  if (cluster_state_[node].load(std::memory_order_acquire) == 2) return cluster_sum_[node];
  ClusterSum sum;
  const NearHierarchy::Node& n = hierarchy_->node(node);
  if (n.count > 0) {
    for (uint32_t k = n.first; k < n.first + n.count; ++k) {
      const uint32_t p = hierarchy_->order()[k];
      const Vec3f* v = &corners_[3 * p];
      const Vec3f area_normal = cross(v[1] - v[0], v[2] - v[0]) * 0.5f;
      const Rgb L = piece_radiance(p, rays);
      sum.r += area_normal * L.x;
      sum.g += area_normal * L.y;
      sum.b += area_normal * L.z;
    }
  } else {
    const ClusterSum l = cluster_sum(n.first, rays);
    const ClusterSum r = cluster_sum(n.second, rays);
    sum.r = l.r + r.r;
    sum.g = l.g + r.g;
    sum.b = l.b + r.b;
  }
  // As piece_radiance: another thread may be storing the same value.
  uint8_t expected = 0;
  if (cluster_state_[node].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
    cluster_sum_[node] = sum;
    cluster_state_[node].store(2, std::memory_order_release);
  }
  return sum;
}

Rgb NearField::node_radiance(uint32_t node, RayCounters& rays) const {
  if (node_state_[node].load(std::memory_order_acquire) == 2) return node_radiance_[node];
  return fill_node(node, rays).radiance;
}

bool NearField::node_is_uniform(uint32_t node, RayCounters& rays) const {
  if (node_state_[node].load(std::memory_order_acquire) == 2) return node_uniform_[node] != 0;
  return fill_node(node, rays).uniform;
}

NearField::NodeValue NearField::fill_node(uint32_t node, RayCounters& rays) const {
  // The area-weighted mean of the pieces' radiance, and whether every piece is within
  // kNodeRadianceSpread of it (luminance): the receiver weighs the pieces by form factor, so
  // what it sees of the node is a convex combination of theirs, within that spread of the mean.
  // A function of the pieces alone: whichever thread computes it gets the same values, so a
  // thread that loses the race to store them returns its own.
  uint32_t begin, end;
  hierarchy_->piece_range(node, &begin, &end);
  Rgb sum(0.0f);
  double area = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = 0;
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t p = hierarchy_->order()[k];
    const float a = piece_area(p);
    const Rgb L = piece_radiance(p, rays);
    sum += L * a;
    area += a;
    lo = std::min(lo, luminance(L));
    hi = std::max(hi, luminance(L));
  }
  NodeValue out;
  out.radiance = area > 0 ? sum / float(area) : Rgb(0.0f);
  const float mean = luminance(out.radiance);
  out.uniform = hi - mean <= kNodeRadianceSpread * mean && mean - lo <= kNodeRadianceSpread * mean;
  uint8_t expected = 0;
  if (node_state_[node].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
    node_radiance_[node] = out.radiance;
    node_uniform_[node] = out.uniform ? 1 : 0;
    node_state_[node].store(2, std::memory_order_release);
  }
  return out;
}

NearFieldContribution NearField::evaluate_with_rays(Vec3f x, Vec3f n, const FarRadiance* far, int ray_count, uint64_t key,
                                                    RayCounters& rays) const {
  NearFieldContribution out;
  const EmbreePointQuery& query = ray_query();
  const Frame frame(n);
  const float share = 1.0f / float(ray_count);
  for (int r = 0; r < ray_count; ++r) {
    Sampler sampler(seed_, key, 0x7e3au, uint32_t(r));
    const Vec3f w = normalize(frame.to_world(sample_cosine_hemisphere(sampler.get_2d())));
    float tnear = 1e-4f * alpha_;
    // Pieces reach at most alpha/2 from their centroid, so a near piece lies within 2 alpha.
    for (int pass = 0; pass < 64; ++pass) {
      uint32_t p;
      float t;
      if (!query.first_hit(x, w, tnear, 2 * alpha_, &p, &t)) break;
      ++rays.closest;
      const Vec3f np = normal_[p];
      if (dot(np, w) >= 0 || dot(np, n) >= kCoplanarCos) {  // a back face, or the receiver's own surface
        tnear = t + 1e-4f * alpha_;
        continue;
      }
      const Vec3f a = corners_[3 * p], b = corners_[3 * p + 1], c = corners_[3 * p + 2];
      if (length(closest_point_on_triangle(x, a, b, c) - x) > alpha_) break;  // not near: far field
      ++out.contributing;
      out.sum_f += share;
      out.irradiance += piece_radiance(p, rays) * (kPi * share);
      if (far) out.hidden += max(Rgb(0.0f), far->towards(w)) * (kPi * share);
      break;
    }
  }
  out.unoccluded_f = out.sum_f;
  return out;
}

}  // namespace nearfar
