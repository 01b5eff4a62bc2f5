// Thurstone Case V scale values, bootstrap intervals over judges and Mosteller's test.
#include "solver/thurstone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/check.h"
#include "core/error.h"

namespace ph::solver {
namespace {

constexpr double kInvSqrt2Pi = 0.39894228040143267794;

double NormalPdf(double x) {
  return kInvSqrt2Pi * std::exp(-0.5 * x * x);
}

// φ(x)/Φ(x), the inverse Mills ratio; asymptotic far in the left tail where Φ underflows.
double MillsRatio(double x) {
  if (x > -30) return NormalPdf(x) / NormalCdf(x);
  const double r = 1 / (x * x);
  return -x / (1 - r + 3 * r * r - 15 * r * r * r);
}

// log Φ(x) without underflow.
double LogNormalCdf(double x) {
  if (x > -30) return std::log(NormalCdf(x));
  return -0.5 * x * x - std::log(std::sqrt(2 * std::numbers::pi)) - std::log(MillsRatio(x));
}

// True when the pairs with a judgement connect all n patterns.
bool Connected(const Eigen::MatrixXd& n_ij) {
  const int n = static_cast<int>(n_ij.rows());
  std::vector<bool> seen(n, false);
  std::vector<int> stack = {0};
  seen[0] = true;
  int count = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    for (int j = 0; j < n; ++j) {
      if (!seen[j] && n_ij(i, j) > 0) {
        seen[j] = true;
        ++count;
        stack.push_back(j);
      }
    }
  }
  return count == n;
}

// Least-squares Case V: normal equations L s = b of Σ_{i<j} (z_ij − s_i + s_j)², L the
// Laplacian of the observed pairs; adding 1·1ᵀ/n to L picks the solution with Σ s = 0.
Eigen::VectorXd ScaleLeastSquares(const Eigen::MatrixXd& wins) {
  const int n = static_cast<int>(wins.rows());
  Eigen::MatrixXd lap = Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double total = wins(i, j) + wins(j, i);
      if (i == j || total <= 0) continue;
      const double lo = 0.5 / total;
      const double p = std::clamp(wins(i, j) / total, lo, 1 - lo);
      b(i) += NormalQuantile(p);
      lap(i, i) += 1;
      lap(i, j) -= 1;
    }
  }
  return lap.ldlt().solve(b);
}

// Penalised log-likelihood of the probit model, with its gradient and negated Hessian.
double ProbitObjective(const Eigen::MatrixXd& wins, const Eigen::VectorXd& s, double ridge,
                       Eigen::VectorXd* grad, Eigen::MatrixXd* neg_hess) {
  const int n = static_cast<int>(s.size());
  double f = -0.5 * ridge * s.squaredNorm();
  if (grad) *grad = -ridge * s;
  if (neg_hess) *neg_hess = ridge * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double w = wins(i, j), l = wins(j, i);
      if (w + l <= 0) continue;
      const double d = s(i) - s(j);
      f += w * LogNormalCdf(d) + l * LogNormalCdf(-d);
      if (!grad) continue;
      const double lw = MillsRatio(d), ll = MillsRatio(-d);
      const double g = w * lw - l * ll;
      const double h = w * lw * (d + lw) + l * ll * (-d + ll);  // −∂²f/∂d² ≥ 0
      (*grad)(i) += g;
      (*grad)(j) -= g;
      (*neg_hess)(i, i) += h;
      (*neg_hess)(j, j) += h;
      (*neg_hess)(i, j) -= h;
      (*neg_hess)(j, i) -= h;
    }
  }
  return f;
}

// Newton's method with step halving on the concave penalised log-likelihood, started from
// the least-squares values.
Eigen::VectorXd ScaleMaximumLikelihood(const Eigen::MatrixXd& wins, double ridge) {
  Eigen::VectorXd s = ScaleLeastSquares(wins);
  Eigen::VectorXd grad;
  Eigen::MatrixXd neg_hess;
  double f = ProbitObjective(wins, s, ridge, &grad, &neg_hess);
  for (int iter = 0; iter < 100; ++iter) {
    const Eigen::VectorXd step = neg_hess.ldlt().solve(grad);
    double t = 1;
    double f_new = f;
    Eigen::VectorXd s_new = s;
    for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
      s_new = s + t * step;
      f_new = ProbitObjective(wins, s_new, ridge, nullptr, nullptr);
      if (f_new >= f) break;
    }
    if (!(f_new >= f)) break;
    const double change = (s_new - s).cwiseAbs().maxCoeff();
    s = s_new;
    f = ProbitObjective(wins, s, ridge, &grad, &neg_hess);
    if (change < 1e-12) break;
  }
  return s;
}

// Percentile of sorted values with linear interpolation between order statistics.
double Percentile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

double NormalCdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

