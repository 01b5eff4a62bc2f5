// The film: pixel reconstruction filters (importance-sampled) and the beauty + AOV buffers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "raytrace/vec.h"

namespace ph::raytrace {

struct FilterParams {
  enum class Kind { kBox, kGaussian, kBlackmanHarris };
  Kind kind = Kind::kBlackmanHarris;
  float radius_px = 1.5f;  // half-width of the support, pixels
  float sigma_px = 0.5f;   // Gaussian standard deviation, pixels
};

// A separable filter sampled exactly: each camera sample's offset from the pixel centre is
// drawn from the filter itself, so every sample has weight 1 and pixels stay independent
// (filter importance sampling, as in pbrt-v4 §8.8) — no splatting across tiles.
class Filter {
 public:
  explicit Filter(const FilterParams& params);  // ph::Error on a bad radius or sigma
  // Offset in pixels from the pixel centre for u in [0, 1)².
  Vec2 Sample(Vec2 u) const;
  float radius() const { return radius_; }

 private:
  float radius_;
  // The inverse CDF of the 1-D filter profile at kTable + 1 evenly spaced u, in [0, 1].
  static constexpr int kTable = 1024;
  std::vector<float> inverse_cdf_;
};

// One value a pixel per buffer, rows from the top. Beauty and albedo are linear RGB, the
// normal is the first hit's world-space shading normal, depth the view-axis distance (m,
// 0 where nothing was hit), ids the first hit's object and material (-1 for none).
// `variance` is the variance of each pixel's beauty estimate (the sample variance over the
// pixel's samples divided by their count, per channel, (W/(m²·sr))²) and `sample_count` the
// samples the pixel took (adaptive sampling varies it), `coverage` the fraction of them whose
// camera ray hit a surface (1 inside an object, 0 on the background). `denoised` is empty until a
// denoiser fills it (raytrace/denoiser.h); WriteExr then writes it as R, G, B and the raw beauty as
// raw.R/G/B. `visibility` is the mean over the pixel's samples of the first hit's light sample
// reaching its light unoccluded (1) or not (0: blocked, the light behind the surface, a
// specular hit, no hit): the direct-light visibility feature of Bitterli et al. 2016, §5.1,
// which explains shadow edges to the denoiser; written as visibility.Y.
struct Film {
  int width = 0, height = 0;
  std::vector<Color> beauty, albedo, normal;
  std::vector<float> depth, object_id, material_id;
  std::vector<Color> variance;
  std::vector<float> sample_count;
  std::vector<float> coverage;
  std::vector<float> visibility;
  std::vector<Color> denoised;
  // The means of each pixel's even- and odd-numbered samples: two independent half-sample
  // estimates of the beauty (linear RGB), for the denoiser's cross-validation (Bitterli et al.
  // 2016, §4). Render fills them (with one sample a pixel both hold the beauty); they stay
  // empty in a film made otherwise, and the denoiser then filters the beauty alone.
  std::vector<Color> beauty_even, beauty_odd;

  Film(int w, int h);
  size_t Index(int x, int y) const { return static_cast<size_t>(y) * width + x; }
};

}  // namespace ph::raytrace
