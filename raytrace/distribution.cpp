// Piecewise-constant distributions: CDF tables and their inversion.
#include "raytrace/distribution.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ph::raytrace {

Distribution1D::Distribution1D(std::vector<float> f) : f_(std::move(f)) {
  PH_CHECK(!f_.empty());
  const int n = size();
  cdf_.resize(n + 1);
  cdf_[0] = 0;
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    f_[i] = std::isfinite(f_[i]) ? std::max(f_[i], 0.0f) : 0.0f;
    acc += f_[i] / n;
    cdf_[i + 1] = static_cast<float>(acc);
  }
  integral_ = static_cast<float>(acc);
  if (integral_ == 0) {
    // An all-zero function samples uniformly rather than failing.
    for (int i = 0; i <= n; ++i)
      cdf_[i] = static_cast<float>(i) / n;
  } else {
    for (int i = 1; i <= n; ++i)
      cdf_[i] /= integral_;
  }
  cdf_[n] = 1;
  guide_.resize(n);
  int bin = 0;
  for (int k = 0; k < n; ++k) {
    const float start = static_cast<float>(k) / n;
    while (bin < n - 1 && cdf_[bin + 1] <= start)
      ++bin;
    guide_[k] = bin;
  }
  pdf_.resize(n);
  for (int i = 0; i < n; ++i)
    pdf_[i] = integral_ > 0 ? f_[i] / integral_ : 1.0f;
  pow2_ = (n & (n - 1)) == 0;
  inv_n_ = 1.0f / static_cast<float>(n);
}

int Distribution1D::SampleDiscrete(float u, float* pmf) const {
  int bin = 0;
  Sample(u, nullptr, &bin);
  if (pmf) *pmf = cdf_[bin + 1] - cdf_[bin];
  return bin;
}

namespace {

std::vector<float> Marginal(const std::vector<Distribution1D>& rows) {
  std::vector<float> m;
  m.reserve(rows.size());
  for (const auto& r : rows)
    m.push_back(r.Integral());
  return m;
}

std::vector<Distribution1D> Rows(const std::vector<float>& f, int nx, int ny) {
  PH_CHECK(static_cast<int>(f.size()) == nx * ny);
  std::vector<Distribution1D> rows;
  rows.reserve(ny);
  for (int y = 0; y < ny; ++y)
    rows.emplace_back(std::vector<float>(f.begin() + y * nx, f.begin() + (y + 1) * nx));
  return rows;
}

}  // namespace

Distribution2D::Distribution2D(const std::vector<float>& f, int nx, int ny)
    : conditional_(Rows(f, nx, ny)), marginal_(Marginal(conditional_)) {}

Vec2 Distribution2D::Sample(Vec2 u, float* pdf) const {
  float pdf_y, pdf_x;
  int row;
  const float y = marginal_.Sample(u.y, &pdf_y, &row);
  const float x = conditional_[row].Sample(u.x, &pdf_x);
  *pdf = pdf_x * pdf_y;
  return {x, y};
}

float Distribution2D::Pdf(Vec2 p) const {
  const int ny = static_cast<int>(conditional_.size());
  const int row = std::clamp(static_cast<int>(p.y * ny), 0, ny - 1);
  return marginal_.Pdf(p.y) * conditional_[row].Pdf(p.x);
}

}  // namespace ph::raytrace
