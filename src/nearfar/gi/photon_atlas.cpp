#include "nearfar/gi/photon_atlas.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "nearfar/gi/direct_light.h"
#include "nearfar/math/sampler.h"
#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

constexpr int kMaxResolution = 2048;        // n^2 stays far inside uint32
constexpr double kSliverFactor = 8.0;       // n^2 beyond this x the texels the area needs: a sliver
constexpr double kTexelsPerEstimate = 64.0; // the budget: triangles + this x the estimates
constexpr uint32_t kDirectStream = 0xd17ec7u; // the texels' light-sample streams

// Texels per side of triangle (p0, p1, p2) for texel edges of at most h; 0: leave it to
// PhotonMap::lookup (a sliver, or a degenerate or non-finite triangle).
int grid_resolution(Vec3f p0, Vec3f p1, Vec3f p2, float h) {
  const float longest = std::sqrt(std::max({length_squared(p1 - p0), length_squared(p2 - p1), length_squared(p0 - p2)}));
  if (!std::isfinite(longest)) return 0;
  if (longest <= h) return 1;
  const double n = std::ceil(double(longest) / double(h));
  if (n > kMaxResolution) return 0;
  // Texels of area h^2 / 2 cover the triangle with 2 A / h^2 of them.
  const double needed = std::max(1.0, 2.0 * double(length(cross(p1 - p0, p2 - p0))) * 0.5 / (double(h) * h));
  if (n * n > kSliverFactor * needed) return 0;
  return int(n);
}

// The cell of coordinate x in [0, 1] on an n-cell axis (NaN and out-of-range values clamp).
int cell_of(float x, int n) {
  const float scaled = x * float(n);
  if (!(scaled > 0.0f)) return 0;
  if (scaled >= float(n)) return n - 1;
  return int(scaled);
}

}  // namespace

uint32_t PhotonAtlas::texel_index(int n, float b1, float b2) {
  int a = cell_of(b1, n);
  const int b = cell_of(b2, n);
  if (a + b > n - 1) a = n - 1 - b;  // past the hypotenuse by rounding
  const float fa = b1 * float(n) - float(a), fb = b2 * float(n) - float(b);
  const int upper = (a + b < n - 1 && fa + fb > 1.0f) ? 1 : 0;
  // Row b holds n - b lower and n - b - 1 upper sub-triangles; rows before it hold 2nb - b^2.
  return uint32_t(b * (2 * n - b) + 2 * a + upper);
}

Vec2f PhotonAtlas::texel_centre(int n, uint32_t index) {
  // The row b with 2nb - b^2 <= index, i.e. (n - b)^2 >= n^2 - index: b = n - ceil(sqrt(n^2 - index)).
  const int64_t rest = int64_t(n) * n - int64_t(index);
  int64_t s = int64_t(std::sqrt(double(rest)));
  while (s * s < rest) ++s;
  while (s > 0 && (s - 1) * (s - 1) >= rest) --s;
  const int64_t b = n - s;
  const int64_t r = int64_t(index) - (b * (2 * int64_t(n) - b));
  const int64_t a = r / 2;
  const float shift = (r % 2 == 1) ? 2.0f / 3.0f : 1.0f / 3.0f;
  return {(float(a) + shift) / float(n), (float(b) + shift) / float(n)};
}

PhotonAtlas::PhotonAtlas(const Scene& scene, const PhotonMap& map, float texel_fraction, int direct_samples,
                         uint64_t seed)
    : scene_(scene), map_(map), direct_samples_(std::max(0, direct_samples)), seed_(seed) {
  const size_t triangles = scene.triangle_count();
  first_.assign(triangles + 1, 0);
  const float h = texel_fraction * map.median_estimate_radius();
  texel_edge_ = h;
  if (!(h > 0)) return;  // no estimates: PhotonMap::lookup answers from the photons
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  std::vector<uint16_t> n(triangles);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, triangles, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t)
      n[t] = uint16_t(grid_resolution(pos[idx[3 * t]], pos[idx[3 * t + 1]], pos[idx[3 * t + 2]], h));
  });
  // Texels in triangle order until the budget is spent (deterministic).
  const double budget = double(triangles) + kTexelsPerEstimate * double(map.estimate_count());
  size_t total = 0;
  for (size_t t = 0; t < triangles; ++t) {
    first_[t] = uint32_t(total);
    const size_t count = size_t(n[t]) * n[t];
    if (count > 0 && double(total + count) <= budget) {
      total += count;
      ++triangles_in_atlas_;
    } else {
      n[t] = 0;
    }
  }
  first_[triangles] = uint32_t(total);
  texels_ = total;
  texel_.reset(new Texel[total]);
}

