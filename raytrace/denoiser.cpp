// The denoiser's stages put together: à-trous alone, or à-trous and regression on two half
// buffers with a per-pixel choice by cross-validation.
#include "raytrace/denoiser.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

#include "core/check.h"
#include "core/error.h"
#include "raytrace/denoise_atrous.h"
#include "raytrace/denoise_regression.h"

namespace ph::raytrace {
namespace {

using denoise::Demodulated;
using denoise::Guide;

// A separable box mean of radius r, clamped at the borders.
std::vector<float> BoxMean(const std::vector<float>& in, int w, int h, int r, int threads) {
  std::vector<float> tmp(in.size()), out(in.size());
  denoise::ForRows(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      double s = 0;
      const int x0 = std::max(0, x - r), x1 = std::min(w - 1, x + r);
      for (int qx = x0; qx <= x1; ++qx)
        s += in[static_cast<size_t>(y) * w + qx];
      tmp[static_cast<size_t>(y) * w + x] = static_cast<float>(s / (x1 - x0 + 1));
    }
  });
  denoise::ForRows(h, threads, [&](int y) {
    const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int qy = y0; qy <= y1; ++qy)
        s += tmp[static_cast<size_t>(qy) * w + x];
      out[static_cast<size_t>(y) * w + x] = static_cast<float>(s / (y1 - y0 + 1));
    }
  });
  return out;
}

constexpr int kCandidates = 3;  // à-trous, regression, the clamped half itself

// The candidates' outputs on each half (demodulated): [half][candidate][pixel].
using Candidates = std::array<std::array<std::vector<Color>, kCandidates>, 2>;

// Cross-validated blend (after Bitterli et al. 2016, §4): with the halves A and B independent,
// B is an unbiased target for any filter F of A alone. In the window of (2s + 1)² pixels about
// each pixel the affine blend F₀(A) + Σₖ αₖ (Fₖ(A) − F₀(A)) that best fits B in least squares
// (channels stacked, each term divided by L² + 0.01 as the relative MSE weighs it) gives α;
// the same with the halves swapped gives α'; the output is the mean of the two blends.
std::vector<Color> Blend(const Film& film, const std::vector<Guide>& guide,
                         const std::array<const std::vector<Color>*, 2>& input, const Candidates& f,
                         const DenoiseOptions& o, int threads,
                         std::array<std::vector<Color>, 2>* halves) {
  constexpr int kD = kCandidates - 1;
  const size_t n = guide.size();
  std::array<std::vector<Color>, 2> blended;
  for (int h = 0; h < 2; ++h) {
    const std::vector<Color>& target = *input[1 - h];
    // The products of the normal equations, per pixel, then their window means.
    std::vector<std::vector<float>> g(kD * kD + kD, std::vector<float>(n));
    for (size_t i = 0; i < n; ++i) {
      const Color& m = guide[i].demod;
      const Color base = f[h][0][i] * m;
      const Color y = IsFinite(target[i]) ? target[i] - base : Color(0);
      const float l = Luminance(0.5f * (f[0][0][i] + f[1][0][i]) * m);
      const float wgt = 1 / (l * l + 0.01f);
      std::array<Color, kD> d;
      for (int k = 0; k < kD; ++k)
        d[k] = f[h][k + 1][i] * m - base;
      for (int j = 0; j < kD; ++j) {
        for (int k = 0; k < kD; ++k)
          g[j * kD + k][i] = wgt * Dot(d[j], d[k]);
        g[kD * kD + j][i] = wgt * Dot(d[j], y);
      }
    }
    for (auto& map : g)
      map = BoxMean(map, film.width, film.height, o.blend_radius, threads);
    blended[h].resize(n);
    denoise::ForRows(film.height, threads, [&](int y) {
      for (size_t i = film.Index(0, y); i < film.Index(0, y + 1); ++i) {
        Eigen::Matrix<double, kD, kD> a;
        Eigen::Matrix<double, kD, 1> b;
        for (int j = 0; j < kD; ++j) {
          for (int k = 0; k < kD; ++k)
            a(j, k) = g[j * kD + k][i];
          b[j] = g[kD * kD + j][i];
        }
        // A small ridge: candidates that agree leave α undetermined, and then F₀ stands.
        a.diagonal().array() += 1e-3 * a.trace() / kD + 1e-20;
        Eigen::Matrix<double, kD, 1> alpha = a.ldlt().solve(b);
        if (!alpha.allFinite()) alpha.setZero();
        // A convex blend: where the candidates nearly agree, α is mostly B's noise, and an
        // extrapolation would amplify it.
        alpha = alpha.cwiseMax(0.0).cwiseMin(1.0);
        Color c = f[h][0][i];
        for (int k = 0; k < kD; ++k)
          c += static_cast<float>(alpha[k]) * (f[h][k + 1][i] - f[h][0][i]);
        blended[h][i] = c;
      }
    });
  }
  std::vector<Color> out(n);
  for (size_t i = 0; i < n; ++i) {
    const Color c = 0.5f * (blended[0][i] + blended[1][i]) * guide[i].demod;
    out[i] = IsFinite(c) ? Max(c, Color(0)) : Color(0);
  }
  if (halves) {
    for (int h = 0; h < 2; ++h) {
      (*halves)[h].resize(n);
      for (size_t i = 0; i < n; ++i) {
        const Color c = blended[h][i] * guide[i].demod;
        (*halves)[h][i] = IsFinite(c) ? c : Color(0);
      }
    }
  }
  return out;
}

