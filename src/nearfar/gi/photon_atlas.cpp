#include "nearfar/gi/photon_atlas.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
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

// Triangle (p0, p1, p2)'s grid for texel edges of at most h: n x n sub-triangles (rows 0), or a
// sliver's n cells along its longest edge by `rows` across; n 0: leave it to PhotonMap::lookup
// (longer than kMaxResolution texels, or a degenerate or non-finite triangle).
struct GridShape {
  int n = 0, rows = 0;
};

GridShape grid_shape(Vec3f p0, Vec3f p1, Vec3f p2, float h) {
  const float longest = std::sqrt(std::max({length_squared(p1 - p0), length_squared(p2 - p1), length_squared(p0 - p2)}));
  if (!std::isfinite(longest)) return {};
  if (longest <= h) return {1, 0};
  const double n = std::ceil(double(longest) / double(h));
  if (n > kMaxResolution) return {};
  // Texels of area h^2 / 2 cover the triangle with 2 A / h^2 of them.
  const double area = 0.5 * double(length(cross(p1 - p0, p2 - p0)));
  if (!(area > 0.0)) return {};
  const double needed = std::max(1.0, 2.0 * area / (double(h) * h));
  if (n * n <= kSliverFactor * needed) return {int(n), 0};
  // A sliver: its height over the longest edge is below longest / 4 (n^2 > 8 x 2 A / h^2 with
  // A = longest x height / 2), so at most n / 4 + 1 rows.
  const double height = 2.0 * area / double(longest);
  return {int(n), int(std::max(1.0, std::ceil(height / double(h))))};
}

// The cell of coordinate x in [0, 1] on an n-cell axis (NaN and out-of-range values clamp).
int cell_of(float x, int n) {
  const float scaled = x * float(n);
  if (!(scaled > 0.0f)) return 0;
  if (scaled >= float(n)) return n - 1;
  return int(scaled);
}

// The three barycentric weights of (b1, b2), in vertex slots 0, 1, 2.
std::array<float, 3> weights(float b1, float b2) { return {1.0f - b1 - b2, b1, b2}; }

// The cross-section of a strip grid's triangle at t, as a fraction of its height at the apex.
float width_at(float t, float tc) { return t <= tc ? t / tc : (1.0f - t) / (1.0f - tc); }

}  // namespace

PhotonAtlas::Strips PhotonAtlas::strips_of(Vec3f p0, Vec3f p1, Vec3f p2) {
  const Vec3f p[3] = {p0, p1, p2};
  const float l2[3] = {length_squared(p2 - p1), length_squared(p0 - p2), length_squared(p1 - p0)};  // opposite slot i
  const int c = l2[0] >= l2[1] ? (l2[0] >= l2[2] ? 0 : 2) : (l2[1] >= l2[2] ? 1 : 2);
  Strips s;
  s.c = c;
  s.a = (c + 1) % 3;
  s.b = (c + 2) % 3;
  const Vec3f ab = p[s.b] - p[s.a];
  const float t = dot(p[s.c] - p[s.a], ab) / length_squared(ab);
  s.tc = std::clamp(std::isfinite(t) ? t : 0.5f, 1e-4f, 1.0f - 1e-4f);
  return s;
}

uint32_t PhotonAtlas::texel_strip_index(const Strips& strips, int n, int rows, float b1, float b2) {
  // Local coordinates A = (0, 0), B = (1, 0), C = (tc, 1) (x along AB, y over the height): a
  // point is at t = w_B + w_C tc along AB and w_C up, the cross-section there reaches
  // width_at(t) up, so s = w_C / width_at(t).
  const std::array<float, 3> w = weights(b1, b2);
  const float t = w[strips.b] + w[strips.c] * strips.tc;
  const float width = width_at(std::clamp(t, 0.0f, 1.0f), strips.tc);
  const float s = width > 0.0f ? w[strips.c] / width : 0.0f;
  return uint32_t(cell_of(t, n)) * uint32_t(rows) + uint32_t(cell_of(s, rows));
}

Vec2f PhotonAtlas::texel_strip_centre(const Strips& strips, int n, int rows, uint32_t index) {
  const float t = (float(index / uint32_t(rows)) + 0.5f) / float(n);
  const float s = (float(index % uint32_t(rows)) + 0.5f) / float(rows);
  std::array<float, 3> w;
  w[strips.c] = s * width_at(t, strips.tc);
  w[strips.b] = t - w[strips.c] * strips.tc;
  w[strips.a] = 1.0f - w[strips.b] - w[strips.c];
  return {w[1], w[2]};
}

