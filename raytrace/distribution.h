// Piecewise-constant 1-D and 2-D distributions for importance sampling tabulated functions.
#pragma once

#include <algorithm>
#include <vector>

#include "raytrace/vec.h"

namespace ph::raytrace {

// A distribution proportional to f ≥ 0 over [0, 1) in n equal bins (pbrt-v4 §A.4.2).
class Distribution1D {
 public:
  explicit Distribution1D(std::vector<float> f);

  // Maps u in [0, 1) to x in [0, 1); *pdf is the density at x, *bin the bin of x.
  // Inline: environment and mesh-light sampling call it up to three times a path vertex.
  float Sample(float u, float* pdf, int* bin = nullptr) const {
    const int n = size();
    // The last bin i with cdf[i] <= u: from the guide entry, step forward past bins ending
    // at or before u. One entry back, in case u * n rounded up to the next cutpoint.
    int i = guide_[std::clamp(static_cast<int>(u * n) - 1, 0, n - 1)];
    // The first step without a branch (i + 1 <= n always indexes the CDF): whether the guide
    // entry is the bin or one before it is a coin toss, and the loop's exit mispredicted about
    // once per environment sample under callgrind's branch simulation. The same bin.
    i += (i < n - 1) & (cdf_[i + 1] <= u);
    while (i < n - 1 && cdf_[i + 1] <= u)
      ++i;
    if (bin) *bin = i;
    const float width = cdf_[i + 1] - cdf_[i];
    float du = u - cdf_[i];
    if (width > 0) du /= width;
    if (pdf) *pdf = pdf_[i];
    // Multiplying by 1/n is exact when n is a power of two, and saves a division.
    const float x =
        pow2_ ? (static_cast<float>(i) + du) * inv_n_ : (static_cast<float>(i) + du) / n;
    return std::min(x, 0x1.fffffep-1f);
  }
  // Picks a bin with probability f_i / Σ f; *pmf is that probability.
  int SampleDiscrete(float u, float* pmf) const;
  // Inline: MIS and the folded environment pdfs read it up to three times a path vertex.
  float Pdf(float x) const { return pdf_[std::clamp(static_cast<int>(x * size()), 0, size() - 1)]; }
  float Integral() const { return integral_; }
  int size() const { return static_cast<int>(f_.size()); }

 private:
  std::vector<float> f_, cdf_;
  // f_i / ∫f (1 when f is all zero): the density in bin i, divided once here, not per sample.
  std::vector<float> pdf_;
  float inv_n_ = 1;
  bool pow2_ = false;  // n is a power of two, so x / n == x * inv_n_ exactly
  // guide_[k]: the first bin whose CDF interval reaches past k / n, so a lookup starts at
  // the right bin or a few before it (the cutpoint method of Chen & Asau 1974).
  std::vector<int> guide_;
  float integral_ = 0;
};

// A distribution over [0, 1)² proportional to a nx × ny table of f (rows along y).
class Distribution2D {
 public:
  Distribution2D(const std::vector<float>& f, int nx, int ny);
  Vec2 Sample(Vec2 u, float* pdf) const;
  float Pdf(Vec2 p) const;

 private:
  std::vector<Distribution1D> conditional_;
  Distribution1D marginal_;
};

}  // namespace ph::raytrace
