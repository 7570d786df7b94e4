#include "nearfar/math/sobol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "nearfar/math/rng.h"

namespace nearfar {
namespace {

uint32_t top_bits(uint32_t x, int bits) { return bits == 0 ? 0 : x >> (32 - bits); }

// True when the 2^k points are a (0,k,2)-net: exactly one point in every elementary interval
// [a 2^-i, (a+1) 2^-i) x [b 2^-(k-i), (b+1) 2^-(k-i)), i = 0..k. Coordinates are 0.32 fractions.
::testing::AssertionResult is_net(const std::vector<std::pair<uint32_t, uint32_t>>& pts, int k) {
  if (pts.size() != (size_t(1) << k)) return ::testing::AssertionFailure() << "wrong point count";
  for (int i = 0; i <= k; ++i) {
    std::vector<int> count(size_t(1) << k, 0);
    for (const auto& [x, y] : pts) {
      const uint32_t cell = (top_bits(x, i) << (k - i)) | top_bits(y, k - i);
      if (++count[cell] > 1)
        return ::testing::AssertionFailure() << "k = " << k << ": two points in a 2^-" << i
                                             << " x 2^-" << k - i << " interval";
    }
  }
  return ::testing::AssertionSuccess();
}

// 24-bit fractions back to 0.32 fixed point (exact for values from fixed_to_unit_float).
uint32_t to_fixed(float f) { return uint32_t(std::ldexp(double(f), 24)) << 8; }

TEST(Sobol, FirstValuesOfBothDimensions) {
  const double dim0[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  const double dim1[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};  // index order, not Gray
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_dim0(i) * 0x1p-32, dim0[i]) << i;
    EXPECT_EQ(sobol_dim1(i) * 0x1p-32, dim1[i]) << i;
  }
  static_assert(reverse_bits(1u) == 0x80000000u && reverse_bits(0x80000001u) == 0x80000001u);
  EXPECT_EQ(fixed_to_unit_float(0xffffffffu), 0x1.fffffep-1f);
  EXPECT_EQ(fixed_to_unit_float(0), 0.0f);
}

TEST(Sobol, UnscrambledPairIsAZeroTwoSequence) {
  for (int k = 4; k <= 8; ++k)
    for (uint32_t block : {0u, 1u, 5u, 1000u}) {  // any aligned block of 2^k points is a net
      std::vector<std::pair<uint32_t, uint32_t>> pts;
      for (uint32_t i = block << k; i < (block + 1) << k; ++i)
        pts.push_back({sobol_dim0(i), sobol_dim1(i)});
      EXPECT_TRUE(is_net(pts, k)) << "block " << block;
    }
}

TEST(Sobol, NestedUniformScrambleIsOwenScrambling) {
  Pcg32 rng(2, 2);
  for (int trial = 0; trial < 1000; ++trial) {
    const uint32_t seed = rng.next_u32(), x = rng.next_u32();
    const int k = int(rng.next_u32() % 32);
    // Flipping only digits below the top k leaves the top k output digits unchanged.
    const uint32_t low_mask = k == 0 ? 0xffffffffu : (0xffffffffu >> k);
    const uint32_t y = (x & ~low_mask) | (rng.next_u32() & low_mask);
    EXPECT_EQ(top_bits(nested_uniform_scramble(x, seed), k),
              top_bits(nested_uniform_scramble(y, seed), k));
  }
  // And it really scrambles: the first digit is flipped for about half the seeds.
  int flipped = 0;
  for (uint32_t s = 0; s < 1000; ++s) flipped += nested_uniform_scramble(0, mix_bits(s) >> 7) >> 31;
  EXPECT_GT(flipped, 400);
  EXPECT_LT(flipped, 600);
}

TEST(Sobol, ScrambledShuffledPairIsStratified) {
  Pcg32 rng(6, 6);
  for (int k = 4; k <= 8; ++k)
    for (int trial = 0; trial < 20; ++trial) {
      const uint32_t s_index = rng.next_u32(), s_x = rng.next_u32(), s_y = rng.next_u32();
      std::vector<std::pair<uint32_t, uint32_t>> pts;
      for (uint32_t i = 0; i < (1u << k); ++i) {
        const uint32_t j = nested_uniform_scramble(i, s_index);
        pts.push_back({nested_uniform_scramble(sobol_dim0(j), s_x),
                       nested_uniform_scramble(sobol_dim1(j), s_y)});
      }
      EXPECT_TRUE(is_net(pts, k));
    }
}

TEST(Sobol, SamplerIsStratifiedInEverySlot) {
  // Slots alternate 1D / 2D; in each, the first 2^k samples of a pixel are stratified.
  for (int k = 4; k <= 8; ++k)
    for (uint32_t px : {0u, 3u, 1919u}) {
      const int slots = 6;
      std::vector<std::vector<std::pair<uint32_t, uint32_t>>> pts(slots);
      for (uint32_t i = 0; i < (1u << k); ++i) {
        SobolSampler s(42, px, 7, i);
        for (int d = 0; d < slots; ++d) {
          if (d % 2 == 0) {
            const float f = s.get_1d();
            ASSERT_GE(f, 0.0f);
            ASSERT_LT(f, 1.0f);
            pts[d].push_back({to_fixed(f), 0});
          } else {
            const Vec2f p = s.get_2d();
            ASSERT_GE(p.x, 0.0f);
            ASSERT_LT(p.x, 1.0f);
            ASSERT_GE(p.y, 0.0f);
            ASSERT_LT(p.y, 1.0f);
            pts[d].push_back({to_fixed(p.x), to_fixed(p.y)});
          }
        }
        EXPECT_EQ(s.dimension(), uint32_t(slots));
      }
      for (int d = 0; d < slots; ++d) {
        if (d % 2 == 0) {  // 1D: one sample in each interval of length 2^-k
          std::vector<int> count(1u << k, 0);
          for (const auto& p : pts[d]) ++count[top_bits(p.first, k)];
          for (int c : count) EXPECT_EQ(c, 1) << "k " << k << " slot " << d;
        } else {
          EXPECT_TRUE(is_net(pts[d], k)) << "slot " << d << " pixel " << px;
        }
      }
    }
}

std::vector<float> draw(uint64_t seed, uint32_t x, uint32_t y, uint32_t index) {
  SobolSampler s(seed, x, y, index);
  std::vector<float> v;
  for (int d = 0; d < 8; ++d) {
    if (d % 3 == 0) {
      v.push_back(s.get_1d());
    } else {
      const Vec2f p = s.get_2d();
      v.push_back(p.x);
      v.push_back(p.y);
    }
  }
  return v;
}

TEST(Sobol, SamplerMatchesTheDefinition) {
  // get_1d / get_2d are the scrambled, shuffled (0,2)-sequence of the header's comment, written
  // with the reversal pairs cancelled: the same bits as the definition, slot by slot.
  Pcg32 rng(9, 9);
  for (int trial = 0; trial < 2000; ++trial) {
    const uint64_t seed = rng.next_u32();
    const uint32_t px = rng.next_u32() % 4096, py = rng.next_u32() % 4096;
    const uint32_t index = trial < 1000 ? uint32_t(trial) : rng.next_u32();
    SobolSampler s(seed, px, py, index);
    const uint64_t pixel = hash_combine(seed, px, py);
    for (uint32_t d = 0; d < 6; ++d) {
      const uint64_t h = hash_combine(pixel, d);
      const uint32_t i = nested_uniform_scramble(index, static_cast<uint32_t>(h));
      const uint32_t seed_x = static_cast<uint32_t>(h >> 32), seed_y = static_cast<uint32_t>(mix_bits(h));
      const float x = fixed_to_unit_float(nested_uniform_scramble(sobol_dim0(i), seed_x));
      if (d % 2 == 0) {
        ASSERT_EQ(s.get_1d(), x) << trial << " slot " << d;
      } else {
        const float y = fixed_to_unit_float(nested_uniform_scramble(sobol_dim1(i), seed_y));
        const Vec2f p = s.get_2d();
        ASSERT_EQ(p.x, x) << trial << " slot " << d;
        ASSERT_EQ(p.y, y) << trial << " slot " << d;
      }
    }
  }
  for (uint32_t x : {0u, 1u, 0x80000000u, 0x12345678u, 0xffffffffu})
    EXPECT_EQ(reverse_bits(x), [x] {
      uint32_t r = 0;
      for (int b = 0; b < 32; ++b) r |= ((x >> b) & 1u) << (31 - b);
      return r;
    }());
}

TEST(Sobol, DeterministicAndDecorrelated) {
  EXPECT_EQ(draw(42, 10, 20, 5), draw(42, 10, 20, 5));
  EXPECT_NE(draw(42, 10, 20, 5), draw(43, 10, 20, 5));
  EXPECT_NE(draw(42, 10, 20, 5), draw(42, 11, 20, 5));
  EXPECT_NE(draw(42, 10, 20, 5), draw(42, 20, 10, 5));
  EXPECT_NE(draw(42, 10, 20, 5), draw(42, 10, 20, 6));
  // Neighbouring pixels and successive slots are uncorrelated (sample correlation ~ 0).
  auto correlation = [](const std::function<std::pair<float, float>(uint32_t)>& pair) {
    const int n = 4096;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (uint32_t i = 0; i < uint32_t(n); ++i) {
      const auto [a, b] = pair(i);
      sx += a; sy += b; sxx += a * a; syy += b * b; sxy += a * b;
    }
    const double cov = sxy / n - sx / n * sy / n;
    return cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
  };
  EXPECT_LT(std::abs(correlation([](uint32_t i) {
              SobolSampler s(1, 5, 5, i);
              const Vec2f a = s.get_2d(), b = s.get_2d();
              return std::pair{a.x, b.x};
            })), 0.05);
  EXPECT_LT(std::abs(correlation([](uint32_t i) {
              SobolSampler s(1, 5, 5, i), t(1, 6, 5, i);
              return std::pair{s.get_2d().y, t.get_2d().y};
            })), 0.05);
  EXPECT_LT(std::abs(correlation([](uint32_t i) {
              SobolSampler s(1, 5, 5, i);
              return std::pair{s.get_1d(), s.get_1d()};
            })), 0.05);
}

}  // namespace
}  // namespace nearfar
