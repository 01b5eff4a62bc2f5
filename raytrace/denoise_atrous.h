// The denoiser's building blocks shared by its stages: the per-pixel guides read from the
// film's AOVs, albedo demodulation, row-parallel loops and the edge-avoiding à-trous filter.
#pragma once

#include <thread>
#include <vector>

#include "raytrace/denoiser.h"
#include "raytrace/film.h"

namespace ph::raytrace::denoise {

// What the edge-stopping functions and the regression read of a pixel.
struct Guide {
  Vec3 n;                // world-space shading normal (unit, or 0 where nothing was hit)
  Color albedo;          // the first hit's albedo, mean over the pixel's samples
  float z = 0;           // view depth (m)
  float gx = 0, gy = 0;  // |∂z/∂x|, |∂z/∂y| on the pixel's own surface (m per pixel)
  float coverage = 0;    // fraction of the pixel's camera rays that hit a surface
  // Film::visibility smoothed (0..1), which Denoise fills in; 0, a constant column that the
  // regression's ridge leaves out, from MakeGuides.
  float visibility = 0;
  Color demod{1};  // the albedo divided out of the beauty (≥ kMinAlbedo per channel)
  bool hit = false;
};

// The guides of every pixel of the film (film.width × film.height, rows from the top).
std::vector<Guide> MakeGuides(const Film& film);

// Runs f(y) for every row y in [0, height), rows split into one contiguous block per thread.
// f must write only row y's outputs, so the result does not depend on `threads`.
template <typename F>
void ForRows(int height, int threads, const F& f) {
  auto block = [&](int t) {
    const int y0 = height * t / threads, y1 = height * (t + 1) / threads;
    for (int y = y0; y < y1; ++y)
      f(y);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(block, t);
  block(0);
  for (auto& th : pool)
    th.join();
}

// A demodulated estimate: the beauty divided by the guides' albedo, and the variance of the
// luminance of that quotient ((W/(m²·sr))², per pixel).
struct Demodulated {
  std::vector<Color> c;
  std::vector<float> var;
};

// Divides `beauty` and its per-channel variance `variance` by the guides' albedo; non-finite
// or negative input becomes 0.
Demodulated Demodulate(const std::vector<Guide>& guide, const std::vector<Color>& beauty,
                       const std::vector<Color>& variance, float variance_scale);

// Replaces d->var of the pixels with fewer than `below_spp` samples (film.sample_count, and
// at least 1) by the variance of the demodulated luminance over the 7×7 pixels about them
// that see the same surface (weights on normal, depth and albedo as the à-trous passes',
// none on luminance): where the light is locally flat it is the variance of one pixel's
// value, where it is not it overstates the noise, which only blurs more.
void EstimateVarianceSpatially(const Film& film, const std::vector<Guide>& guide, int below_spp,
                               const DenoiseOptions& o, int threads, Demodulated* d);

// The mean of `value` (one a pixel, of variance `variance`) over the (2 radius + 1)² pixels
// about each pixel, weighed by the à-trous passes' normal, depth and albedo weights and by
// exp(−(v_p − v_q)² / (k² (var_p + var_q))): a noisy feature smoothed along the surfaces and
// not across its own steps that its noise cannot explain (a cross-bilateral prefilter, in the
// manner of NFOR's feature prefiltering, Bitterli et al. 2016, §5.1).
std::vector<float> SmoothOnSurfaces(const Film& film, const std::vector<Guide>& guide,
                                    const std::vector<float>& value,
                                    const std::vector<float>& variance, float k, int radius,
                                    const DenoiseOptions& o, int threads);

// Scales down fireflies: pixels whose luminance stands more than k standard deviations above
// that of their 5×5 neighbourhood while their own noise could explain the step (it is less
// than 3 of their own standard deviations): one rare path in a few dozen samples. A true
// highlight stands out by many of its own deviations and stays.
void ClampFireflies(const Film& film, const std::vector<Guide>& guide, float k, int threads,
                    Demodulated* d);

// The à-trous passes of Schied et al. (2017) on a demodulated estimate, in place: `o.levels`
// passes; d->var follows the filtered values (their eq. 6).
void AtrousFilter(const Film& film, const std::vector<Guide>& guide, const DenoiseOptions& o,
                  int threads, Demodulated* d);

}  // namespace ph::raytrace::denoise
