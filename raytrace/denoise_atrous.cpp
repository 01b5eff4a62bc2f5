// The guides, demodulation and à-trous passes of the variance-guided denoiser (Schied et al.
// 2017, eqs. 1–4, 6).
#include "raytrace/denoise_atrous.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ph::raytrace::denoise {
namespace {

// Albedo below this is not divided out: black surfaces carry no irradiance to recover.
constexpr float kMinAlbedo = 0.02f;
// The B3-spline taps of one axis (Dammertz et al. 2010).
constexpr float kTaps[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};
// Taps weighing less than e^-kMaxExponent are skipped.
constexpr float kMaxExponent = 16;

// Where MinusLogNear1 is accurate enough; below it, std::log.
constexpr float kSeriesMin = 0.9f;

// −log(c) for c in [0.9, 1] by its series in u = 1 − c: the normal weight c^σ_n without a
// call to pow (the terms dropped are below 2·10⁻⁶ per unit of σ_n).
float MinusLogNear1(float c) {
  const float u = 1 - c;
  return u * (1 + u * (0.5f + u * (1.0f / 3 + u * 0.25f)));
}

// The exponent of the à-trous weight of q about p for their normals, depths and albedos
// (q offset (dx, dy) pixels from p), or a value above kMaxExponent when q is to be skipped.
float GuideExponent(const Guide& gp, const Guide& gq, int dx, int dy, const DenoiseOptions& o) {
  if (gp.hit != gq.hit) return 2 * kMaxExponent;
  if (!gp.hit) return 0;
  float e = 0;
  const float cos_n = std::min(Dot(gp.n, gq.n), 1.0f);
  if (o.sigma_normal > 0) {
    if (cos_n <= 0) return 2 * kMaxExponent;
    e += o.sigma_normal * (cos_n >= kSeriesMin ? MinusLogNear1(cos_n) : -std::log(cos_n));
  }
  const float expected_dz = o.sigma_depth * (gp.gx * std::abs(dx) + gp.gy * std::abs(dy));
  e += std::abs(gp.z - gq.z) / (expected_dz + 1e-3f * gp.z + 1e-6f);
  e += MaxComponent(Abs(gp.albedo - gq.albedo)) / o.sigma_albedo;
  return e;
}

}  // namespace

void EstimateVarianceSpatially(const Film& film, const std::vector<Guide>& guide, int below_spp,
                               const DenoiseOptions& o, int threads, Demodulated* d) {
  if (below_spp <= 1 || film.sample_count.size() != guide.size()) return;
  const int w = film.width, h = film.height;
  std::vector<float> lum(guide.size());
  for (size_t i = 0; i < lum.size(); ++i)
    lum[i] = Luminance(d->c[i]);
  ForRows(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = film.Index(x, y);
      const float spp = film.sample_count[p];
      if (!(spp >= 1 && spp < static_cast<float>(below_spp))) continue;
      double sw = 0, s1 = 0, s2 = 0;
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const size_t q = film.Index(qx, qy);
          const float e = q == p ? 0 : GuideExponent(guide[p], guide[q], dx, dy, o);
          if (e > kMaxExponent) continue;
          const double k = std::exp(-e);
          sw += k;
          s1 += k * lum[q];
          s2 += k * lum[q] * lum[q];
        }
      }
      // The centre counts, so sw ≥ 1. A lone pixel keeps its own estimate.
      if (sw <= 1.5) continue;
      const double mean = s1 / sw;
      d->var[p] = static_cast<float>(std::max(0.0, s2 / sw - mean * mean));
    }
  });
}

