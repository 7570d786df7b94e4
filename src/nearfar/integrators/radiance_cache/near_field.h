// The near field of the radiance cache (method.md 3.4): the scene's triangles split into pieces
// whose corners lie within alpha/2 of their centroid (a separate mesh, built once), found around a
// shading point with an Embree point query within alpha, culled by the visibility heuristic,
// clipped to the tangent plane, and weighted by their analytic form factors. Each piece's
// radiance comes from the GI solution at its centroid, computed lazily once and shared between
// threads; the value is a function of the piece alone (its own seed), so which thread computes
// it does not change the image.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "nearfar/accel/embree_point_query.h"
#include "nearfar/accel/ray.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class Scene;
class SecondaryRadiance;

// How a piece's radiance is computed: from the GI solution (reflected light, emission excluded),
// or from exact direct light only (near_field_only).
enum class PieceRadiance { kGiSolution, kDirectOnly };

struct NearFieldContribution {
  float sum_f = 0;                // sum of form factors (the cosine-weighted solid angle covered)
  Rgb irradiance{0.0f};           // sum of pi L_t F_t
  int triangles = 0;              // pieces found by the query (before culling)
  int contributing = 0;           // pieces that passed the culls with a positive form factor
};

// The far-field radiance callback for callers without a far field.
struct NoFarField {
  Rgb operator()(Vec3f) const { return Rgb(0.0f); }
};

class NearField {
 public:
  NearField(const Scene& scene, float alpha, const SecondaryRadiance* source, PieceRadiance mode,
            int samples_per_piece, uint64_t seed);
  ~NearField();

  // The near-field term at x with unit normal n (facing the viewer). When `far` is non-null,
  // `hidden` receives sum_t pi F_t L_far(w_t), the far-field irradiance the pieces hide in their
  // own directions (w_t: towards the clipped polygon's centroid).
  template <typename FarRadiance>
  NearFieldContribution evaluate(Vec3f x, Vec3f n, const FarRadiance* far, Rgb* hidden,
                                 std::vector<uint32_t>& scratch, RayCounters& rays) const;

  size_t piece_count() const { return parent_.size(); }
  size_t pieces_computed() const { return computed_.load(); }
  float alpha() const { return alpha_; }

 private:
  // The visibility heuristic's three culls (method.md 3.4), run inside the point query.
  struct CullContext {
    const NearField* field;
    Vec3f x, n;
    float plane_eps;
  };
  static bool passes_culls(const void* context, uint32_t piece);

  Rgb piece_radiance(uint32_t piece, RayCounters& rays) const;
  Rgb compute_piece_radiance(uint32_t piece, RayCounters& rays) const;

  const Scene& scene_;
  float alpha_;
  const SecondaryRadiance* source_;
  PieceRadiance mode_;
  int samples_;
  uint64_t seed_;
  std::vector<Vec3f> positions_;        // three per piece
  std::vector<uint32_t> indices_;
  std::vector<uint32_t> parent_;        // scene triangle of each piece
  std::vector<Vec2f> centroid_bary_;    // (b1, b2) of the piece centroid in its parent
  std::vector<Vec3f> normal_;           // winding normal (unit)
  std::unique_ptr<EmbreePointQuery> query_;
  mutable std::unique_ptr<std::atomic<uint8_t>[]> state_;  // 0 empty, 1 being written, 2 ready
  mutable std::vector<Rgb> radiance_;
  mutable std::atomic<size_t> computed_{0};
};

}  // namespace nearfar

#include "nearfar/integrators/radiance_cache/near_field_inl.h"
