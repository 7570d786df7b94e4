#include "nearfar/integrators/irradiance_cache/gradient_gather.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "nearfar/accel/ray.h"
#include "nearfar/gi/secondary_radiance.h"
#include "nearfar/math/frame.h"
#include "nearfar/scene/scene.h"

namespace nearfar {

HemisphereStrata choose_strata(int rays) {
  rays = std::max(1, rays);
  const double ideal = std::sqrt(double(rays) / kPi);
  int best = 1;
  for (int m = 1; m <= rays; ++m)
    if (rays % m == 0 && std::abs(m - ideal) < std::abs(best - ideal)) best = m;
  HemisphereStrata s;
  if (best >= 0.5 * ideal && best <= 2 * ideal + 1) {
    s.m = best;
    s.n = rays / best;
  } else {
    s.m = std::max(1, int(std::lround(ideal)));
    s.n = std::max(1, int(std::lround(double(rays) / s.m)));
  }
  return s;
}

GradientGather gather_with_gradients(const Scene& scene, const SecondaryRadiance& source, Vec3f p, Vec3f n,
                                     Vec3f ng, HemisphereStrata strata, uint64_t seed,
                                     EnvironmentLighting environment, RayCounters& counters) {
  const int M = strata.m, N = strata.n;
  const Frame frame(n);
  std::vector<Rgb> L(size_t(M) * N, Rgb(0.0f));
  std::vector<float> R(size_t(M) * N, INFINITY);
  // The hit's tangent plane: geometric normal facing the gather point, and R n_s.w (< 0).
  std::vector<Vec3f> hit_normal(size_t(M) * N);
  std::vector<float> plane_offset(size_t(M) * N, 0.0f);
  std::vector<float> sample_phi(size_t(M) * N), sample_sin2(size_t(M) * N);
  GradientGather g;
  g.min_distance = INFINITY;
  double inv_distance_sum = 0;
  for (int j = 0; j < M; ++j) {
    for (int k = 0; k < N; ++k) {
      const int c = j * N + k;
      Sampler sampler(seed, 0, 0, uint32_t(c));
      const Vec2f u = sampler.get_2d();
      const float sin2 = (float(j) + u.x) / float(M);
      const float sin_theta = std::sqrt(sin2), cos_theta = std::sqrt(std::max(0.0f, 1.0f - sin2));
      const float phi = 2.0f * kPi * (float(k) + u.y) / float(N);
      sample_phi[size_t(c)] = phi;
      sample_sin2[size_t(c)] = sin2;
      const Vec3f wi = normalize(frame.to_world({sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta}));
      if (dot(wi, ng) <= 0) continue;  // below the geometric surface: sees nothing
      SurfaceHit hit;
      if (!scene.intersect(spawn_ray(p, ng, wi), &hit, counters)) {
        L[size_t(c)] = escaped_gather_radiance(scene, wi, environment);
        continue;
      }
      L[size_t(c)] = source.outgoing(hit, -wi, scene, sampler, counters, /*include_emission=*/false);
      R[size_t(c)] = hit.t;
      hit_normal[size_t(c)] = dot(hit.ng, wi) < 0 ? hit.ng : -hit.ng;
      plane_offset[size_t(c)] = hit.t * dot(hit_normal[size_t(c)], wi);
      inv_distance_sum += 1.0 / std::max(hit.t, 1e-12f);
      g.min_distance = std::min(g.min_distance, hit.t);
      ++g.hits;
    }
  }
  g.harmonic_distance = inv_distance_sum > 0 ? float(double(M) * N / inv_distance_sum) : INFINITY;

  // Distance along the boundary direction (sin^2 theta, phi) to cell c's hit plane: where that
  // surface would be at the cell edge. A surface seen at a grazing angle recedes towards the edge
  // (infinitely far when the edge direction is parallel to it), so its hit distance would
  // overstate how fast the edge moves.
  auto edge_distance = [&](size_t c, float sin2, float phi) {
    if (!std::isfinite(R[c])) return INFINITY;
    const float st = std::sqrt(sin2), ct = std::sqrt(std::max(0.0f, 1.0f - sin2));
    const Vec3f w = frame.to_world({st * std::cos(phi), st * std::sin(phi), ct});
    const float denom = dot(hit_normal[c], w);
    if (!(denom < 0)) return INFINITY;
    return plane_offset[c] / denom;
  };
  const float cell = kPi / float(M * N);
  Rgb sum(0.0f);
  Vec3f gr[3], gt[3];
  for (int k = 0; k < N; ++k) {
    const float phi_c = 2.0f * kPi * (float(k) + 0.5f) / float(N);
    const float phi_lo = 2.0f * kPi * float(k) / float(N);
    const Vec3f u_c = frame.to_world({std::cos(phi_c), std::sin(phi_c), 0.0f});
    const Vec3f v_c = frame.to_world({-std::sin(phi_c), std::cos(phi_c), 0.0f});
    const Vec3f v_lo = frame.to_world({-std::sin(phi_lo), std::cos(phi_lo), 0.0f});
    const int k_prev = (k + N - 1) % N;
    Rgb polar(0.0f), azimuthal(0.0f), rotation(0.0f);
    for (int j = 0; j < M; ++j) {
      const size_t c = size_t(j) * N + k;
      sum += L[c];
      const float sin2_c = (float(j) + 0.5f) / float(M);
      rotation += L[c] * std::sqrt(sin2_c / (1.0f - sin2_c));  // tan(theta_j)
      if (j > 0) {
        // Boundary theta_j- between cells j-1 and j: sin^2 = j/M.
        const float s2 = float(j) / float(M);
        const size_t below = c - size_t(N);
        const float r = std::min(edge_distance(c, s2, sample_phi[c]), edge_distance(below, s2, sample_phi[below]));
        if (std::isfinite(r)) polar += (L[c] - L[c - size_t(N)]) * (std::sqrt(s2) * (1.0f - s2) / r);
      }
      if (N > 1) {
        const size_t c_prev = size_t(j) * N + k_prev;
        const float r = std::min(edge_distance(c, sample_sin2[c], phi_lo), edge_distance(c_prev, sample_sin2[c_prev], phi_lo));
        const float dsin = std::sqrt(float(j + 1) / float(M)) - std::sqrt(float(j) / float(M));
        if (std::isfinite(r)) azimuthal += (L[c] - L[c_prev]) * (dsin / r);
      }
    }
    for (int ch = 0; ch < 3; ++ch) {
      gr[ch] += v_c * (rotation[ch] * cell);
      gt[ch] += u_c * (polar[ch] * (2.0f * kPi / float(N))) + v_lo * azimuthal[ch];
    }
  }
  g.e = sum * cell;
  for (int ch = 0; ch < 3; ++ch) {
    g.grad_r[ch] = gr[ch];
    g.grad_t[ch] = gt[ch];
  }
  return g;
}

}  // namespace nearfar