std::vector<float> SmoothOnSurfaces(const Film& film, const std::vector<Guide>& guide,
                                    const std::vector<float>& value,
                                    const std::vector<float>& variance, float k, int radius,
                                    const DenoiseOptions& o, int threads) {
  PH_CHECK(value.size() == guide.size() && variance.size() == guide.size());
  const float k2 = k * k;
  const int w = film.width, h = film.height;
  std::vector<float> out(value.size());
  ForRows(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = film.Index(x, y);
      double sw = 0, s1 = 0;
      for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const size_t q = film.Index(qx, qy);
          if (q == p) {
            sw += 1;
            s1 += value[q];
            continue;
          }
          const float d = value[p] - value[q];
          const float e = GuideExponent(guide[p], guide[q], dx, dy, o) +
                          d * d / (k2 * (variance[p] + variance[q]) + 1e-12f);
          if (!(e <= kMaxExponent)) continue;
          const double wq = std::exp(-e);
          sw += wq;
          s1 += wq * value[q];
        }
      }
      out[p] = static_cast<float>(s1 / sw);  // the centre counts: sw ≥ 1
    }
  });
  return out;
}

void ClampFireflies(const Film& film, const std::vector<Guide>& guide, float k, int threads,
                    Demodulated* d) {
  const std::vector<Color> in = d->c;
  const std::vector<float>& var = d->var;
  std::vector<Color>* c = &d->c;
  const int w = film.width, h = film.height;
  ForRows(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = film.Index(x, y);
      double s = 0, s2 = 0;
      int n = 0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const size_t q = film.Index(qx, qy);
          if (guide[q].hit != guide[p].hit) continue;
          const double l = Luminance(in[q]);
          s += l;
          s2 += l * l;
          ++n;
        }
      }
      if (n < 4) continue;
      const float mean = static_cast<float>(s / n);
      const float sd = static_cast<float>(std::sqrt(std::max(0.0, s2 / n - s * s / n / n)));
      const float l = Luminance(in[p]), bound = mean + k * sd;
      if (l > bound && l - mean < 3 * std::sqrt(var[p])) (*c)[p] = in[p] * (bound / l);
    }
  });
}

std::vector<Guide> MakeGuides(const Film& film) {
  const int w = film.width, h = film.height;
  std::vector<Guide> g(film.beauty.size());
  for (size_t i = 0; i < g.size(); ++i) {
    g[i].hit = film.depth[i] > 0 || LengthSquared(film.normal[i]) > 0;
    g[i].n = film.normal[i];
    g[i].albedo = film.albedo[i];
    g[i].z = film.depth[i];
    // Samples that saw the background count as albedo 1 (nothing is divided out of them),
    // so a silhouette pixel's sky does not blow up by the object's small albedo.
    g[i].coverage = film.coverage.size() == g.size() ? film.coverage[i] : 1;
    g[i].demod =
        g[i].hit ? Max(film.albedo[i] + Color(1 - g[i].coverage), Color(kMinAlbedo)) : Color(1);
  }
  // The smaller one-sided difference: at a silhouette, the slope of the pixel's own side.
  auto slope = [&](size_t i, int x, int y, int dx, int dy) {
    float best = 1e30f;
    for (const int s : {-1, 1}) {
      const int qx = x + s * dx, qy = y + s * dy;
      if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
      const Guide& q = g[film.Index(qx, qy)];
      if (q.hit) best = std::min(best, std::abs(q.z - g[i].z));
    }
    return best < 1e30f ? best : 0.0f;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = film.Index(x, y);
      if (!g[i].hit) continue;
      g[i].gx = slope(i, x, y, 1, 0);
      g[i].gy = slope(i, x, y, 0, 1);
    }
  }
  return g;
}

Demodulated Demodulate(const std::vector<Guide>& guide, const std::vector<Color>& beauty,
                       const std::vector<Color>& variance, float variance_scale) {
  const size_t n = guide.size();
  PH_CHECK(beauty.size() == n && variance.size() == n);
  Demodulated d;
  d.c.resize(n);
  d.var.resize(n);
  const Color lw(0.2126f, 0.7152f, 0.0722f);
  for (size_t i = 0; i < n; ++i) {
    const Color& m = guide[i].demod;
    const Color v = IsFinite(variance[i]) ? variance[i] * variance_scale : Color(0);
    d.c[i] = IsFinite(beauty[i]) ? Max(beauty[i], Color(0)) / m : Color(0);
    d.var[i] = Dot(lw * lw, v / (m * m));
  }
  return d;
}

