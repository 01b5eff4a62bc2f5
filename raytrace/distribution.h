// Piecewise-constant 1-D and 2-D distributions for importance sampling tabulated functions.
#pragma once

#include <vector>

#include "raytrace/vec.h"

namespace ph::raytrace {

// A distribution proportional to f ≥ 0 over [0, 1) in n equal bins (pbrt-v4 §A.4.2).
class Distribution1D {
 public:
  explicit Distribution1D(std::vector<float> f);

  // Maps u in [0, 1) to x in [0, 1); *pdf is the density at x, *bin the bin of x.
  float Sample(float u, float* pdf, int* bin = nullptr) const;
  // Picks a bin with probability f_i / Σ f; *pmf is that probability.
  int SampleDiscrete(float u, float* pmf) const;
  float Pdf(float x) const;
  float Integral() const { return integral_; }
  int size() const { return static_cast<int>(f_.size()); }

 private:
  std::vector<float> f_, cdf_;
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
