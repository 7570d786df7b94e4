#include "nearfar/gi/photon_atlas.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "nearfar/scene/scene.h"

namespace nearfar {
namespace {

constexpr int kMaxResolution = 2048;        // n^2 stays far inside uint32
constexpr double kSliverFactor = 8.0;       // n^2 beyond this x the texels the area needs: a sliver
constexpr double kTexelsPerEstimate = 64.0; // the budget: triangles + this x the estimates

// Texels per side of triangle (p0, p1, p2) for texel edges of at most h; 0: leave it to
// PhotonMap::lookup (a sliver, or a degenerate or non-finite triangle).
int resolution(Vec3f p0, Vec3f p1, Vec3f p2, float h) {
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

PhotonAtlas::PhotonAtlas(const Scene& scene, const PhotonMap& map, float texel_fraction)
    : scene_(scene), map_(map) {
  const size_t triangles = scene.triangle_count();
  first_.assign(triangles + 1, 0);
  const float h = texel_fraction * map.median_estimate_radius();
  if (!(h > 0)) return;  // no estimates: PhotonMap::lookup answers from the photons
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  std::vector<uint16_t> n(triangles);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, triangles, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t)
      n[t] = uint16_t(resolution(pos[idx[3 * t]], pos[idx[3 * t + 1]], pos[idx[3 * t + 2]], h));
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
  state_.reset(new std::atomic<uint8_t>[total]());
  value_.reset(new PhotonEstimate[total]);
}

PhotonAtlas::~PhotonAtlas() = default;

PhotonEstimate PhotonAtlas::lookup(const SurfaceHit& hit, Vec3f ng) const {
  const uint32_t t = hit.triangle;
  if (!(hit.barycentric.x >= 0.0f) || size_t(t) + 1 >= first_.size()) return map_.lookup(hit.p, ng);
  const uint32_t first = first_[t], count = first_[t + 1] - first;
  if (count == 0) return map_.lookup(hit.p, ng);
  const int n = count == 1 ? 1 : int(std::lround(std::sqrt(double(count))));
  const uint32_t local = texel_index(n, hit.barycentric.x, hit.barycentric.y);
  const uint32_t i = first + local;
  const uint8_t side = dot(ng, hit.ng) >= 0.0f ? 2 : 3;
  const uint8_t state = state_[i].load(std::memory_order_acquire);
  if (state == side) return value_[i];
  // The value this texel holds for this side: the look-up at its centre, a function of the
  // triangle's vertices and the side only.
  const Vec2f c = texel_centre(n, local);
  const PhotonEstimate e = map_.lookup(scene_.surface_point(t, c.x, c.y).p, ng);
  if (state == 0) {
    uint8_t expected = 0;
    if (state_[i].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      value_[i] = e;
      state_[i].store(side, std::memory_order_release);
    }
  }
  return e;
}

size_t PhotonAtlas::memory_bytes() const {
  return first_.capacity() * sizeof(uint32_t) + texels_ * (sizeof(std::atomic<uint8_t>) + sizeof(PhotonEstimate));
}

size_t PhotonAtlas::filled_texels() const {
  size_t filled = 0;
  for (size_t i = 0; i < texels_; ++i) filled += state_[i].load(std::memory_order_relaxed) >= 2 ? 1 : 0;
  return filled;
}

}  // namespace nearfar
