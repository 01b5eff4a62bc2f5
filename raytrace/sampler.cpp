// The Sobol generator table behind the inline sampler (Burley, JCGT 2020, Listings 1–5).
#include "raytrace/sampler.h"

namespace ph::raytrace::sampler_internal {
namespace {

// Bit i of x moved to bit 31 - i.
constexpr uint32_t ReverseBitsSlow(uint32_t x) {
  uint32_t r = 0;
  for (int i = 0; i < 32; ++i) {
    if (x & (1u << i)) r |= 1u << (31 - i);
  }
  return r;
}

// The tables hold the columns' XORs bit-reversed: reversal is linear over XOR, so the XOR of
// reversed entries is the reversed Sobol point, and the sampler saves one reversal a 2-D draw.
constexpr ByteTables MakeSobol1ReversedTables() {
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
      t[byte][b] = ReverseBitsSlow(x);
    }
  }
  return t;
}

// Byte k of a reversed index is byte 3 − k of the index with its bits reversed.
constexpr ByteTables MakeSobol1OfReversedTables() {
  const ByteTables t = MakeSobol1ReversedTables();
  ByteTables r{};
  for (int byte = 0; byte < 4; ++byte) {
    for (uint32_t b = 0; b < 256; ++b) {
      r[byte][b] = t[3 - byte][ReverseBitsSlow(b) >> 24];
    }
  }
  return r;
}

}  // namespace

constexpr ByteTables kSobol1OfReversed = MakeSobol1OfReversedTables();

}  // namespace ph::raytrace::sampler_internal