float PhotonAtlas::strip_area_fraction(const Strips& strips, float t0, float t1) {
  // The area below t over the whole: the integral of width_at, which is 1/2 in all.
  const float tc = strips.tc;
  auto below = [tc](float t) { return t <= tc ? t * t / tc : 1.0f - (1.0f - t) * (1.0f - t) / (1.0f - tc); };
  return below(t1) - below(t0);
}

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
  rows_.assign(triangles, 0);
  const float h = texel_fraction * map.median_estimate_radius();
  texel_edge_ = h;
  if (!(h > 0)) return;  // no estimates: PhotonMap::lookup answers from the photons
  const auto& pos = scene.positions();
  const auto& idx = scene.indices();
  std::vector<GridShape> shape(triangles);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, triangles, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t)
      shape[t] = grid_shape(pos[idx[3 * t]], pos[idx[3 * t + 1]], pos[idx[3 * t + 2]], h);
  });
  // Texels in triangle order until the budget is spent (deterministic).
  const double budget = double(triangles) + kTexelsPerEstimate * double(map.estimate_count());
  size_t total = 0;
  for (size_t t = 0; t < triangles; ++t) {
    first_[t] = uint32_t(total);
    const size_t count = size_t(shape[t].n) * size_t(shape[t].rows > 0 ? shape[t].rows : shape[t].n);
    if (count > 0 && double(total + count) <= budget) {
      total += count;
      ++triangles_in_atlas_;
      rows_[t] = uint16_t(shape[t].rows);
    }
  }
  first_[triangles] = uint32_t(total);
  texels_ = total;
  texel_.reset(new Texel[total]);
  const size_t blocks = second_side_block_count();
  second_.reset(new std::atomic<Texel*>[blocks]);
  for (size_t b = 0; b < blocks; ++b) second_[b].store(nullptr, std::memory_order_relaxed);
}

PhotonAtlas::~PhotonAtlas() {
  const size_t blocks = second_side_block_count();
  for (size_t b = 0; b < blocks; ++b) delete[] second_[b].load(std::memory_order_relaxed);
}

PhotonEstimate PhotonAtlas::lookup(const SurfaceHit& hit, Vec3f ng) const {
  RayCounters rays;
  return lookup(hit, ng, rays).estimate;
}

AtlasAnswer PhotonAtlas::lookup(const SurfaceHit& hit, Vec3f ng, RayCounters& rays) const {
  const uint32_t t = hit.triangle;
  if (!(hit.barycentric.x >= 0.0f) || size_t(t) + 1 >= first_.size()) return {map_.lookup(hit.p, ng)};
  const uint32_t count = texels_on(t);
  if (count == 0) return {map_.lookup(hit.p, ng)};
  const uint32_t local = local_texel(t, hit.barycentric);
  const uint32_t i = first_[t] + local;
  const uint8_t side = dot(ng, hit.ng) >= 0.0f ? 2 : 3;
  Texel& texel = texel_[i];
  const uint8_t state = texel.state.load(std::memory_order_acquire);
  // The first slot holds the first side asked for; one empty or being written (0, 1) is read or
  // filled as it is; one that holds the other side sends the look-up to the second slot.
  if (state < 2 || state == side) return read_or_fill(texel, state, t, local, i, side, ng, rays);
  Texel& second = second_side(i);
  return read_or_fill(second, second.state.load(std::memory_order_acquire), t, local, i, side, ng, rays);
}

