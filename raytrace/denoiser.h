// The film's denoiser: an edge-avoiding à-trous wavelet filter guided by the albedo, normal and
// depth AOVs and the per-pixel variance (SVGF without the temporal part), and, on films with
// half buffers, a feature regression and a cross-validated blend of the two (after NFOR).
#pragma once

#include <vector>

#include "raytrace/film.h"

namespace ph::raytrace {

// The filter of Schied et al., "Spatiotemporal Variance-Guided Filtering" (HPG 2017), §4.4:
// the beauty is divided by the albedo (so texture and the edges between materials are not
// blurred, only the irradiance), filtered by `levels` passes of a 5×5 B3-spline kernel with
// holes of 2^i pixels whose weights stop at changes of depth, normal, albedo and — relative
// to the noise the variance predicts — luminance (blurred 3×3 first, so that one pixel's
// noise is not taken for an edge), and multiplied by the albedo again. The defaults were
// chosen on tests/raytrace/denoise_benchmark.cpp's scene.
struct DenoiseOptions {
  int levels = 5;             // passes; the footprint is 1 + 4 (2^levels − 1) pixels wide
  float sigma_luminance = 4;  // σ_l: luminance steps, in standard deviations of the noise
  float sigma_normal = 64;    // σ_n: the weight is max(0, n_p·n_q)^σ_n
  float sigma_depth = 3;      // σ_z: depth steps, in units of the local depth gradient
  float sigma_albedo = 0.1f;  // albedo steps (largest channel difference) that weigh e^-1
  // Fireflies (see ClampFireflies in denoise_atrous.h) are scaled down to this many standard
  // deviations above their neighbourhood; 0 keeps them.
  float firefly_sigma = 2;
  // Pixels with fewer samples than this (but at least one) take the variance of their
  // luminance from a 7×7 neighbourhood on the same surface instead of from their own few
  // samples (Schied et al. 2017, §4.3: their estimate while a pixel's history is short); with
  // two samples a pixel's own variance is 0 as often as the samples happen to agree. 0 never.
  int spatial_variance_below_spp = 8;
  // The regression stage, when the film has its two half buffers (Film::beauty_even/odd):
  // each half is filtered alone, by the à-trous passes and by a first-order regression on the
  // features guided by them (raytrace/denoise_regression.h), and the two filters and the
  // half itself are blended per pixel with weights fitted against the other half
  // (cross-validation as in Bitterli et al. 2016, §4; see Blend in denoiser.cpp); the output
  // is the mean of the two halves' blends.
  bool regression = true;
  int regression_radius = 5;          // r: windows of (2r + 1)² pixels
  int regression_stride = 2;          // a window every this many pixels (1 .. r)
  float regression_bandwidth = 2;     // guide differences, in its standard deviations
  float regression_tolerance = 0.4f;  // guide differences relative to its luminance
  float regression_ridge = 1e-4f;     // λ, per unit of the summed weights
  int blend_radius = 16;              // s: the blend is fitted in windows of (2s + 1)² pixels
  // tolerance and blend_radius were 0.2 and 4, chosen on the denoise benchmark's scene; on the
  // 192×160 crop of the 1080p Für Elise frame 400 (out/denoise/hd9), 64 spp, the old values
  // each cost +5% and +11% corrected relMSE (+8% and +15% at 32 spp; a blend radius of 8 +3%,
  // 24 +1%): the blend's weights are fitted against a half of 32 spp, whose noise over 9×9
  // pixels made them noisy. The benchmark's own scene was not measured again.
  // The regression's visibility feature (Film::visibility, NFOR's fourth feature), smoothed
  // first along the surfaces over (2 visibility_radius + 1)² pixels, stopping at steps of
  // more than visibility_range standard deviations of its binomial noise (SmoothOnSurfaces in
  // denoise_atrous.h). The raw feature is the mean of the same samples as the beauty, so its
  // noise is the beauty's and the fit reproduces it (relMSE +28% on the denoise benchmark's
  // adaptive 0.10 film); smoothed over 5×5 it gives −3% (a 1024-spp feature −8%). A range of
  // a few deviations keeps that noise (+15% at 2): the steps it stops are those of features
  // nearly free of noise, such as synthetic or high-spp films. On the Für Elise crop above,
  // though, a range of 1 gave −4.5% at 64 spp, −4% at 32 and −2% on its adaptive film (target
  // 0.27) against 16 (2: −2%, −2%, −1%): it keeps the feature's steps at the gaps between the
  // keys and the hand's shadow edges. 1 here; the benchmark's films were not measured again.
  bool visibility_feature = true;
  int visibility_radius = 2;
  float visibility_range = 1;
  int threads = 0;  // 0: all cores; the result does not depend on it
};

// The à-trous parameters for films of a few samples a pixel (fewer than 8, e.g. the preview's
// 2): there the normal, depth and albedo AOVs are themselves the means of one or two samples
// (ragged at edges, the skin's bumps in the normal), so their edge-stopping is looser (σ_n 8,
// σ_z 6, σ_albedo 0.2) and the luminance's, whose variance is the spatial estimate, is
// σ_l 8. Chosen on frame 150 of the Für Elise preview against a 256-spp render of it.
DenoiseOptions FewSampleDenoiseOptions();

// Returns the denoised beauty (linear RGB, rows from the top, film.width × film.height).
// Reads film.beauty, variance, albedo, normal, depth, coverage, and the half buffers and
// visibility when present; pixels that saw nothing (depth 0 and a zero normal) are filtered only
// with each other. Throws ph::Error on bad options.
std::vector<Color> Denoise(const Film& film, const DenoiseOptions& options = {});

// Each pixel's relative error after denoising, for adaptive sampling driven by the denoiser
// (RenderOptions::adaptive_errors): the two half buffers are denoised as Denoise does, each
// with its own blend, and their disagreement, (X − Y)² / 4 of the luminance averaged over 3×3
// pixels, estimates the variance of the denoised mean (X + Y) / 2; the error is its square
// root over (the denoised luminance + dark_floor (W/(m²·sr))). It is large where the filters
// fall back to the raw pixels (silhouettes, contacts, shadow edges) and small where they
// smooth, unlike the beauty's own σ_mean. With cross_validated, the squared error is at least
// the cross-validation residual (each half's blend against the other half's raw pixels, less
// that half's variance, over 5×5 pixels), which also sees the filters' bias. film.width ×
// film.height values, rows from the top. Throws ph::Error without the half buffers or the
// regression stage, or on bad options.
std::vector<float> DenoisedRelativeErrors(const Film& film, const DenoiseOptions& options,
                                          float dark_floor, bool cross_validated = false);

}  // namespace ph::raytrace
