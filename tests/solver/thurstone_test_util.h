// Synthetic paired-comparison studies drawn from known scale values, for the Thurstone tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "solver/thurstone.h"

namespace ph::solver::synthetic {

// Eight patterns 0.3 apart, mean 0, for recovery and rank order.
inline const std::vector<double> kSpreadScale = {-1.05, -0.75, -0.45, -0.15,
                                                 0.15,  0.45,  0.75,  1.05};
// Eight patterns within ±0.5, mean 0, like the paper's Fig. 9: few unanimous pairs with 30
// judges, where the normal approximations behind the intervals and Mosteller's test hold.
inline const std::vector<double> kTrueScale = {-0.5, -0.4, -0.25, -0.1, 0.05, 0.2, 0.5, 0.5};

inline double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// A complete design: every judge judges every pair once; i beats j with p_win(i, j).
inline PairedComparisons Simulate(int n, int judges, std::uint64_t seed,
                                  const std::function<double(int, int)>& p_win) {
  std::mt19937_64 rng(seed);
  std::vector<std::string> patterns, judge_names;
  for (int i = 0; i < n; ++i)
    patterns.push_back("P" + std::to_string(i));
  for (int k = 0; k < judges; ++k)
    judge_names.push_back("J" + std::to_string(k));
  std::vector<Judgement> judgements;
  for (int k = 0; k < judges; ++k) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const bool i_wins = Uniform(rng) < p_win(i, j);
        judgements.push_back({k, i_wins ? i : j, i_wins ? j : i});
      }
    }
  }
  return PairedComparisons(patterns, judge_names, judgements);
}

inline PairedComparisons SimulateCaseV(const std::vector<double>& s, int judges,
                                       std::uint64_t seed) {
  return Simulate(static_cast<int>(s.size()), judges, seed,
                  [&s](int i, int j) { return NormalCdf(s[i] - s[j]); });
}

// Delta-method standard error of the least-squares value of pattern i in a complete design:
// ŝ_i = (1/n) Σ_j z_ij with var z_ij ≈ p(1 − p) / (N φ(z)²).
inline double CaseVStandardError(const std::vector<double>& s, int i, int judges) {
  const int n = static_cast<int>(s.size());
  double var = 0;
  for (int j = 0; j < n; ++j) {
    if (j == i) continue;
    const double z = s[i] - s[j], p = NormalCdf(z);
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi);
    var += p * (1 - p) / (judges * pdf * pdf);
  }
  return std::sqrt(var) / n;
}

}  // namespace ph::solver::synthetic
