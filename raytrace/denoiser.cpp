// The à-trous passes of the variance-guided denoiser (Schied et al. 2017, eqs. 1–4, 6).
#include "raytrace/denoiser.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/check.h"
#include "core/error.h"

namespace ph::raytrace {
namespace {

// The B3-spline taps of one axis (Dammertz et al. 2010).
constexpr float kTaps[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};
// Albedo below this is not divided out: black surfaces carry no irradiance to recover.
constexpr float kMinAlbedo = 0.02f;
// Taps weighing less than e^-kMaxExponent are skipped.
constexpr float kMaxExponent = 16;

// What the edge-stopping functions read of a pixel.
struct Guide {
  Vec3 n;
  Color albedo;
  float z = 0;
  float gx = 0, gy = 0;  // |∂z/∂x|, |∂z/∂y| on the pixel's own surface (m per pixel)
  bool hit = false;
};

// Runs f(y) for every row, rows split into one contiguous block per thread.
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

std::vector<Guide> MakeGuides(const Film& film) {
  const int w = film.width, h = film.height;
  std::vector<Guide> g(film.beauty.size());
  for (size_t i = 0; i < g.size(); ++i) {
    g[i].hit = film.depth[i] > 0 || LengthSquared(film.normal[i]) > 0;
    g[i].n = film.normal[i];
    g[i].albedo = film.albedo[i];
    g[i].z = film.depth[i];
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

// Where MinusLogNear1 is accurate enough; below it, std::log.
constexpr float kSeriesMin = 0.9f;

// −log(c) for c in [0.9, 1] by its series in u = 1 − c: the normal weight c^σ_n without a
// call to pow (the terms dropped are below 2·10⁻⁶ per unit of σ_n).
float MinusLogNear1(float c) {
  const float u = 1 - c;
  return u * (1 + u * (0.5f + u * (1.0f / 3 + u * 0.25f)));
}

// Scales down fireflies: pixels whose luminance stands more than k standard deviations above
// that of their 5×5 neighbourhood while their own noise could explain the step (it is less
// than 3 of their own standard deviations): one rare path in a few dozen samples. A true
// highlight stands out by many of its own deviations and stays.
void ClampFireflies(const Film& film, const std::vector<Guide>& guide, float k,
                    const std::vector<float>& var, std::vector<Color>* c) {
  const std::vector<Color> in = *c;
  const int w = film.width, h = film.height;
  for (int y = 0; y < h; ++y) {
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
  }
}

}  // namespace

std::vector<Color> Denoise(const Film& film, const DenoiseOptions& o) {
  if (!(o.levels >= 0 && o.levels <= 12 && o.sigma_luminance > 0 && o.sigma_normal >= 0 &&
        o.sigma_depth > 0 && o.sigma_albedo > 0 && o.threads >= 0)) {
    throw Error("denoise: levels must lie in [0, 12], the sigmas must be positive");
  }
  const int w = film.width, h = film.height;
  const size_t n = film.beauty.size();
  PH_CHECK(film.variance.size() == n && film.albedo.size() == n && film.depth.size() == n);
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, h));

  // Demodulate: divide the albedo out of the beauty and of its variance.
  const std::vector<Guide> guide = MakeGuides(film);
  std::vector<Color> demod(n), c(n), c_next(n);
  std::vector<float> var(n), var_next(n);
  const Color lw(0.2126f, 0.7152f, 0.0722f);
  for (size_t i = 0; i < n; ++i) {
    // Samples that saw the background count as albedo 1 (nothing is divided out of them),
    // so a silhouette pixel's sky does not blow up by the object's small albedo.
    const float missed = film.coverage.size() == n ? 1 - film.coverage[i] : 0;
    demod[i] = guide[i].hit ? Max(film.albedo[i] + Color(missed), Color(kMinAlbedo)) : Color(1);
    const Color v = IsFinite(film.variance[i]) ? film.variance[i] : Color(0);
    c[i] = IsFinite(film.beauty[i]) ? Max(film.beauty[i], Color(0)) / demod[i] : Color(0);
    var[i] = Dot(lw * lw, v / (demod[i] * demod[i]));
  }

  if (o.firefly_sigma > 0) ClampFireflies(film, guide, o.firefly_sigma, var, &c);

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

  // Remodulate.
  std::vector<Color> out(n);
  for (size_t i = 0; i < n; ++i)
    out[i] = c[i] * demod[i];
  return out;
}

}  // namespace ph::raytrace
