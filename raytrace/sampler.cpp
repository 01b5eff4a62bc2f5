// Owen-scrambled Sobol sampling after Burley (JCGT 2020), Listings 1–5.
#include "raytrace/sampler.h"

#include <array>

namespace ph::raytrace {
namespace {

uint32_t ReverseBits(uint32_t x) {
  // Reverse the bits within each byte, then the bytes with one bswap.
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  return __builtin_bswap32(x);
}

// Laine–Karras style permutation with Vegdahl's improved constants: scrambles the bits of a
// bit-reversed integer so that each bit depends only on the bits below it (Owen's tree).
uint32_t LaineKarras(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

uint32_t NestedUniformScramble(uint32_t x, uint32_t seed) {
  return ReverseBits(LaineKarras(ReverseBits(x), seed));
}

// Sobol dimension 1 (polynomial x + 1) as four byte tables: the XOR of the generator
// matrix's columns for each byte of the index, so a point costs four lookups, not 32 steps.
using ByteTables = std::array<std::array<uint32_t, 256>, 4>;

constexpr ByteTables MakeSobol1Tables() {
  std::array<uint32_t, 32> column{};
  uint32_t v = 0x80000000u;
  for (int bit = 0; bit < 32; ++bit) {
    column[bit] = v;
    v ^= v >> 1;
  }
  ByteTables t{};
  for (int byte = 0; byte < 4; ++byte) {
    for (uint32_t b = 0; b < 256; ++b) {
      uint32_t x = 0;
      for (int i = 0; i < 8; ++i) {
        if (b & (1u << i)) x ^= column[8 * byte + i];
      }
      t[byte][b] = x;
    }
  }
  return t;
}

constexpr ByteTables kSobol1 = MakeSobol1Tables();

uint32_t Sobol1(uint32_t index) {
  return kSobol1[0][index & 0xFF] ^ kSobol1[1][(index >> 8) & 0xFF] ^
         kSobol1[2][(index >> 16) & 0xFF] ^ kSobol1[3][index >> 24];
}

float ToUnit(uint32_t x) {
  // 24 bits so the float is exactly representable and strictly below 1.
  return static_cast<float>(x >> 8) * 0x1p-24f;
}

}  // namespace

uint32_t Hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

uint32_t HashCombine(uint32_t seed, uint32_t v) {
  return Hash32(seed ^ (v + 0x9e3779b9u + (seed << 6) + (seed >> 2)));
}

// Dimension 0 of Sobol is the index with its bits reversed, so its Owen scramble
// Reverse(LK(Reverse(Reverse(i)))) simplifies to Reverse(LK(i)).
float Sampler::Get1D() {
  if (dimension_ >= kStratifiedDimensions) {
    return ToUnit(HashCombine(HashCombine(pixel_seed_, index_), dimension_++));
  }
  const uint32_t dim_seed = HashCombine(pixel_seed_, dimension_++);
  const uint32_t shuffled = NestedUniformScramble(index_, dim_seed);
  return ToUnit(ReverseBits(LaineKarras(shuffled, Hash32(dim_seed ^ 0xa511e9b3u))));
}

Vec2 Sampler::Get2D() {
  if (dimension_ >= kStratifiedDimensions) {
    const uint32_t h = HashCombine(pixel_seed_, index_);
    const uint32_t d = dimension_;
    dimension_ += 2;
    return {ToUnit(HashCombine(h, d)), ToUnit(HashCombine(h, d + 1))};
  }
  const uint32_t dim_seed = HashCombine(pixel_seed_, dimension_);
  dimension_ += 2;
  const uint32_t shuffled = NestedUniformScramble(index_, dim_seed);
  const float x = ToUnit(ReverseBits(LaineKarras(shuffled, Hash32(dim_seed ^ 0x63d83595u))));
  const float y = ToUnit(NestedUniformScramble(Sobol1(shuffled), Hash32(dim_seed ^ 0x9c5f1e2bu)));
  return {x, y};
}

}  // namespace ph::raytrace
