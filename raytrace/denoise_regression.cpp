// Collaborative first-order regression on the feature buffers (Bitterli et al. 2016, §5).
#include "raytrace/denoise_regression.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ph::raytrace::denoise {
namespace {

// The regression's columns: a constant and 11 features.
constexpr int kColumns = 12;
using Design = Eigen::Matrix<float, kColumns, 1>;
using Coefficients = Eigen::Matrix<float, kColumns, 3>;
// Depth differences are measured in this fraction of the centre pixel's depth.
constexpr float kDepthUnit = 0.05f;
// Weights below e^-kMaxExponent count as 0.
constexpr float kMaxExponent = 9;

// x_q of eq. 5: the features of q relative to those of the window's centre p, offset (dx, dy)
// pixels from it.
Design Row(const Guide& gp, const Guide& gq, int dx, int dy, float inv_r) {
  Design x;
  x[0] = 1;
  for (int c = 0; c < 3; ++c) {
    x[1 + c] = gq.albedo[c] - gp.albedo[c];
    x[4 + c] = gq.n[c] - gp.n[c];
  }
  x[7] = gp.hit && gq.hit ? (gq.z - gp.z) / (kDepthUnit * gp.z + 1e-6f) : 0.0f;
  x[8] = gq.coverage - gp.coverage;
  x[9] = static_cast<float>(dx) * inv_r;
  x[10] = static_cast<float>(dy) * inv_r;
  x[11] = gq.visibility - gp.visibility;
  return x;
}

// The weights of the window: pixels that saw the same kind of thing (surface or background)
// and whose guide luminance differs from the centre's by little against its noise. Symmetric
// in p and q, so that the fit and the collaborative reconstruction use one weight.
class Weights {
 public:
  Weights(const std::vector<Guide>& guide, const Demodulated& s, const DenoiseOptions& o)
      : guide_(guide),
        s_(s),
        k2_(o.regression_bandwidth * o.regression_bandwidth),
        tol2_(o.regression_tolerance * o.regression_tolerance) {
    lum_.resize(s.c.size());
    for (size_t i = 0; i < lum_.size(); ++i)
      lum_[i] = Luminance(s.c[i]);
  }
  float operator()(size_t p, size_t q) const {
    if (guide_[p].hit != guide_[q].hit) return 0;
    const float d = lum_[p] - lum_[q], m = 0.5f * (lum_[p] + lum_[q]);
    const float e = d * d / (k2_ * (s_.var[p] + s_.var[q]) + tol2_ * m * m + 1e-12f);
    return e < kMaxExponent ? std::exp(-e) : 0.0f;
  }

 private:
  const std::vector<Guide>& guide_;
  const Demodulated& s_;
  std::vector<float> lum_;
  float k2_, tol2_;
};

}  // namespace

std::vector<Color> RegressionFilter(const Film& film, const std::vector<Guide>& guide,
                                    const std::vector<Color>& noisy,
                                    const Demodulated& guide_signal, const DenoiseOptions& o,
                                    int threads) {
  const int w = film.width, h = film.height, r = o.regression_radius, s = o.regression_stride;
  const size_t n = guide.size();
  PH_CHECK(noisy.size() == n && guide_signal.c.size() == n && guide_signal.var.size() == n);
  PH_CHECK(r >= 1 && s >= 1);
  const float inv_r = 1.0f / static_cast<float>(r);
  const Weights weight(guide, guide_signal, o);
  const int cw = (w + s - 1) / s, ch = (h + s - 1) / s;  // the grid of window centres
  std::vector<Coefficients> beta(static_cast<size_t>(cw) * ch);

  // The fits: the normal equations of eq. 5, (Xᵀ W X + λ Σw I') β = Xᵀ W y, by LDLᵀ.
  ForRows(ch, threads, [&](int cy) {
    const int py = cy * s;
    Eigen::Matrix<double, kColumns, kColumns> a;
    Eigen::Matrix<double, kColumns, 3> b;
    for (int cx = 0; cx < cw; ++cx) {
      const int px = cx * s;
      const size_t p = film.Index(px, py);
      a.setZero();
      b.setZero();
      double wsum = 0;
      for (int qy = std::max(0, py - r); qy <= std::min(h - 1, py + r); ++qy) {
        for (int qx = std::max(0, px - r); qx <= std::min(w - 1, px + r); ++qx) {
          const size_t q = film.Index(qx, qy);
          const float wq = weight(p, q);
          if (wq == 0) continue;
          const Eigen::Matrix<double, kColumns, 1> x =
              Row(guide[p], guide[q], qx - px, qy - py, inv_r).cast<double>();
          // The whole outer product: fixed-size and unrolled, it is faster than Eigen's
          // triangular rank update at this size.
          a.noalias() += (wq * x) * x.transpose();
          const Eigen::RowVector3d y(noisy[q].x, noisy[q].y, noisy[q].z);
          b.noalias() += (wq * x) * y;
          wsum += wq;
        }
      }
      for (int i = 1; i < kColumns; ++i)
        a(i, i) += o.regression_ridge * wsum;
      Coefficients& c = beta[static_cast<size_t>(cy) * cw + cx];
      c = a.ldlt().solve(b).cast<float>();
      if (!c.allFinite()) {
        // A degenerate window (it cannot be with the ridge, but never let NaN out): the
        // guide's value, flat.
        c.setZero();
        c.row(0) << guide_signal.c[p].x, guide_signal.c[p].y, guide_signal.c[p].z;
      }
    }
  });

  // The collaborative reconstruction: every window that holds q predicts it.
  std::vector<Color> out(n);
  ForRows(h, threads, [&](int qy) {
    for (int qx = 0; qx < w; ++qx) {
      const size_t q = film.Index(qx, qy);
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float wsum = 0;
      const int cy0 = (std::max(0, qy - r) + s - 1) / s, cy1 = std::min(ch - 1, (qy + r) / s);
      const int cx0 = (std::max(0, qx - r) + s - 1) / s, cx1 = std::min(cw - 1, (qx + r) / s);
      for (int cy = cy0; cy <= cy1; ++cy) {
        for (int cx = cx0; cx <= cx1; ++cx) {
          const int px = cx * s, py = cy * s;
          const size_t p = film.Index(px, py);
          const float wq = weight(p, q);
          if (wq == 0) continue;
          const Design x = Row(guide[p], guide[q], qx - px, qy - py, inv_r);
          sum.noalias() += wq * (beta[static_cast<size_t>(cy) * cw + cx].transpose() * x);
          wsum += wq;
        }
      }
      const Color fit = wsum > 0 ? Color(sum.x(), sum.y(), sum.z()) / wsum : guide_signal.c[q];
      out[q] = IsFinite(fit) ? Max(fit, Color(0)) : guide_signal.c[q];
    }
  });
  return out;
}

}  // namespace ph::raytrace::denoise