PhotonAtlas::~PhotonAtlas() = default;

PhotonEstimate PhotonAtlas::lookup(const SurfaceHit& hit, Vec3f ng) const {
  RayCounters rays;
  return lookup(hit, ng, rays).estimate;
}

AtlasAnswer PhotonAtlas::lookup(const SurfaceHit& hit, Vec3f ng, RayCounters& rays) const {
  const uint32_t t = hit.triangle;
  if (!(hit.barycentric.x >= 0.0f)) return {map_.lookup(hit.p, ng)};
  const int n = resolution(t);
  if (n == 0) return {map_.lookup(hit.p, ng)};
  const uint32_t first = first_[t];
  const uint32_t local = texel_index(n, hit.barycentric.x, hit.barycentric.y);
  const uint32_t i = first + local;
  const uint8_t side = dot(ng, hit.ng) >= 0.0f ? 2 : 3;
  Texel& texel = texel_[i];
  const uint8_t state = texel.state.load(std::memory_order_acquire);
  if (state == side) return {texel.estimate, texel.direct, direct_samples_ > 0};
  const AtlasAnswer a = texel_value(t, n, local, i, side, ng, rays);
  if (state == 0) {
    uint8_t expected = 0;
    if (texel.state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      texel.estimate = a.estimate;
      texel.direct = a.direct;
      texel.state.store(side, std::memory_order_release);
    }
  }
  return a;
}

int PhotonAtlas::resolution(uint32_t triangle) const {
  if (size_t(triangle) + 1 >= first_.size()) return 0;
  const uint32_t count = first_[triangle + 1] - first_[triangle];
  return count <= 1 ? int(count) : int(std::lround(std::sqrt(double(count))));
}

AtlasAnswer PhotonAtlas::texel_value(uint32_t t, int n, uint32_t local, uint32_t i, uint8_t side, Vec3f ng,
                                     RayCounters& rays) const {
  // A function of the triangle's vertices, the texel, the side and the seed only.
  const Vec2f c = texel_centre(n, local);
  const SurfaceHit centre = scene_.surface_point(t, c.x, c.y);
  AtlasAnswer a{map_.lookup(centre.p, ng)};
  if (direct_samples_ == 0) return a;
  const auto [ns, ngs] = centre.facing(ng);
  // Samples in proportion to the texel's area (a full texel, h^2 / 2, gets direct_samples_, a
  // small triangle's one texel at least 1): gather rays hit a texel about in proportion to its
  // area, so each texel's samples keep pace with the rays that will reuse them, and a detailed
  // mesh's many small triangles cost no more shadow rays than hits.
  const auto& pos = scene_.positions();
  const auto& idx = scene_.indices();
  const Vec3f p0 = pos[idx[3 * t]], p1 = pos[idx[3 * t + 1]], p2 = pos[idx[3 * t + 2]];
  const double texel_area = 0.5 * double(length(cross(p1 - p0, p2 - p0))) / (double(n) * n);
  const double full = double(direct_samples_) * texel_area / (0.5 * double(texel_edge_) * texel_edge_);
  const int samples = int(std::clamp(std::ceil(full), 1.0, double(direct_samples_)));
  Rgb sum(0.0f);
  for (int s = 0; s < samples; ++s) {
    Sampler sampler(seed_, i, kDirectStream + side, uint32_t(s));
    sum += sample_direct_light(scene_, centre, ns, ngs, Rgb(1.0f), sampler, rays, /*use_mis=*/false);
  }
  a.direct = sum / float(samples);
  a.has_direct = true;
  return a;
}

size_t PhotonAtlas::memory_bytes() const {
  return first_.capacity() * sizeof(uint32_t) + texels_ * sizeof(Texel);
}

size_t PhotonAtlas::filled_texels() const {
  size_t filled = 0;
  for (size_t i = 0; i < texels_; ++i) filled += texel_[i].state.load(std::memory_order_relaxed) >= 2 ? 1 : 0;
  return filled;
}

}  // namespace nearfar