double NormalQuantile(double p) {
  PH_CHECK(p > 0 && p < 1);
  // Acklam's coefficients.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1 - kLow) {
    const double q = std::sqrt(-2 * std::log(p < kLow ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - kLow) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  // One Halley step on e = Φ(x) − p brings the 1.15e-9 relative error to near machine
  // precision; the upper tail writes e = (1 − p) − (1 − Φ(x)) so that p close to 1 keeps
  // its digits.
  const double e = p > 0.5 ? (1 - p) - 0.5 * std::erfc(x / std::numbers::sqrt2)
                           : 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1 + 0.5 * x * u);
}

double GammaQ(double a, double x) {
  PH_CHECK(a > 0 && x >= 0);
  if (x == 0) return 1;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  constexpr double kEps = 1e-16;
  if (x < a + 1) {
    // Series for P(a, x) (Numerical Recipes §6.2), then Q = 1 − P.
    double term = 1 / a, sum = term;
    for (int k = 1; k < 10000 && std::abs(term) > kEps * std::abs(sum); ++k) {
      term *= x / (a + k);
      sum += term;
    }
    return std::clamp(1 - sum * std::exp(log_prefix), 0.0, 1.0);
  }
  // Continued fraction for Q(a, x), modified Lentz.
  constexpr double kTiny = 1e-300;
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int k = 1; k < 10000; ++k) {
    const double an = -k * (k - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < kEps) break;
  }
  return std::clamp(std::exp(log_prefix) * h, 0.0, 1.0);
}

double ChiSquareSurvival(double x, int dof) {
  PH_CHECK(dof >= 1);
  return GammaQ(0.5 * dof, std::max(0.0, 0.5 * x));
}

bool ScaleCaseV(const Eigen::MatrixXd& wins, const ThurstoneOptions& options,
                Eigen::VectorXd* scale) {
  PH_CHECK(wins.rows() == wins.cols() && wins.rows() >= 2);
  if (!Connected(wins + wins.transpose())) return false;
  Eigen::VectorXd s = options.method == ThurstoneMethod::kLeastSquares
                          ? ScaleLeastSquares(wins)
                          : ScaleMaximumLikelihood(wins, options.ml_ridge);
  s.array() -= s.mean();
  *scale = s;
  return true;
}

ThurstoneResult FitThurstone(const PairedComparisons& data, const ThurstoneOptions& options) {
  PH_CHECK(options.confidence > 0 && options.confidence < 1);
  PH_CHECK(options.bootstrap >= 0 && options.ml_ridge > 0);
  const int n = data.size();
  if (n < 2) throw Error("Thurstone scaling needs at least two patterns");
  ThurstoneResult result;
  result.patterns = data.patterns();

  // The point estimates.
  const Eigen::MatrixXd wins = data.Wins();
  if (!ScaleCaseV(wins, options, &result.scale)) {
    throw Error("the compared pairs do not connect all patterns, so they share no scale");
  }

  // Mosteller's χ² on the angular transform, whose variance is 1/(4N) whatever p is.
  int pairs = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double total = wins(i, j) + wins(j, i);
      if (total <= 0) continue;
      ++pairs;
      if (wins(i, j) == 0 || wins(j, i) == 0) ++result.unanimous_pairs;
      const double theta = std::asin(std::sqrt(wins(i, j) / total));
      const double theta_fit = std::asin(std::sqrt(NormalCdf(result.scale(i) - result.scale(j))));
      result.mosteller_chi2 += 4 * total * (theta - theta_fit) * (theta - theta_fit);
    }
  }
  result.mosteller_dof = pairs - (n - 1);
  result.mosteller_p = result.mosteller_dof > 0
                           ? ChiSquareSurvival(result.mosteller_chi2, result.mosteller_dof)
                           : 1.0;

  // Bootstrap over judges: each replicate draws as many judges as there are, with
  // replacement, from the study's own generator.
  if (options.bootstrap == 0) return result;
  const int judges = static_cast<int>(data.judges().size());
  std::mt19937_64 rng(options.seed);
  std::vector<std::vector<double>> replicates(n);
  std::vector<int> weight(judges);
  Eigen::VectorXd s;
  for (int b = 0; b < options.bootstrap; ++b) {
    std::fill(weight.begin(), weight.end(), 0);
    // Rejection sampling keeps the draw uniform and identical across standard libraries.
    const std::uint64_t limit = rng.max() - (rng.max() % static_cast<std::uint64_t>(judges));
    for (int k = 0; k < judges; ++k) {
      std::uint64_t r;
      do
        r = rng();
      while (r >= limit);
      ++weight[r % static_cast<std::uint64_t>(judges)];
    }
    if (!ScaleCaseV(data.Wins(weight), options, &s)) continue;
    for (int i = 0; i < n; ++i)
      replicates[i].push_back(s(i));
  }
  result.bootstrap_used = static_cast<int>(replicates[0].size());
  if (result.bootstrap_used == 0) return result;
  result.ci_low.resize(n);
  result.ci_high.resize(n);
  const double tail = 0.5 * (1 - options.confidence);
  for (int i = 0; i < n; ++i) {
    std::sort(replicates[i].begin(), replicates[i].end());
    result.ci_low(i) = Percentile(replicates[i], tail);
    result.ci_high(i) = Percentile(replicates[i], 1 - tail);
  }
  return result;
}

}  // namespace ph::solver
