// Coverage of the bootstrap intervals over repeated synthetic studies (slow under sanitizers).
#include <gtest/gtest.h>

#include <cstdio>

#include "solver/thurstone.h"
#include "tests/solver/thurstone_test_util.h"

namespace ph::solver {
namespace {

using synthetic::kTrueScale;
using synthetic::SimulateCaseV;

TEST(Thurstone, IntervalsCoverTheTruthAtTheNominalRate) {
  const int studies = 120, judges = 30;
  for (ThurstoneMethod method :
       {ThurstoneMethod::kLeastSquares, ThurstoneMethod::kMaximumLikelihood}) {
    ThurstoneOptions options;
    options.method = method;
    options.bootstrap = 200;
    options.confidence = 0.9;
    int covered = 0, total = 0;
    for (int study = 0; study < studies; ++study) {
      options.seed = 1000 + study;
      const ThurstoneResult r = FitThurstone(SimulateCaseV(kTrueScale, judges, study), options);
      ASSERT_EQ(r.bootstrap_used, options.bootstrap);
      for (int i = 0; i < 8; ++i) {
        ASSERT_LE(r.ci_low(i), r.scale(i) + 1e-12);
        ASSERT_GE(r.ci_high(i), r.scale(i) - 1e-12);
        covered += r.ci_low(i) <= kTrueScale[i] && kTrueScale[i] <= r.ci_high(i);
        ++total;
      }
    }
    // 960 intervals, correlated within a study (a binomial SE of 1 point, more with the
    // correlation); percentile intervals from 30 judges run a little short, and the
    // least-squares values carry the small-sample bias of Φ⁻¹(p̂): allow 90 % −6/+4 points.
    const double rate = static_cast<double>(covered) / total;
    EXPECT_GE(rate, 0.84) << "method " << static_cast<int>(method);
    EXPECT_LE(rate, 0.94) << "method " << static_cast<int>(method);
    std::printf("coverage of nominal 90 %% intervals, method %d: %.3f\n", static_cast<int>(method),
                rate);
  }
}

}  // namespace
}  // namespace ph::solver
