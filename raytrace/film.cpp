// Filter tables and film allocation.
#include "raytrace/film.h"

#include <cmath>

#include "core/error.h"
#include "raytrace/distribution.h"

namespace ph::raytrace {
namespace {

std::vector<float> Tabulate(const FilterParams& p) {
  constexpr int kBins = 256;
  std::vector<float> f(kBins);
  for (int i = 0; i < kBins; ++i) {
    const float x = ((i + 0.5f) / kBins * 2 - 1) * p.radius_px;
    switch (p.kind) {
      case FilterParams::Kind::kBox:
        f[i] = 1;
        break;
      case FilterParams::Kind::kGaussian: {
        const float s2 = 2 * p.sigma_px * p.sigma_px;
        f[i] = std::max(0.0f, std::exp(-x * x / s2) - std::exp(-p.radius_px * p.radius_px / s2));
        break;
      }
      case FilterParams::Kind::kBlackmanHarris: {
        // Four-term Blackman–Harris window over [−r, r] (Harris 1978).
        const float t = (x / p.radius_px + 1) / 2;
        const float w = 2 * kPi * t;
        f[i] = std::max(0.0f, 0.35875f - 0.48829f * std::cos(w) + 0.14128f * std::cos(2 * w) -
                                  0.01168f * std::cos(3 * w));
        break;
      }
    }
  }
  return f;
}

}  // namespace

Filter::Filter(const FilterParams& params) : radius_(params.radius_px) {
  if (!(params.radius_px > 0 && params.radius_px <= 8)) {
    throw Error("filter: the radius must lie in (0, 8] pixels");
  }
  if (params.kind == FilterParams::Kind::kGaussian && !(params.sigma_px > 0)) {
    throw Error("filter: the Gaussian sigma must be positive");
  }
  // Invert the profile's CDF once; sampling is then a table lookup per axis.
  const Distribution1D profile(Tabulate(params));
  inverse_cdf_.resize(kTable + 1);
  for (int i = 0; i <= kTable; ++i) {
    inverse_cdf_[i] =
        profile.Sample(std::min(static_cast<float>(i) / kTable, 0x1.fffffep-1f), nullptr);
  }
}

Vec2 Filter::Sample(Vec2 u) const {
  auto invert = [&](float v) {
    const float x = v * kTable;
    const int i = std::min(static_cast<int>(x), kTable - 1);
    const float t = x - i;
    return (1 - t) * inverse_cdf_[i] + t * inverse_cdf_[i + 1];
  };
  return {(2 * invert(u.x) - 1) * radius_, (2 * invert(u.y) - 1) * radius_};
}

Film::Film(int w, int h) : width(w), height(h) {
  const size_t n = static_cast<size_t>(w) * h;
  beauty.assign(n, Color(0));
  albedo.assign(n, Color(0));
  normal.assign(n, Color(0));
  depth.assign(n, 0);
  object_id.assign(n, -1);
  material_id.assign(n, -1);
  variance.assign(n, Color(0));
  sample_count.assign(n, 0);
  coverage.assign(n, 0);
  visibility.assign(n, 0);
}

}  // namespace ph::raytrace
