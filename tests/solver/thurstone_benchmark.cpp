// Speed of Thurstone scaling: one fit, and a fit with 1000 bootstrap resamples of 26 judges.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "solver/thurstone.h"

namespace ph::solver {
namespace {

PairedComparisons Study() {
  const std::vector<double> s = {-0.55, 0.15, 0.2, 0.25, -0.5, 0.45, -0.45, 0.45};
  std::mt19937_64 rng(1);
  std::vector<std::string> patterns, judges;
  for (size_t i = 0; i < s.size(); ++i)
    patterns.push_back("P" + std::to_string(i));
  std::vector<Judgement> judgements;
  for (int k = 0; k < 26; ++k) {
    judges.push_back("J" + std::to_string(k));
    for (int i = 0; i < 8; ++i) {
      for (int j = i + 1; j < 8; ++j) {
        const bool i_wins = static_cast<double>(rng() >> 11) * 0x1.0p-53 < NormalCdf(s[i] - s[j]);
        judgements.push_back({k, i_wins ? i : j, i_wins ? j : i});
      }
    }
  }
  return PairedComparisons(patterns, judges, judgements);
}

void BM_Thurstone(benchmark::State& state) {
  const PairedComparisons data = Study();
  ThurstoneOptions options;
  options.method =
      state.range(0) ? ThurstoneMethod::kMaximumLikelihood : ThurstoneMethod::kLeastSquares;
  options.bootstrap = static_cast<int>(state.range(1));
  for (auto _ : state)
    benchmark::DoNotOptimize(FitThurstone(data, options));
}
BENCHMARK(BM_Thurstone)->ArgsProduct({{0, 1}, {0, 1000}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ph::solver

BENCHMARK_MAIN();
