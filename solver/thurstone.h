// Thurstone Case V scaling of paired-comparison judgements (the paper's §V-D and Fig. 9).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

namespace ph::solver {

// One judgement: judge `judge` preferred pattern `winner` over pattern `loser` (indices into
// PairedComparisons::patterns() and ::judges()).
struct Judgement {
  int judge = 0;
  int winner = 0;
  int loser = 0;
};

// The responses of a paired-comparison study: the patterns, the judges, and who preferred
// what. Patterns and judges are numbered in the order they first appear.
class PairedComparisons {
 public:
  PairedComparisons(std::vector<std::string> patterns, std::vector<std::string> judges,
                    std::vector<Judgement> judgements);

  // Parses a response sheet: CSV with the columns judge,pair,left,right,preferred (in any
  // order; other columns are ignored), one judgement a row; `preferred` names `left` or
  // `right`. Bad input throws ph::Error with file:line:col, `file` naming the text.
  static PairedComparisons ParseCsv(std::string_view text, const std::string& file);
  static PairedComparisons ReadCsv(const std::filesystem::path& path);

  const std::vector<std::string>& patterns() const { return patterns_; }
  const std::vector<std::string>& judges() const { return judges_; }
  const std::vector<Judgement>& judgements() const { return judgements_; }
  int size() const { return static_cast<int>(patterns_.size()); }

  // wins(i, j) = how often i was preferred over j, n×n, summed over the judges with each
  // judge counted `judge_weight[judge]` times (a bootstrap resample); all once when empty.
  Eigen::MatrixXd Wins(const std::vector<int>& judge_weight = {}) const;

 private:
  std::vector<std::string> patterns_;
  std::vector<std::string> judges_;
  std::vector<Judgement> judgements_;
  std::vector<Eigen::MatrixXd> wins_per_judge_;  // n×n each
};

enum class ThurstoneMethod {
  // Least-squares Case V (Mosteller 1951): the proportion p_ij of judgements preferring i
  // over j, clamped to [1/(2N_ij), 1 − 1/(2N_ij)] so that unanimous pairs give a finite
  // z_ij = Φ⁻¹(p_ij), then s minimising Σ_{i<j} (z_ij − (s_i − s_j))² over observed pairs
  // (for a complete design s_i is the row mean of z).
  kLeastSquares,
  // Maximum likelihood of the probit model P(i over j) = Φ(s_i − s_j) by Newton's method,
  // with a small ridge ½·ml_ridge·Σ s_i² that fixes the free shift (it makes Σ s_i = 0 at
  // the optimum) and keeps the values finite when a pattern wins or loses unanimously.
  kMaximumLikelihood,
};

struct ThurstoneOptions {
  ThurstoneMethod method = ThurstoneMethod::kLeastSquares;
  int bootstrap = 1000;      // resamples of the judges for the intervals; 0: none
  std::uint64_t seed = 1;    // seeds the bootstrap's own std::mt19937_64
  double confidence = 0.95;  // two-sided level of the percentile intervals, in (0, 1)
  double ml_ridge = 1e-3;    // see kMaximumLikelihood, 1/unit²
};

// Scale values in units of the standard deviation of a discriminal difference (Case V:
// P(i over j) = Φ(s_i − s_j)), normalised to mean 0; a larger value is preferred more.
struct ThurstoneResult {
  std::vector<std::string> patterns;  // n names, the order of the other vectors
  Eigen::VectorXd scale;              // n scale values, mean 0
  // Percentile bootstrap intervals over judges at options.confidence, n each; empty when
  // options.bootstrap == 0. Each replicate is normalised to mean 0 like `scale`.
  Eigen::VectorXd ci_low, ci_high;
  int bootstrap_used = 0;  // replicates that could be scaled (a resample may lose a pair)
  // Mosteller's (1951) test of Case V: χ² = Σ_{i<j} 4 N_ij (asin√p_ij − asin√p̂_ij)², p̂
  // from the fitted values, with (observed pairs − (n − 1)) degrees of freedom, which is
  // (n − 1)(n − 2)/2 for a complete design.
  double mosteller_chi2 = 0;
  int mosteller_dof = 0;
  double mosteller_p = 1;   // survival function of χ²(dof) at the statistic; 1 when dof = 0
  int unanimous_pairs = 0;  // observed pairs where one side won every judgement
};

// Scales the responses. Throws ph::Error when the pairs do not connect all patterns (there
// is then no common scale).
ThurstoneResult FitThurstone(const PairedComparisons& data, const ThurstoneOptions& options);

// Scale values alone from a wins matrix (n×n, see PairedComparisons::Wins), mean 0; false
// when the observed pairs do not connect all patterns.
bool ScaleCaseV(const Eigen::MatrixXd& wins, const ThurstoneOptions& options,
                Eigen::VectorXd* scale);

// Φ(x), the standard normal CDF.
double NormalCdf(double x);
// Φ⁻¹(p) for p in (0, 1): Acklam's rational approximation refined by one Halley step
// (relative error near machine precision). PH_CHECKs 0 < p < 1.
double NormalQuantile(double p);
// Q(a, x) = Γ(a, x)/Γ(a), the regularized upper incomplete gamma function, a > 0, x ≥ 0.
double GammaQ(double a, double x);
// P(X ≥ x) for X ~ χ²(dof), dof ≥ 1.
double ChiSquareSurvival(double x, int dof);

}  // namespace ph::solver
