// The record gather: indirect irradiance over a stratified hemisphere with Ward & Heckbert's
// (1992) rotational and translational gradients.
//
// The hemisphere about the shading normal is cut into M x N cells of equal projected solid angle:
// polar cell j covers sin^2(theta) in [j/M, (j+1)/M), azimuthal cell k covers phi in
// [2 pi k/N, 2 pi (k+1)/N). One ray per cell, jittered inside it, reads the secondary source (as
// the brute-force gather does: emission excluded, escaped rays and rays below the geometric
// surface add nothing). With L_jk the radiance and R_jk the hit distance of cell (j, k):
//   E      = pi / (M N) * sum_jk L_jk
//   grad_r = pi / (M N) * sum_jk tan(theta_j) L_jk v_k
//   grad_t = sum_k  u_k (2 pi / N) sum_{j>=1} sin(theta_j-) cos^2(theta_j-) / D(j-1|j, k) (L_jk - L_j-1,k)
//          + sum_k  v_k- sum_j (sin(theta_j+) - sin(theta_j-)) / D(j, k-1|k) (L_jk - L_j,k-1)
// where theta_j is the cell's centre polar angle, theta_j-/+ its lower/upper boundary, u_k the
// tangent direction at the cell's centre azimuth, v_k = n x u_k, and v_k- = n x u(phi_k-) at its
// lower azimuthal boundary. The first term moves the polar boundaries (a cell edge at distance D
// shifts by cos(theta) / D radians per unit step), the second the azimuthal ones. D is the
// distance of the edge between the two cells: Ward & Heckbert take min(R_a, R_b), the nearer of
// the two hits. Here D = min(D_a, D_b), with D_a the distance along the edge direction to the
// tangent plane of cell a's hit (infinite when that plane does not meet the edge direction in
// front): the same as R_a for a surface facing the gather point, but far larger for a surface
// seen at a grazing angle, which recedes towards the edge. Without this, a floor point at
// distance d from a wall gets a spurious gradient of order 1 / (N d) from the azimuthal edges
// along the wall (they are infinitely far), which dominates near every corner.
// The rotational gradient uses E(n') ~ E + (n x n') . grad_r. Both gradients lie in the tangent
// plane; units W/m^2 per radian and per world unit. Misses and rays below the surface count as
// R = infinity.
//
// References: Ward & Heckbert 1992, "Irradiance gradients" (EGWR); Krivanek, Gautron, Ward,
// Jensen, Tabellion, Christensen 2008, "Practical Global Illumination with Irradiance Caching"
// (SIGGRAPH course), chapter 2.
#pragma once

#include <cstdint>

#include "nearfar/accel/ray.h"
#include "nearfar/integrators/final_gather.h"
#include "nearfar/math/vec.h"

namespace nearfar {

class Scene;
class SecondaryRadiance;

// M polar x N azimuthal cells. From a ray budget: M is the divisor of `rays` closest to
// sqrt(rays / pi) (Ward & Heckbert's N ~ pi M), so M N == rays exactly when such a divisor is
// reasonable; otherwise M = round(sqrt(rays / pi)), N = round(rays / M).
struct HemisphereStrata {
  int m = 1, n = 1;
  int cells() const { return m * n; }
};
HemisphereStrata choose_strata(int rays);

struct GradientGather {
  Rgb e{0.0f};               // indirect irradiance, W/m^2
  Vec3f grad_r[3], grad_t[3];  // per channel
  float harmonic_distance = 0;  // M N / sum(1 / R_jk); +inf when nothing was hit
  float min_distance = 0;       // smallest hit distance; +inf when nothing was hit
  int hits = 0;
};

// Gathers at p (shading normal n, geometric normal ng, both facing the viewer). Cell c = j N + k
// uses Sampler(seed, 0, 0, c) for its jitter and then for the secondary source, like the
// brute-force gather's ray c. Cells whose ray escapes read the environment when it is gathered
// (they count as infinitely far for the gradients and the distances).
GradientGather gather_with_gradients(const Scene& scene, const SecondaryRadiance& source, Vec3f p, Vec3f n,
                                     Vec3f ng, HemisphereStrata strata, uint64_t seed,
                                     EnvironmentLighting environment, RayCounters& rays);

}  // namespace nearfar