AtlasAnswer PhotonAtlas::read_or_fill(Texel& texel, uint8_t state, uint32_t t, uint32_t local, uint32_t i,
                                      uint8_t side, Vec3f ng, RayCounters& rays) const {
  if (state == side) return {texel.estimate, texel.direct, direct_samples_ > 0};
  const AtlasAnswer a = texel_value(t, local, i, side, ng, rays);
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

PhotonAtlas::Texel& PhotonAtlas::second_side(uint32_t i) const {
  std::atomic<Texel*>& slot = second_[i / kSecondSideBlock];
  Texel* block = slot.load(std::memory_order_acquire);
  if (!block) {
    std::unique_ptr<Texel[]> fresh(new Texel[kSecondSideBlock]);
    if (slot.compare_exchange_strong(block, fresh.get(), std::memory_order_acq_rel)) {
      block = fresh.release();
      second_blocks_.fetch_add(1, std::memory_order_relaxed);
    }  // else another thread's block, now in `block`
  }
  return block[i % kSecondSideBlock];
}

void PhotonAtlas::prefetch(uint32_t t, float b1, float b2) const {
  if (size_t(t) + 1 >= first_.size() || !(b1 >= 0.0f) || texels_on(t) == 0) return;
  __builtin_prefetch(&texel_[first_[t] + local_texel(t, Vec2f(b1, b2))]);
}

int PhotonAtlas::grid_n(uint32_t t) const {
  const uint32_t count = texels_on(t);
  if (rows_[t] > 0) return int(count / rows_[t]);
  return count <= 1 ? int(count) : int(std::lround(std::sqrt(double(count))));
}

PhotonAtlas::Strips PhotonAtlas::strips_of(uint32_t t) const {
  const auto& pos = scene_.positions();
  const auto& idx = scene_.indices();
  return strips_of(pos[idx[3 * t]], pos[idx[3 * t + 1]], pos[idx[3 * t + 2]]);
}

void PhotonAtlas::texel_geometry(uint32_t t, uint32_t local, Vec2f* centre, double* area_fraction) const {
  const int n = grid_n(t);
  if (rows_[t] == 0) {
    *centre = texel_centre(n, local);
    *area_fraction = 1.0 / double(texels_on(t));
    return;
  }
  const Strips strips = strips_of(t);
  *centre = texel_strip_centre(strips, n, rows_[t], local);
  const float cell = float(local / rows_[t]);
  *area_fraction = double(strip_area_fraction(strips, cell / float(n), (cell + 1.0f) / float(n))) / rows_[t];
}

uint32_t PhotonAtlas::local_texel(uint32_t t, Vec2f b) const {
  const int n = grid_n(t);
  return rows_[t] == 0 ? texel_index(n, b.x, b.y) : texel_strip_index(strips_of(t), n, rows_[t], b.x, b.y);
}

Vec2f PhotonAtlas::texel_centre_at(uint32_t t, Vec2f b) const {
  Vec2f centre;
  double fraction;
  texel_geometry(t, local_texel(t, b), &centre, &fraction);
  return centre;
}

AtlasAnswer PhotonAtlas::texel_value(uint32_t t, uint32_t local, uint32_t i, uint8_t side, Vec3f ng,
                                     RayCounters& rays) const {
  // A function of the triangle's vertices, the texel, the side and the seed only.
  Vec2f c;
  double area_fraction;
  texel_geometry(t, local, &c, &area_fraction);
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
  const double texel_area = 0.5 * double(length(cross(p1 - p0, p2 - p0))) * area_fraction;
  const double full = double(direct_samples_) * texel_area / (0.5 * double(texel_edge_) * texel_edge_);
  const int samples = int(std::clamp(std::ceil(full), 1.0, double(direct_samples_)));
  // Delta lights once each, exactly (exact_delta_lights); the samples for the others.
  const bool exact_delta = exact_delta_lights(scene_, samples);
  Rgb direct = exact_delta ? delta_lights_direct(scene_, centre, ns, ngs, Rgb(1.0f), rays) : Rgb(0.0f);
  if (scene_.has_light_to_sample(false, exact_delta)) {
    Rgb sum(0.0f);
    for (int s = 0; s < samples; ++s) {
      Sampler sampler(seed_, i, kDirectStream + side, uint32_t(s));
      // A light sample plus, for the environment, a cosine ray MIS-combined with it: light
      // samples are shared out by power and leave the sky few under a bright sun disk, and a
      // texel's noise is frozen into every gather ray that reads it (docs/integrators.md).
      sum += sample_direct_light_for_gather(scene_, centre, ns, ngs, Rgb(1.0f), sampler, rays,
                                            /*skip_environment=*/false, exact_delta);
    }
    direct += sum / float(samples);
  }
  a.direct = direct;
  a.has_direct = true;
  return a;
}

size_t PhotonAtlas::memory_bytes() const {
  const size_t blocks = second_side_block_count();
  return first_.capacity() * sizeof(uint32_t) + rows_.capacity() * sizeof(uint16_t) + texels_ * sizeof(Texel) +
         blocks * sizeof(std::atomic<Texel*>) + second_side_blocks() * kSecondSideBlock * sizeof(Texel);
}

size_t PhotonAtlas::filled_texels() const {
  size_t filled = 0;
  for (size_t i = 0; i < texels_; ++i) filled += texel_[i].state.load(std::memory_order_relaxed) >= 2 ? 1 : 0;
  const size_t blocks = second_side_block_count();
  for (size_t b = 0; b < blocks; ++b) {
    const Texel* block = second_[b].load(std::memory_order_relaxed);
    if (!block) continue;
    for (uint32_t k = 0; k < kSecondSideBlock; ++k)
      filled += block[k].state.load(std::memory_order_relaxed) >= 2 ? 1 : 0;
  }
  return filled;
}

}  // namespace nearfar
