#include "nearfar/integrators/radiance_cache/near_field.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "nearfar/integrators/integrator.h"
#include "nearfar/integrators/path_tracer.h"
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

// Splits the longest edge until every corner is within max_reach of the centroid.
void split_piece(const Piece& piece, float max_reach, int depth, std::vector<Piece>* out) {
  if (depth >= 24 || corner_reach(piece) <= max_reach) {
    out->push_back(piece);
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
  split_piece(a, max_reach, depth + 1, out);
  split_piece(b, max_reach, depth + 1, out);
}

}  // namespace

NearField::NearField(const Scene& scene, float alpha, const SecondaryRadiance* source, PieceRadiance mode,
                     int samples_per_piece, uint64_t seed)
    : scene_(scene), alpha_(alpha), source_(source), mode_(mode), samples_(samples_per_piece), seed_(seed) {
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  std::vector<Piece> pieces;
  for (uint32_t t = 0; t < scene.triangle_count(); ++t) {
    Piece p;
    for (int k = 0; k < 3; ++k) p.p[k] = pos[idx[3 * t + k]];
    p.bary[0] = {0, 0};
    p.bary[1] = {1, 0};
    p.bary[2] = {0, 1};
    const size_t before = pieces.size();
    split_piece(p, 0.5f * alpha, 0, &pieces);
    parent_.insert(parent_.end(), pieces.size() - before, t);
  }
  const size_t n = pieces.size();
  positions_.reserve(3 * n);
  indices_.reserve(3 * n);
  centroid_bary_.reserve(n);
  normal_.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Piece& p = pieces[i];
    for (int k = 0; k < 3; ++k) {
      indices_.push_back(uint32_t(positions_.size()));
      positions_.push_back(p.p[k]);
    }
    centroid_bary_.push_back((p.bary[0] + p.bary[1] + p.bary[2]) * (1.0f / 3.0f));
    normal_.push_back(normalize(cross(p.p[1] - p.p[0], p.p[2] - p.p[0])));
  }
  query_ = std::make_unique<EmbreePointQuery>(positions_, indices_);
  state_ = std::make_unique<std::atomic<uint8_t>[]>(n);
  for (size_t i = 0; i < n; ++i) state_[i].store(0, std::memory_order_relaxed);
  radiance_.assign(n, Rgb(0.0f));
}

NearField::~NearField() = default;

bool NearField::passes_culls(const void* context, uint32_t piece) {
  const auto& cull = *static_cast<const CullContext*>(context);
  const NearField& f = *cull.field;
  const Vec3f a = f.positions_[3 * piece], b = f.positions_[3 * piece + 1], c = f.positions_[3 * piece + 2];
  const Vec3f nt = f.normal_[piece];
  // Cull 1: x behind (or on) the piece's plane: the piece faces away (one-sided test).
  if (dot(cull.x - a, nt) <= cull.plane_eps) return false;
  // Cull 2: nearly coplanar and facing the same way: the receiver's own surface.
  if (dot(nt, cull.n) >= 0.99f) return false;
  // Cull 3: every corner below the tangent plane at x.
  return dot(a - cull.x, cull.n) > 0 || dot(b - cull.x, cull.n) > 0 || dot(c - cull.x, cull.n) > 0;
}

Rgb NearField::compute_piece_radiance(uint32_t piece, RayCounters& rays) const {
  const Vec2f b = centroid_bary_[piece];
  SurfaceHit hit = scene_.surface_point(parent_[piece], b.x, b.y);
  const Vec3f* v = &positions_[3 * piece];
  hit.p = (v[0] + v[1] + v[2]) / 3.0f;
  const Vec3f wo = hit.ng;  // the front side, which the receiver sees (cull 1)
  Rgb sum(0.0f);
  for (int s = 0; s < samples_; ++s) {
    Sampler sampler(seed_, piece, 0x9ea4u, uint32_t(s));
    if (mode_ == PieceRadiance::kGiSolution) {
      sum += source_->outgoing(hit, wo, scene_, sampler, rays, /*include_emission=*/false);
    } else {
      const Rgb albedo = scene_.material(hit.material).albedo_at(hit.uv);
      sum += sample_direct_light(scene_, hit, hit.ns, hit.ng, albedo, sampler, rays, /*use_mis=*/false);
    }
  }
  return sum / float(samples_);
}

Rgb NearField::piece_radiance(uint32_t piece, RayCounters& rays) const {
  if (state_[piece].load(std::memory_order_acquire) == 2) return radiance_[piece];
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

}  // namespace nearfar
