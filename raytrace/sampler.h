// A deterministic, well-stratified sampler: hash-based Owen-scrambled, shuffled Sobol points.
#pragma once

#include <array>
#include <cstdint>

#include "raytrace/vec.h"

namespace ph::raytrace {

// A 32-bit integer hash (a murmur3-style finaliser); the one source of pseudo-randomness.
inline uint32_t Hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

inline uint32_t HashCombine(uint32_t seed, uint32_t v) {
  return Hash32(seed ^ (v + 0x9e3779b9u + (seed << 6) + (seed >> 2)));
}

namespace sampler_internal {

// Sobol dimension 1 (polynomial x + 1) with its bits reversed, taking the index with its
// bits reversed, as four byte tables: the XOR of the generator matrix's columns for each
// byte, so a point costs four lookups, not 32 steps. Sobol1OfReversed(ReverseBits(i)) is
// ReverseBits(Sobol1(i)), the form the Owen scramble takes it in, and taking the index
// reversed lets Get2D look it up before (and beside) reversing the shuffled index. Defined
// in sampler.cpp, built at compile time.
using ByteTables = std::array<std::array<uint32_t, 256>, 4>;
extern const ByteTables kSobol1OfReversed;

inline uint32_t ReverseBits(uint32_t x) {
  // Reverse the bits within each byte, then the bytes with one bswap.
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  return __builtin_bswap32(x);
}

// Two reversals at once: the low and high halves of x reversed in place, i.e.
// (ReverseBits(hi) as the low half, ReverseBits(lo) as the high half) of ReverseBits64(x).
inline uint64_t ReverseBits64(uint64_t x) {
  x = ((x >> 1) & 0x5555555555555555u) | ((x & 0x5555555555555555u) << 1);
  x = ((x >> 2) & 0x3333333333333333u) | ((x & 0x3333333333333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0F0F0F0F0Fu) | ((x & 0x0F0F0F0F0F0F0F0Fu) << 4);
  return __builtin_bswap64(x);
}

// Laine–Karras style permutation with Vegdahl's improved constants: scrambles the bits of a
// bit-reversed integer so that each bit depends only on the bits below it (Owen's tree).
inline uint32_t LaineKarras(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

inline uint32_t NestedUniformScramble(uint32_t x, uint32_t seed) {
  return ReverseBits(LaineKarras(ReverseBits(x), seed));
}

inline uint32_t Sobol1OfReversed(uint32_t reversed_index) {
  return kSobol1OfReversed[0][reversed_index & 0xFF] ^
         kSobol1OfReversed[1][(reversed_index >> 8) & 0xFF] ^
         kSobol1OfReversed[2][(reversed_index >> 16) & 0xFF] ^
         kSobol1OfReversed[3][reversed_index >> 24];
}

inline float ToUnit(uint32_t x) {
  // 24 bits so the float is exactly representable and strictly below 1.
  return static_cast<float>(x >> 8) * 0x1p-24f;
}

}  // namespace sampler_internal

// Points of the first two Sobol dimensions, each pair of dimensions padded with its own index
// shuffle and Owen scramble (Burley, "Practical Hash-based Owen Scrambling", JCGT 2020). The
// state is per pixel sample; there is no global state, so any thread order gives the same
// numbers for the same (seed, frame, pixel, sample index, dimension). Dimensions from
// kStratifiedDimensions on (deep bounces, where stratification no longer shows) are hashed
// uniform numbers: a fifth of the cost. Everything is inline: the integrator draws about a
// dozen numbers per path vertex, and a call per number showed in the profile.
// The scramble seeds of a dimension depend on the pixel alone, not on the sample index, so
// they are hashed once per pixel (on first use) and reused by its other samples; the
// numbers are the same as hashing them every time.
class Sampler {
 public:
  Sampler(uint32_t seed, uint32_t frame) : seed_(HashCombine(Hash32(seed), frame)) {}

  // Starts sample `index` of pixel (px, py); the dimension counter goes back to 0.
  void StartPixelSample(int px, int py, uint32_t index) {
    // The pixel's seed is hashed only when the pixel changes (a pixel's samples come in a row).
    if (!has_pixel_ || px != px_ || py != py_) {
      const uint32_t pixel_seed =
          HashCombine(HashCombine(seed_, static_cast<uint32_t>(px)), static_cast<uint32_t>(py));
      // The cached seeds are functions of pixel_seed_ only: keep them while it stays the same.
      if (!has_pixel_ || pixel_seed != pixel_seed_) {
        pixel_seed_ = pixel_seed;
        cached_1d_ = cached_2d_ = 0;
      }
      has_pixel_ = true;
      px_ = px;
      py_ = py;
    }
    index_ = index;
    // Dimension 0 of Sobol is the index with its bits reversed; the shuffle of every dimension
    // starts from it.
    reversed_index_ = sampler_internal::ReverseBits(index_);
    index_seed_ = HashCombine(pixel_seed_, index_);
    dimension_ = 0;
  }

  // The next sample in [0, 1).
  float Get1D() {
    using namespace sampler_internal;
    const uint32_t d = dimension_++;
    if (d >= kStratifiedDimensions) return ToUnit(HashCombine(index_seed_, d));
    if (!(cached_1d_ >> d & 1u)) {
      const uint32_t dim_seed = HashCombine(pixel_seed_, d);
      seeds_[d].shuffle = dim_seed;
      seeds_[d].x_1d = Hash32(dim_seed ^ 0xa511e9b3u);
      cached_1d_ |= 1u << d;
    }
    // Dimension 0 of Sobol is the index with its bits reversed, so its Owen scramble
    // Reverse(LK(Reverse(Reverse(i)))) simplifies to Reverse(LK(i)).
    return ToUnit(ReverseBits(LaineKarras(Shuffled(seeds_[d].shuffle), seeds_[d].x_1d)));
  }

  // The next two dimensions as one stratified 2-D point in [0, 1)².
  Vec2 Get2D() {
    using namespace sampler_internal;
    const uint32_t d = dimension_;
    dimension_ += 2;
    if (d >= kStratifiedDimensions) {
      return {ToUnit(HashCombine(index_seed_, d)), ToUnit(HashCombine(index_seed_, d + 1))};
    }
    if (!(cached_2d_ >> d & 1u)) {
      const uint32_t dim_seed = HashCombine(pixel_seed_, d);
      seeds_[d].shuffle = dim_seed;
      seeds_[d].x_2d = Hash32(dim_seed ^ 0x63d83595u);
      seeds_[d].y_2d = Hash32(dim_seed ^ 0x9c5f1e2bu);
      cached_2d_ |= 1u << d;
    }
    const DimensionSeeds& s = seeds_[d];
    // shuffled = Shuffled(s.shuffle); the table reads its reversal, which comes first.
    const uint32_t reversed_shuffled = LaineKarras(reversed_index_, s.shuffle);
    const uint32_t shuffled = ReverseBits(reversed_shuffled);
    // x = ReverseBits(LK(shuffled, x_2d)) and, with the inner reversal in the table,
    // y = NestedUniformScramble(Sobol1(shuffled), y_2d) = ReverseBits(LK(ReverseBits(Sobol1(..)))),
    // both reversed by one 64-bit reversal.
    const uint64_t both = ReverseBits64(
        static_cast<uint64_t>(LaineKarras(shuffled, s.x_2d)) |
        static_cast<uint64_t>(LaineKarras(Sobol1OfReversed(reversed_shuffled), s.y_2d)) << 32);
    return {ToUnit(static_cast<uint32_t>(both >> 32)), ToUnit(static_cast<uint32_t>(both))};
  }

  // Passes over the next two dimensions as Get2D would, without computing the point: the
  // draws after it are the same as if it had been taken.
  void Skip2D() { dimension_ += 2; }
  // The same for one dimension (Get1D).
  void Skip1D() { ++dimension_; }

  uint32_t dimension() const { return dimension_; }
  // The camera (filter, lens) and the first two bounces get stratified dimensions.
  static constexpr uint32_t kStratifiedDimensions = 20;

 private:
  // A dimension's seeds: the index shuffle, and the scrambles of a 1-D or 2-D draw.
  struct DimensionSeeds {
    uint32_t shuffle, x_1d, x_2d, y_2d;
  };
  // The Owen-scrambled index of this sample for the dimension whose shuffle seed is `seed`:
  // NestedUniformScramble(index_, seed), with the index's reversal done once per sample.
  uint32_t Shuffled(uint32_t seed) const {
    using namespace sampler_internal;
    return ReverseBits(LaineKarras(reversed_index_, seed));
  }

  uint32_t seed_;
  uint32_t pixel_seed_ = 0;
  bool has_pixel_ = false;
  int px_ = 0, py_ = 0;  // the pixel pixel_seed_ was hashed from
  uint32_t index_ = 0;
  uint32_t reversed_index_ = 0;
  // HashCombine(pixel_seed_, index_), the seed of the hashed dimensions, once per sample.
  uint32_t index_seed_ = 0;
  uint32_t dimension_ = 0;
  // Bit d: seeds_[d] holds the seeds of a 1-D (2-D) draw at dimension d for this pixel.
  uint32_t cached_1d_ = 0, cached_2d_ = 0;
  std::array<DimensionSeeds, kStratifiedDimensions> seeds_{};
};

}  // namespace ph::raytrace
