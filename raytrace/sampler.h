// A deterministic, well-stratified sampler: hash-based Owen-scrambled, shuffled Sobol points.
#pragma once

#include <cstdint>

#include "raytrace/vec.h"

namespace ph::raytrace {

// A 32-bit integer hash (a murmur3-style finaliser); the one source of pseudo-randomness.
uint32_t Hash32(uint32_t x);
uint32_t HashCombine(uint32_t seed, uint32_t v);

// Points of the first two Sobol dimensions, each pair of dimensions padded with its own index
// shuffle and Owen scramble (Burley, "Practical Hash-based Owen Scrambling", JCGT 2020). The
// state is per pixel sample; there is no global state, so any thread order gives the same
// numbers for the same (seed, frame, pixel, sample index, dimension). Dimensions from
// kStratifiedDimensions on (deep bounces, where stratification no longer shows) are hashed
// uniform numbers: a fifth of the cost.
class Sampler {
 public:
  Sampler(uint32_t seed, uint32_t frame) : seed_(HashCombine(Hash32(seed), frame)) {}

  // Starts sample `index` of pixel (px, py); the dimension counter goes back to 0.
  void StartPixelSample(int px, int py, uint32_t index) {
    pixel_seed_ =
        HashCombine(HashCombine(seed_, static_cast<uint32_t>(px)), static_cast<uint32_t>(py));
    index_ = index;
    dimension_ = 0;
  }

  // The next sample in [0, 1).
  float Get1D();
  // The next two dimensions as one stratified 2-D point in [0, 1)².
  Vec2 Get2D();

  uint32_t dimension() const { return dimension_; }
  // The camera (filter, lens) and the first two bounces get stratified dimensions.
  static constexpr uint32_t kStratifiedDimensions = 20;

 private:
  uint32_t seed_;
  uint32_t pixel_seed_ = 0;
  uint32_t index_ = 0;
  uint32_t dimension_ = 0;
};

}  // namespace ph::raytrace