std::vector<Color> DenoiseHalves(const Film& film, const std::vector<Guide>& guide,
                                 const DenoiseOptions& o, int threads,
                                 std::array<std::vector<Color>, 2>* halves = nullptr) {
  const std::array<const std::vector<Color>*, 2> input = {&film.beauty_even, &film.beauty_odd};
  Candidates f;
  for (int h = 0; h < 2; ++h) {
    // A half has half the samples: twice the variance of the full pixel's mean.
    Demodulated d = denoise::Demodulate(guide, *input[h], film.variance, 2);
    if (o.firefly_sigma > 0) denoise::ClampFireflies(film, guide, o.firefly_sigma, threads, &d);
    // After the clamp, which needs the pixel's own spread. A half has half of each pixel's
    // samples.
    denoise::EstimateVarianceSpatially(film, guide, 2 * o.spatial_variance_below_spp, o, threads,
                                       &d);
    f[h][2] = d.c;
    denoise::AtrousFilter(film, guide, o, threads, &d);
    f[h][1] = denoise::RegressionFilter(film, guide, f[h][2], d, o, threads);
    f[h][0] = std::move(d.c);
  }
  return Blend(film, guide, input, f, o, threads, halves);
}

void Validate(const DenoiseOptions& o) {
  if (!(o.levels >= 0 && o.levels <= 12 && o.sigma_luminance > 0 && o.sigma_normal >= 0 &&
        o.sigma_depth > 0 && o.sigma_albedo > 0 && o.threads >= 0 &&
        o.spatial_variance_below_spp >= 0)) {
    throw Error(
        "denoise: levels must lie in [0, 12], the sigmas must be positive, the spatial "
        "variance's spp bound not negative");
  }
  if (!(o.regression_radius >= 1 && o.regression_radius <= 16 && o.regression_stride >= 1 &&
        o.regression_stride <= o.regression_radius && o.regression_bandwidth > 0 &&
        o.regression_tolerance >= 0 && o.regression_ridge > 0 && o.blend_radius >= 0 &&
        o.visibility_radius >= 0 && o.visibility_radius <= 16 && o.visibility_range > 0)) {
    throw Error(
        "denoise: the regression needs a radius in [1, 16], a stride in [1, radius], a positive "
        "bandwidth and ridge, a non-negative tolerance and blend radius, a visibility radius in "
        "[0, 16] and a positive visibility range");
  }
}

// The guides of the half-buffer path: MakeGuides's, with the visibility feature.
std::vector<Guide> HalfGuides(const Film& film, const DenoiseOptions& o, int threads) {
  const size_t n = film.beauty.size();
  std::vector<Guide> guide = denoise::MakeGuides(film);
  std::vector<float> visibility(n, 0);
  if (o.visibility_feature && film.visibility.size() == n) {
    // The variance of the mean of n binary samples under a uniform prior on the fraction
    // (the posterior's, so that n agreeing samples do not read as exact); a film without
    // sample counts is taken as exact.
    std::vector<float> v(n), var(n, 0);
    for (size_t i = 0; i < n; ++i) {
      v[i] = std::isfinite(film.visibility[i]) ? std::clamp(film.visibility[i], 0.0f, 1.0f) : 0;
      const float s = film.sample_count.size() == n ? film.sample_count[i] : 0;
      if (!(s > 0 && s < 1e30f)) continue;
      const float m = (v[i] * s + 1) / (s + 2);
      var[i] = m * (1 - m) / (s + 3);
    }
    visibility = denoise::SmoothOnSurfaces(film, guide, v, var, o.visibility_range,
                                           o.visibility_radius, o, threads);
  }
  for (size_t i = 0; i < n; ++i)
    guide[i].visibility = visibility[i];
  return guide;
}