void AtrousFilter(const Film& film, const std::vector<Guide>& guide, const DenoiseOptions& o,
                  int threads, Demodulated* d) {
  const int w = film.width, h = film.height;
  const size_t n = guide.size();
  std::vector<Color>& c = d->c;
  std::vector<float>& var = d->var;

  std::vector<Color> c_next(n);
  std::vector<float> var_next(n);
  std::vector<float> lum(n);
  for (int level = 0; level < o.levels; ++level) {
    const int step = 1 << level;
    // The luminance the edge-stopping compares, blurred 3×3 so that the noise of one pixel
    // does not read as an edge (its deviation drops to 3/8 of the pixel's).
    ForRows(h, threads, [&](int y) {
      for (int x = 0; x < w; ++x) {
        const size_t p = film.Index(x, y);
        float sum = 0, wsum = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const size_t q = film.Index(qx, qy);
            if (guide[q].hit != guide[p].hit) continue;
            const float k = (dx == 0 ? 0.5f : 0.25f) * (dy == 0 ? 0.5f : 0.25f);
            sum += k * Luminance(c[q]);
            wsum += k;
          }
        }
        lum[p] = sum / wsum;
      }
    });
    constexpr float lum_sd_scale = 0.375f;  // √(Σ k²) of the 3×3 kernel
    ForRows(h, threads, [&](int y) {
      for (int x = 0; x < w; ++x) {
        const size_t p = film.Index(x, y);
        const Guide& gp = guide[p];
        const float lp = lum[p];
        // The noise level of the luminance: the variance blurred 3×3 (eq. 5's g_3×3).
        float gv = 0, gw = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const float k = (dx == 0 ? 0.5f : 0.25f) * (dy == 0 ? 0.5f : 0.25f);
            gv += k * var[film.Index(qx, qy)];
            gw += k;
          }
        }
        const float inv_l = 1 / (o.sigma_luminance * lum_sd_scale * std::sqrt(gv / gw) + 1e-10f);
        Color sum_c(0);
        float sum_w = 0, sum_v = 0;
        for (int dy = -2; dy <= 2; ++dy) {
          const int qy = y + dy * step;
          if (qy < 0 || qy >= h) continue;
          for (int dx = -2; dx <= 2; ++dx) {
            const int qx = x + dx * step;
            if (qx < 0 || qx >= w) continue;
            const size_t q = film.Index(qx, qy);
            const Guide& gq = guide[q];
            float weight = kTaps[dx + 2] * kTaps[dy + 2];
            if (q != p) {
              if (gp.hit != gq.hit) continue;
              // Eqs. 3, 4 and 5: depth, normal and luminance, plus an albedo term, as one
              // exponent.
              float e = std::abs(lp - lum[q]) * inv_l;
              if (gp.hit) {
                const float cos_n = std::min(Dot(gp.n, gq.n), 1.0f);
                if (o.sigma_normal > 0) {
                  if (cos_n <= 0) continue;
                  e += o.sigma_normal *
                       (cos_n >= kSeriesMin ? MinusLogNear1(cos_n) : -std::log(cos_n));
                }
                const float expected_dz =
                    o.sigma_depth * (gp.gx * std::abs(dx * step) + gp.gy * std::abs(dy * step));
                e += std::abs(gp.z - gq.z) / (expected_dz + 1e-3f * gp.z + 1e-6f);
                e += MaxComponent(Abs(gp.albedo - gq.albedo)) / o.sigma_albedo;
              }
              if (e > kMaxExponent) continue;
              weight *= std::exp(-e);
            }
            sum_w += weight;
            sum_c += weight * c[q];
            sum_v += weight * weight * var[q];
          }
        }
        // The centre tap always counts, so sum_w > 0. Eq. 6 carries the variance along.
        c_next[p] = sum_c / sum_w;
        var_next[p] = sum_v / (sum_w * sum_w);
      }
    });
    c.swap(c_next);
    var.swap(var_next);
  }
}

}  // namespace ph::raytrace::denoise
