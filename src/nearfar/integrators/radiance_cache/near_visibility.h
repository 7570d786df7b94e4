// Visibility among near-field pieces without rays (issue 14; method.md 3.5b): a per-query
// coverage buffer over the receiver's hemisphere, filled nearest piece first, as in point-based
// GI (Christensen 2008) and micro-rendering (Ritschel et al. 2009).
//
// The buffer is the Nusselt analog: directions above the tangent plane at x are projected
// orthographically onto the unit disk of that plane and the disk is cut into an N x N grid. The
// cosine-weighted solid angle of a region equals its projected area, so a cell's weight (its area
// inside the disk, divided by pi) is its share of the form factor: the weights sum to 1, and a
// region of weight w seen with uniform radiance L gives irradiance pi L w.
//
// Pieces (convex polygons above the tangent plane, already clipped) are added nearest first and
// composited front to back with coverage capped at 1 per cell; a piece's visible fraction is the
// share of the coverage it brings that nothing added before already held. Each piece brings
// coverage of total weight F, its exact form factor, so energy is kept whatever the grid:
//   - a piece larger than two cells is rasterised by its outline: the cells whose centre
//     direction lies inside its spherical polygon, opaque when it nearly fills them, and what
//     they cannot hold (slivers) spread over the cells within half a cell of the outline;
//   - a smaller piece is splatted as a disk-space square of its projected area, box-filtered
//     into the cells it overlaps (Aqsis' square splat), so that small neighbouring pieces tile
//     the cells as they tile the surface.
// Pieces of one surface overlap a little in the cells (splats are squares, rims spill over the
// outline), and must not hide each other: each cell keeps layers, and a piece is hidden only by
// coverage from pieces more than a tolerance nearer than the cell's current layer (depth in a
// cell: along its direction to the piece's plane, clamped to the piece's range of distances; the
// caller passes a tolerance of about a cell's footprint and a small piece's size; inside a
// rasterised outline a tight 5% of the distance). Cells know how much of them is covered, not
// where: a layer behind another of the same outline leaks through the outline's cells (measured
// in the tests: 14% of it at N = 16 when the front is made of small pieces, 0 when it is one
// large piece).
//
// Not thread-safe: one buffer per thread (it is reset per query and allocates only when built).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "nearfar/math/frame.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class NearVisibilityBuffer {
 public:
  // `resolution` cells along each side of the disk's square (>= 2).
  explicit NearVisibilityBuffer(int resolution);

  int resolution() const { return n_; }
  // Clears the coverage and sets the receiver: point x, unit normal n.
  void reset(Vec3f x, Vec3f n);
  // Adds a convex polygon (vertices above the tangent plane, in order) whose exact form factor
  // from x is `form_factor` and whose nearest point lies `distance` from x; returns the fraction
  // of it that is visible, in [0, 1]. In each cell, coverage brought by pieces less than
  // `layer_tolerance` nearer there (the same layer: neighbours on one surface) does not hide it.
  float add(const Vec3f* vertices, int count, float form_factor, float distance, float layer_tolerance);
  // Adds an aggregate of pieces seen as a disk towards the unit world direction w, with form
  // factor F, facing `normal` (unit), its pieces between `distance` and `far_distance` from x:
  // splatted like a small piece. Returns its visible fraction.
  float add_disk(Vec3f w, Vec3f normal, float form_factor, float distance, float far_distance,
                 float layer_tolerance);
  // The cosine-weighted fraction of the hemisphere covered so far, in [0, 1].
  float covered() const { return std::min(1.0f, covered_); }
  // The weight of cell (i, j): its share of the hemisphere's form factor.
  float cell_weight(int i, int j) const { return weight_[size_t(j) * n_ + i]; }

 private:
  // What one piece brought so far: its coverage capacity and the part no nearer layer held.
  struct Deposit {
    float distance, tolerance;
    float far_distance = 0;  // the piece's farthest vertex
    Vec3f plane_normal{0.0f};
    float plane_offset = 0;
    float capacity = 0, won = 0;
    float visible() const { return capacity > 0 ? std::clamp(won / capacity, 0.0f, 1.0f) : 1.0f; }
  };
  int cell_of(float u) const;
  void deposit(size_t cell, float share, bool inner, Deposit* deposit);
  float splat(Vec3f local_centroid, float form_factor, Deposit* deposit);

  int n_;
  std::vector<float> weight_;     // per cell: area inside the unit disk / pi
  std::vector<Vec3f> direction_;  // per cell: the local direction of its centre (clamped into the disk)
  std::vector<float> coverage_;   // per cell, in [0, 1]
  std::vector<float> layer_depth_;   // per cell: distance of the first piece of its current layer
  std::vector<float> before_layer_;  // per cell: coverage held before its current layer began
  float covered_ = 0;
  Vec3f x_{0.0f};
  Frame frame_{Vec3f(0, 0, 1)};
};

}  // namespace nearfar
