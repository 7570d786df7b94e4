// Owen-scrambled Sobol sampling per pixel (Burley 2020, "Practical Hash-based Owen Scrambling").
//
// Every call of SobolSampler::get_1d / get_2d uses its own "dimension slot" d = 0, 1, 2, ...:
// the (0,2)-sequence of the first two Sobol dimensions (van der Corput and sobol_dim1) is
// evaluated at a shuffled index and Owen-scrambled, with seeds hashed from (seed, pixel, d).
// Padding the sequence this way (rather than using higher Sobol dimensions) keeps every 2D slot
// a (0,2)-sequence: within one pixel and slot, samples [0, 2^k) form a (0,k,2)-net (one sample in
// each elementary interval of area 2^-k) and, in 1D, are stratified in 2^k intervals. The index
// shuffle is a nested uniform scramble of the sample index, i.e. a permutation within aligned
// blocks of 2^k indices, so it preserves that property while decorrelating slots.
//
// Values are in [0,1) on the grid k 2^-24 (the top 24 bits, so at most 1 - 2^-24 =
// 0x1.fffffep-1f). Everything is a pure function of (seed, pixel_x, pixel_y, sample_index, d),
// so images do not depend on thread count or scheduling.
#pragma once

#include <cstdint>

#include "nearfar/math/rng.h"
#include "nearfar/math/vec.h"

namespace nearfar {

// The bits within each byte reversed, then the bytes swapped (one bswap for the last two of the
// five swap stages).
constexpr uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  return __builtin_bswap32(x);
}

// Sobol dimension 0 (the van der Corput sequence) as a 0.32 fixed-point fraction.
constexpr uint32_t sobol_dim0(uint32_t i) { return reverse_bits(i); }

// Sobol dimension 1 (primitive polynomial x + 1) as a 0.32 fixed-point fraction.
constexpr uint32_t sobol_dim1_bitwise(uint32_t i) {
  uint32_t v = 1u << 31, r = 0;
  for (; i; i >>= 1, v ^= v >> 1)
    if (i & 1) r ^= v;
  return r;
}
// The map is linear over GF(2), so it is the XOR of one table entry per byte of i (4 KB of
// tables instead of up to 32 loop iterations: the sampler's indices are scrambled, all 32 bits).
struct SobolDim1Tables { uint32_t t[4][256]; };
constexpr SobolDim1Tables make_sobol_dim1_tables() {
  SobolDim1Tables tables{};
  for (uint32_t b = 0; b < 4; ++b)
    for (uint32_t v = 0; v < 256; ++v) tables.t[b][v] = sobol_dim1_bitwise(v << (8 * b));
  return tables;
}
inline constexpr SobolDim1Tables kSobolDim1Tables = make_sobol_dim1_tables();
constexpr SobolDim1Tables make_sobol_dim1_rev_tables() {
  SobolDim1Tables tables{};
  for (uint32_t b = 0; b < 4; ++b)
    for (uint32_t v = 0; v < 256; ++v)
      tables.t[b][v] = reverse_bits(sobol_dim1_bitwise(reverse_bits(v << (8 * b))));
  return tables;
}
inline constexpr SobolDim1Tables kSobolDim1RevTables = make_sobol_dim1_rev_tables();
constexpr uint32_t sobol_dim1(uint32_t i) {
  const auto& t = kSobolDim1Tables.t;
  return t[0][i & 0xffu] ^ t[1][(i >> 8) & 0xffu] ^ t[2][(i >> 16) & 0xffu] ^ t[3][i >> 24];
}

// Laine-Karras hash: bit k of the result depends only on bits 0..k of x (and the seed), so on a
// bit-reversed fraction it is a random nested uniform (Owen) scramble. Burley's constants.
constexpr uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// Owen scramble of a 0.32 fixed-point fraction x: digit k is flipped by a hash of the seed and
// digits above it. A bijection that maps each aligned block of 2^k values onto an aligned block.
constexpr uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

// A 0.32 fixed-point fraction to a float in [0,1), exactly (top 24 bits).
constexpr float fixed_to_unit_float(uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; }

class SobolSampler {
 public:
  SobolSampler(uint64_t seed, uint32_t pixel_x, uint32_t pixel_y, uint32_t sample_index)
      : pixel_seed_(hash_combine(seed, pixel_x, pixel_y)), index_(sample_index),
        reversed_index_(reverse_bits(sample_index)) {}

  // The next slot as a 1D value in [0,1). Bit-identical to the definition
  // scrambled(sobol_dim0(i), h >> 32) with the shuffled index i = nested_uniform_scramble(index,
  // h): sobol_dim0(i) = rev(i) = k with k = LK(rev(index)), so the value is rev(LK(rev(k))).
  float get_1d() {
    const uint64_t h = next_slot();
    return dimension0(shuffled(h), h);
  }

  // The next slot as a 2D point in [0,1)^2. Bit-identical to scrambling sobol_dim0/1 of the
  // shuffled index i = rev(k), k = LK(rev(index)), with the reversal pairs cancelled:
  // x = rev(LK(rev(k))), y = rev(LK(D(k))) with D = rev o sobol_dim1 o rev (tabulated).
  Vec2f get_2d() {
    const uint64_t h = next_slot();
    const uint32_t k = shuffled(h);
    const auto& t = kSobolDim1RevTables.t;
    const uint32_t d = t[0][k & 0xffu] ^ t[1][(k >> 8) & 0xffu] ^ t[2][(k >> 16) & 0xffu] ^ t[3][k >> 24];
    return {dimension0(k, h),
            fixed_to_unit_float(reverse_bits(laine_karras_permutation(d, static_cast<uint32_t>(mix_bits(h)))))};
  }

  uint32_t dimension() const { return dimension_; }  // slots used so far
  uint32_t sample_index() const { return index_; }
  // Identifies (seed, pixel): equal for every sample of one pixel.
  uint64_t pixel_key() const { return pixel_seed_; }

 private:
  // Independent seeds per use: index shuffle = low 32 bits of the slot hash, dimension 0 = high
  // 32 bits, dimension 1 = low 32 bits of its re-mix.
  uint64_t next_slot() { return hash_combine(pixel_seed_, dimension_++); }
  // k = LK(rev(index)), the shuffled index reversed (i = rev(k)), for slot hash h.
  uint32_t shuffled(uint64_t h) const {
    return laine_karras_permutation(reversed_index_, static_cast<uint32_t>(h));
  }
  // The slot's dimension-0 value rev(LK(rev(k))) of the shuffled k, scrambled by h's high bits.
  static float dimension0(uint32_t k, uint64_t h) {
    const uint32_t x = laine_karras_permutation(reverse_bits(k), static_cast<uint32_t>(h >> 32));
    return fixed_to_unit_float(reverse_bits(x));
  }

  uint64_t pixel_seed_;
  uint32_t index_;
  uint32_t reversed_index_;  // reverse_bits(index_), the same in every slot
  uint32_t dimension_ = 0;
};

}  // namespace nearfar