int Threads(const Film& film, const DenoiseOptions& o) {
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(threads, 1, std::max(1, film.height));
}

}  // namespace

DenoiseOptions FewSampleDenoiseOptions() {
  DenoiseOptions o;
  o.sigma_luminance = 8;
  o.sigma_normal = 8;
  o.sigma_depth = 6;
  o.sigma_albedo = 0.2f;
  return o;
}

std::vector<Color> Denoise(const Film& film, const DenoiseOptions& o) {
  Validate(o);
  const size_t n = film.beauty.size();
  PH_CHECK(film.variance.size() == n && film.albedo.size() == n && film.depth.size() == n);
  const int threads = Threads(film, o);
  if (o.regression && film.beauty_even.size() == n && film.beauty_odd.size() == n)
    return DenoiseHalves(film, HalfGuides(film, o, threads), o, threads);
  const std::vector<Guide> guide = denoise::MakeGuides(film);
  Demodulated d = denoise::Demodulate(guide, film.beauty, film.variance, 1);
  if (o.firefly_sigma > 0) denoise::ClampFireflies(film, guide, o.firefly_sigma, threads, &d);
  denoise::EstimateVarianceSpatially(film, guide, o.spatial_variance_below_spp, o, threads, &d);
  denoise::AtrousFilter(film, guide, o, threads, &d);
  std::vector<Color> out(n);
  for (size_t i = 0; i < n; ++i)
    out[i] = d.c[i] * guide[i].demod;
  return out;
}

std::vector<float> DenoisedRelativeErrors(const Film& film, const DenoiseOptions& o,
                                          float dark_floor, bool cross_validated) {
  Validate(o);
  const size_t n = film.beauty.size();
  if (!(o.regression && film.beauty_even.size() == n && film.beauty_odd.size() == n) ||
      !(dark_floor >= 0)) {
    throw Error(
        "denoise: the denoised error needs the regression stage, the film's half buffers and a "
        "non-negative dark floor");
  }
  PH_CHECK(film.variance.size() == n && film.albedo.size() == n && film.depth.size() == n);
  const int threads = Threads(film, o);
  std::array<std::vector<Color>, 2> halves;
  const std::vector<Color> out =
      DenoiseHalves(film, HalfGuides(film, o, threads), o, threads, &halves);
  // The variance of the luminance of the mean of two independent estimates X, Y is
  // E[(X − Y)²] / 4, per channel weighted by the squared Rec.709 weights.
  const Color w(0.2126f, 0.7152f, 0.0722f);
  std::vector<float> var(n);
  for (size_t i = 0; i < n; ++i) {
    const Color d = halves[0][i] - halves[1][i];
    var[i] = Dot(w * w, d * d) / 4;
  }
  var = BoxMean(var, film.width, film.height, 1, threads);
  if (cross_validated) {
    // With A, B independent, E[(F(A) − B)²] = E[(F(A) − μ)²] + Var B, and a half's variance
    // is twice the full mean's (the variance AOV): the residual less it estimates F(A)'s
    // squared error, bias included (Bitterli et al. 2016, §4), noisily, hence the 5×5 mean.
    std::vector<float> cv(n);
    for (size_t i = 0; i < n; ++i) {
      const Color da = halves[0][i] - film.beauty_odd[i], db = halves[1][i] - film.beauty_even[i];
      const Color r = 0.5f * (da * da + db * db) - 2.0f * film.variance[i];
      const float v = Dot(w * w, r);
      cv[i] = std::isfinite(v) ? v : 0.0f;
    }
    cv = BoxMean(cv, film.width, film.height, 2, threads);
    for (size_t i = 0; i < n; ++i)
      var[i] = std::max(var[i], cv[i]);
  }
  std::vector<float> e(n);
  for (size_t i = 0; i < n; ++i) {
    const float r = std::sqrt(std::max(var[i], 0.0f)) / (Luminance(out[i]) + dark_floor);
    e[i] = std::isfinite(r) ? r : 0.0f;
  }
  return e;
}

}  // namespace ph::raytrace
