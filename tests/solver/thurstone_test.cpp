// Tests of Thurstone Case V scaling on synthetic studies drawn from known scale values.
#include "solver/thurstone.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/solver/thurstone_test_util.h"
#include "tests/test_util.h"

namespace ph::solver {
namespace {

using synthetic::CaseVStandardError;
using synthetic::kSpreadScale;
using synthetic::kTrueScale;
using synthetic::Simulate;
using synthetic::SimulateCaseV;

TEST(NormalQuantile, MatchesKnownValues) {
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(NormalQuantile(0.05), -1.6448536269514722, 1e-13);
  EXPECT_NEAR(NormalQuantile(0.01), -2.3263478740408408, 1e-13);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.3613409024040557, 1e-11);
  EXPECT_NEAR(NormalQuantile(1 - 1e-10), 6.3613409024040557, 1e-5);  // 1 − p keeps 6 digits
  for (double p = 0.001; p < 1; p += 0.0137) {
    EXPECT_NEAR(NormalCdf(NormalQuantile(p)), p, 1e-14 + 1e-13 * p) << p;
  }
}

TEST(ChiSquareSurvival, MatchesKnownValues) {
  EXPECT_NEAR(ChiSquareSurvival(3.841458820694124, 1), 0.05, 1e-12);
  EXPECT_NEAR(ChiSquareSurvival(6.634896601021214, 1), 0.01, 1e-12);
  // df = 21, the Mosteller test of eight patterns: upper 10 %, 5 %, 1 % points.
  EXPECT_NEAR(ChiSquareSurvival(29.615089436182, 21), 0.10, 1e-10);
  EXPECT_NEAR(ChiSquareSurvival(32.670573340917, 21), 0.05, 1e-10);
  EXPECT_NEAR(ChiSquareSurvival(38.932172683516, 21), 0.01, 1e-10);
  // df = 2 is exponential: Q = exp(−x/2), on both branches of the algorithm.
  for (double x : {0.1, 1.0, 2.9, 3.1, 10.0, 50.0}) {
    EXPECT_NEAR(ChiSquareSurvival(x, 2), std::exp(-x / 2), 1e-14) << x;
  }
  EXPECT_EQ(ChiSquareSurvival(0, 21), 1.0);
  EXPECT_NEAR(GammaQ(1.0, 300.0), std::exp(-300.0), 1e-140);
}

TEST(Thurstone, RecoversKnownScaleValues) {
  const int judges = 60;
  const PairedComparisons data = SimulateCaseV(kSpreadScale, judges, 7);
  for (ThurstoneMethod method :
       {ThurstoneMethod::kLeastSquares, ThurstoneMethod::kMaximumLikelihood}) {
    ThurstoneOptions options;
    options.method = method;
    options.bootstrap = 0;
    const ThurstoneResult r = FitThurstone(data, options);
    ASSERT_EQ(r.scale.size(), 8);
    EXPECT_NEAR(r.scale.mean(), 0.0, 1e-12);
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(r.scale(i), kSpreadScale[i], 4 * CaseVStandardError(kSpreadScale, i, judges))
          << "pattern " << i;
      if (i > 0) {
        EXPECT_LT(r.scale(i - 1), r.scale(i)) << "rank order at " << i;
      }
    }
    EXPECT_EQ(r.mosteller_dof, 21);
  }
}

TEST(Thurstone, MostellerTestHoldsItsLevelOnCaseVData) {
  const int studies = 300;
  int rejected = 0;
  double mean_chi2 = 0;
  ThurstoneOptions options;
  options.bootstrap = 0;
  for (int study = 0; study < studies; ++study) {
    const ThurstoneResult r = FitThurstone(SimulateCaseV(kTrueScale, 30, 5000 + study), options);
    rejected += r.mosteller_p < 0.05;
    mean_chi2 += r.mosteller_chi2 / studies;
  }
  EXPECT_LE(rejected, 0.10 * studies);  // nominal 5 %
  EXPECT_NEAR(mean_chi2, 21.0, 3.0);    // E χ²(21) = 21
}

TEST(Thurstone, MostellerTestRejectsIntransitivePreferences) {
  // Cyclic preferences: each pattern beats the next few around a circle and loses to the
  // ones before it, which no single scale can represent.
  constexpr int n = 8;
  const int studies = 40;
  const auto cyclic = [](int i, int j) {
    return NormalCdf(1.2 * std::sin(2 * std::numbers::pi * (j - i) / n));
  };
  int rejected = 0;
  ThurstoneOptions options;
  options.bootstrap = 0;
  for (int study = 0; study < studies; ++study) {
    rejected += FitThurstone(Simulate(n, 30, 9000 + study, cyclic), options).mosteller_p < 0.05;
  }
  EXPECT_GE(rejected, 0.95 * studies);
}

TEST(Thurstone, UnanimousPairsStayFinite) {
  // Pattern 0 always loses and pattern 3 always wins; pattern 1 beats 2 unanimously too.
  const std::vector<double> extreme = {-9, -0.2, 0.2, 9};
  const PairedComparisons data = Simulate(4, 10, 3, [&](int i, int j) {
    if (i == 1 && j == 2) return 1.0;
    return NormalCdf(extreme[i] - extreme[j]);
  });
  for (ThurstoneMethod method :
       {ThurstoneMethod::kLeastSquares, ThurstoneMethod::kMaximumLikelihood}) {
    ThurstoneOptions options;
    options.method = method;
    options.bootstrap = 50;
    const ThurstoneResult r = FitThurstone(data, options);
    EXPECT_EQ(r.unanimous_pairs, 6);
    ASSERT_TRUE(r.scale.allFinite());
    ASSERT_TRUE(r.ci_low.allFinite() && r.ci_high.allFinite());
    EXPECT_TRUE(std::isfinite(r.mosteller_chi2) && std::isfinite(r.mosteller_p));
    EXPECT_LT(r.scale(0), r.scale(2));
    EXPECT_LT(r.scale(2), r.scale(1));
    EXPECT_LT(r.scale(1), r.scale(3));
    EXPECT_LT(r.scale.cwiseAbs().maxCoeff(), 20.0);
  }
}

TEST(Thurstone, BootstrapIsDeterministicForASeed) {
  const PairedComparisons data = SimulateCaseV(kTrueScale, 25, 11);
  ThurstoneOptions options;
  options.bootstrap = 100;
  options.seed = 42;
  const ThurstoneResult a = FitThurstone(data, options), b = FitThurstone(data, options);
  EXPECT_EQ(a.ci_low, b.ci_low);
  EXPECT_EQ(a.ci_high, b.ci_high);
  options.seed = 43;
  const ThurstoneResult c = FitThurstone(data, options);
  EXPECT_NE(a.ci_low, c.ci_low);
}

TEST(Thurstone, MaximumLikelihoodAgreesWithLeastSquaresOnModerateData) {
  const PairedComparisons data = SimulateCaseV(kTrueScale, 200, 13);
  ThurstoneOptions options;
  options.bootstrap = 0;
  const Eigen::VectorXd lsq = FitThurstone(data, options).scale;
  options.method = ThurstoneMethod::kMaximumLikelihood;
  const Eigen::VectorXd ml = FitThurstone(data, options).scale;
  EXPECT_LT((lsq - ml).cwiseAbs().maxCoeff(), 0.05);
}

TEST(Thurstone, LeastSquaresMatchesTheClassicalSolution) {
  // Complete design: s_i is the row mean of z_ij = Φ⁻¹(p_ij), the unanimous pair clamped to
  // 1/(2N) with N = 8.
  Eigen::MatrixXd wins(3, 3);
  wins << 0, 6, 8, 2, 0, 5, 0, 3, 0;
  const double z01 = NormalQuantile(6.0 / 8), z02 = NormalQuantile(1 - 1.0 / 16),
               z12 = NormalQuantile(5.0 / 8);
  Eigen::VectorXd s;
  ASSERT_TRUE(ScaleCaseV(wins, ThurstoneOptions{}, &s));
  EXPECT_NEAR(s(0), (z01 + z02) / 3, 1e-12);
  EXPECT_NEAR(s(1), (-z01 + z12) / 3, 1e-12);
  EXPECT_NEAR(s(2), (-z02 - z12) / 3, 1e-12);
  // A chain a–b–c (no a–c pair) is fitted exactly: the differences are the z values.
  wins << 0, 3, 0, 1, 0, 1, 0, 4, 0;
  ASSERT_TRUE(ScaleCaseV(wins, ThurstoneOptions{}, &s));
  EXPECT_NEAR(s(0) - s(1), NormalQuantile(0.75), 1e-12);
  EXPECT_NEAR(s(1) - s(2), NormalQuantile(0.2), 1e-12);
  EXPECT_NEAR(s.sum(), 0, 1e-12);
}

TEST(PairedComparisonsCsv, MangledSheetsGiveLocatedErrorsOrFiniteValues) {
  const std::string good =
      testing::ReadFile(testing::SourceDir() / "tests/solver/data/thurstone_example.csv");
  std::mt19937_64 rng(99);
  const char kBytes[] = {',', '"', '\n', 'A', 'a', ' ', '\r', '1'};
  ThurstoneOptions options;
  options.bootstrap = 5;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = good.substr(0, 32 + rng() % 400);
    for (int m = 0; m < 3; ++m) {
      const size_t at = rng() % text.size();
      if (rng() % 2) {
        text.erase(at, 1);
      } else {
        text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), kBytes[rng() % 8]);
      }
    }
    try {
      const ThurstoneResult r = FitThurstone(PairedComparisons::ParseCsv(text, "m.csv"), options);
      EXPECT_TRUE(r.scale.allFinite() && std::isfinite(r.mosteller_p));
    } catch (const Error& e) {
      if (e.where()) {
        EXPECT_EQ(std::string(e.what()).substr(0, 6), "m.csv:");
        EXPECT_GE(e.where()->line, 1);
        EXPECT_GE(e.where()->column, 1);
      }
    }
  }
}

TEST(Thurstone, DisconnectedPairsAreAnError) {
  const PairedComparisons data({"a", "b", "c", "d"}, {"j"}, {{0, 0, 1}, {0, 2, 3}});
  EXPECT_THROW(FitThurstone(data, ThurstoneOptions{}), Error);
}

std::string ErrorOf(const std::string& csv) {
  try {
    PairedComparisons::ParseCsv(csv, "r.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PairedComparisonsCsv, ParsesRowsAndCountsWins) {
  const PairedComparisons data = PairedComparisons::ParseCsv(
      "judge,pair,left,right,preferred\r\n"
      "1,Aa-Cb,Aa,Cb,Cb\r\n"
      "2,Aa-Cb,Cb,Aa,Cb\n"
      "\n"
      "2, 5 , Ba , \"Aa\" ,Aa\n",
      "r.csv");
  ASSERT_EQ(data.patterns(), (std::vector<std::string>{"Aa", "Cb", "Ba"}));
  EXPECT_EQ(data.judges().size(), 2u);
  const Eigen::MatrixXd wins = data.Wins();
  EXPECT_EQ(wins(1, 0), 2);
  EXPECT_EQ(wins(0, 1), 0);
  EXPECT_EQ(wins(0, 2), 1);
  EXPECT_EQ(data.Wins({0, 3})(1, 0), 3);
}

TEST(PairedComparisonsCsv, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ErrorOf("").substr(0, 10), "r.csv:1:1:");
  EXPECT_EQ(ErrorOf("judge,pair,left,right\n1,x,a,b\n").substr(0, 10), "r.csv:1:1:");
  EXPECT_EQ(ErrorOf("judge,pair,left,right,preferred\n").substr(0, 10), "r.csv:2:1:");
  EXPECT_EQ(ErrorOf("judge,pair,left,right,preferred\n1,x,a,b,a\n1,x,a,b,c\n").substr(0, 10),
            "r.csv:3:9:");
  EXPECT_EQ(ErrorOf("judge,pair,left,right,preferred\n1,x,a,a,a\n").substr(0, 10), "r.csv:2:7:");
  EXPECT_EQ(ErrorOf("judge,pair,left,right,preferred\n1,x,a,b\n").substr(0, 10), "r.csv:2:8:");
  EXPECT_EQ(ErrorOf("judge,pair,left,right,preferred\n1,x,\"a,b,a\n").substr(0, 10), "r.csv:2:5:");
}

TEST(PairedComparisonsCsv, ReadsTheExampleSheet) {
  const std::filesystem::path path =
      testing::SourceDir() / "tests/solver/data/thurstone_example.csv";
  const PairedComparisons data = PairedComparisons::ReadCsv(path);
  ASSERT_EQ(data.size(), 8);
  EXPECT_EQ(data.judges().size(), 26u);
  EXPECT_EQ(data.judgements().size(), 26u * 28u);
  ThurstoneOptions options;
  options.bootstrap = 200;
  const ThurstoneResult r = FitThurstone(data, options);
  EXPECT_EQ(r.mosteller_dof, 21);
  EXPECT_GT(r.mosteller_p, 0.01);
  // The sheet was drawn from Case V with Aa −0.55, Ab 0.15, Ba 0.2, Bb 0.25, Ca −0.5, Cb 0.45,
  // Da −0.45, Db 0.45 (26 judges, as for Für Elise in the paper).
  const auto at = [&](const std::string& name) {
    for (int i = 0; i < data.size(); ++i) {
      if (data.patterns()[i] == name) return r.scale(i);
    }
    ADD_FAILURE() << name;
    return 0.0;
  };
  EXPECT_GT(at("Db"), at("Ca"));
  EXPECT_GT(at("Cb"), at("Aa"));
  EXPECT_LT(at("Aa"), at("Ab"));
}

}  // namespace
}  // namespace ph::solver
