// Every BSDF lobe: χ² test of Sample against Pdf, pdf/eval consistency, energy conservation.
#include "raytrace/bsdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "raytrace/material.h"

namespace ph::raytrace {
namespace {

// Regularised lower incomplete gamma P(a, x) (series or continued fraction, Numerical
// Recipes §6.2), for the χ² survival function.
double GammaP(double a, double x) {
  if (x <= 0) return 0;
  const double gln = std::lgamma(a);
  if (x < a + 1) {
    double ap = a, sum = 1 / a, del = sum;
    for (int n = 0; n < 1000; ++n) {
      ap += 1;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-12) break;
    }
    return sum * std::exp(-x + a * std::log(x) - gln);
  }
  double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-12) break;
  }
  return 1 - std::exp(-x + a * std::log(x) - gln) * h;
}

struct Case {
  std::string name;
  Lobe lobe;
  bool has_delta = false;  // a delta lobe beside the continuous one
};

Vec3 Direction(float cos_theta, float phi) {
  const float s = std::sqrt(std::max(0.0f, 1 - cos_theta * cos_theta));
  return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}

std::vector<Case> Cases() {
  const float fbar = InternalFresnelAverage(1.5f);
  return {
      {"diffuse", DiffuseLobe{Color(0.7f)}},
      {"conductor_rough", ConductorLobe{TrowbridgeReitz(0.3f, 0.3f), Color(0.2f), Color(3)}},
      {"conductor_aniso", ConductorLobe{TrowbridgeReitz(0.15f, 0.5f), Color(1.2f), Color(2)}},
      {"dielectric_rough", DielectricLobe{TrowbridgeReitz(0.3f, 0.3f), 1.5f}},
      {"dielectric_very_rough", DielectricLobe{TrowbridgeReitz(0.7f, 0.7f), 1.33f}},
      {"coated_rough", CoatedLobe{TrowbridgeReitz(0.2f, 0.2f), 1.5f, Color(0.6f), fbar}},
      {"coated_dark", CoatedLobe{TrowbridgeReitz(0.05f, 0.05f), 1.5f, Color(0.02f), fbar}},
      // A smooth coat mixes a delta lobe with the diffuse base: the continuous part is tested
      // and the delta lobe must be picked with the probability the pdf leaves out.
      {"coated_smooth", CoatedLobe{TrowbridgeReitz(0, 0), 1.5f, Color(0.5f), fbar}, true},
  };
}

// Bins over (cos θ ∈ [−1, 1], φ ∈ [0, 2π)); expected counts from the pdf integrated by a
// midpoint rule inside each bin; bins expecting fewer than 5 are pooled (Nori's test).
void ChiSquare(const Case& c, const Vec3& wo, uint32_t seed) {
  constexpr int kTheta = 20, kPhi = 40, kSamples = 200000, kSub = 12;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0, 1);
  std::vector<double> observed(kTheta * kPhi, 0), expected(kTheta * kPhi, 0);
  int specular = 0;
  for (int i = 0; i < kSamples; ++i) {
    const float uc = uni(rng);
    const Vec2 u{uni(rng), uni(rng)};
    const auto s = std::visit([&](const auto& l) { return l.Sample(wo, uc, u); }, c.lobe);
    if (!s) continue;
    if (s->IsSpecular()) {
      ++specular;
      continue;
    }
    // pdf and f agree with Pdf and Eval in the sampled direction.
    const float pdf = std::visit([&](const auto& l) { return l.Pdf(wo, s->wi); }, c.lobe);
    const Color f = std::visit([&](const auto& l) { return l.Eval(wo, s->wi); }, c.lobe);
    ASSERT_NEAR(pdf, s->pdf, 2e-3f * s->pdf + 1e-5f) << c.name;
    ASSERT_NEAR(f.y, s->f.y, 2e-3f * s->f.y + 1e-5f) << c.name;
    const float ct = std::clamp(s->wi.z, -1.0f, 1.0f);
    float phi = std::atan2(s->wi.y, s->wi.x);
    if (phi < 0) phi += 2 * kPi;
    const int bt = std::min(static_cast<int>((ct + 1) / 2 * kTheta), kTheta - 1);
    const int bp = std::min(static_cast<int>(phi / (2 * kPi) * kPhi), kPhi - 1);
    observed[bt * kPhi + bp] += 1;
  }
  const double continuous = [&] {
    double sum = 0;
    for (int i = 0; i < 4000; ++i) {
      const float ct = -1 + 2 * (i / 40 + 0.5f) / 100, phi = 2 * kPi * (i % 40 + 0.5f) / 40;
      sum += std::visit([&](const auto& l) { return l.Pdf(wo, Direction(ct, phi)); }, c.lobe);
    }
    return sum * 4 * kPi / 4000;
  }();
  if (c.has_delta) {
    // The delta lobe takes the probability mass the continuous pdf leaves out.
    const double expected_specular = (1 - continuous) * kSamples;
    EXPECT_NEAR(specular, expected_specular, 5 * std::sqrt(expected_specular) + 0.005 * kSamples)
        << c.name;
  } else {
    EXPECT_EQ(specular, 0) << c.name;
  }
  const double cell = (2.0 / kTheta) * (2 * kPi / kPhi) / (kSub * kSub);
  double integral = 0;
  for (int bt = 0; bt < kTheta; ++bt) {
    for (int bp = 0; bp < kPhi; ++bp) {
      double sum = 0;
      for (int i = 0; i < kSub; ++i) {
        for (int j = 0; j < kSub; ++j) {
          const float ct = -1 + 2.0f * (bt + (i + 0.5f) / kSub) / kTheta;
          const float phi = 2 * kPi * (bp + (j + 0.5f) / kSub) / kPhi;
          sum += std::visit([&](const auto& l) { return l.Pdf(wo, Direction(ct, phi)); }, c.lobe);
        }
      }
      expected[bt * kPhi + bp] = sum * cell * kSamples;
      integral += sum * cell;
    }
  }
  // Samples may be rejected (rough lobes below the horizon), so the pdf integrates to ≤ 1.
  EXPECT_LE(integral, 1.02) << c.name;
  double chi2 = 0, pooled_obs = 0, pooled_exp = 0;
  int dof = -1;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5) {
      pooled_obs += observed[i];
      pooled_exp += expected[i];
    } else {
      chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
      ++dof;
    }
  }
  if (pooled_exp >= 5) {
    chi2 += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
    ++dof;
  } else {
    // Too few expected in the pooled bins to test; but there must not be many samples there.
    EXPECT_LT(pooled_obs, 30) << c.name;
  }
  const double p_value = 1 - GammaP(dof / 2.0, chi2 / 2);
  // Bonferroni over all cases and directions tested.
  EXPECT_GT(p_value, 0.01 / 40) << c.name << " wo.z=" << wo.z << " chi2=" << chi2 << " dof=" << dof;
}

TEST(BsdfChiSquare, SamplingMatchesPdf) {
  uint32_t seed = 1;
  for (const Case& c : Cases()) {
    for (float cos_o : {0.9f, 0.4f, -0.7f}) {
      ChiSquare(c, Normalize(Direction(cos_o, 0.7f)), seed++);
    }
  }
}

// ∫ f cos dωi ≤ 1 for every wo (by importance sampling), and for a white diffuse base under
// a smooth coat, exactly 1.
double Albedo(const Lobe& lobe, const Vec3& wo, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0, 1);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const float uc = uni(rng);
    const Vec2 u{uni(rng), uni(rng)};
    const auto s = std::visit([&](const auto& l) { return l.Sample(wo, uc, u); }, lobe);
    if (s) sum += Luminance(s->f) * AbsCosTheta(s->wi) / s->pdf;
  }
  return sum / n;
}

TEST(BsdfEnergy, NoLobeCreatesEnergy) {
  const float fbar = InternalFresnelAverage(1.5f);
  std::vector<Case> cases = Cases();
  cases.push_back(
      {"conductor_white_smooth", ConductorLobe{TrowbridgeReitz(0, 0), Color(1e-3f), Color(1e3f)}});
  cases.push_back({"dielectric_smooth", DielectricLobe{TrowbridgeReitz(0, 0), 1.5f}});
  cases.push_back({"thin_dielectric", ThinDielectricLobe{1.5f}});
  cases.push_back({"coated_white_smooth", CoatedLobe{TrowbridgeReitz(0, 0), 1.5f, Color(1), fbar}});
  cases.push_back(
      {"coated_white_rough", CoatedLobe{TrowbridgeReitz(0.4f, 0.4f), 1.5f, Color(1), fbar}});
  for (const Case& c : cases) {
    for (float cos_o : {1.0f, 0.7f, 0.3f, 0.05f}) {
      const double a = Albedo(c.lobe, Direction(cos_o, 0.3f), 100000, 9);
      EXPECT_LE(a, 1.01) << c.name << " cos_o=" << cos_o;
      EXPECT_GT(a, 0) << c.name;
    }
  }
}

TEST(BsdfEnergy, LosslessLobesConserveEnergy) {
  const float fbar = InternalFresnelAverage(1.5f);
  // A smooth dielectric reflects R and transmits T = 1 − R; transmitted radiance carries
  // the 1/η² of the squeezed solid angle, so undo it to count energy.
  const DielectricLobe glass{TrowbridgeReitz(0, 0), 1.5f};
  const Vec3 wo = Direction(0.6f, 0.2f);
  const auto r = glass.Sample(wo, 0.0f, {0.5f, 0.5f});
  const auto t = glass.Sample(wo, 0.999f, {0.5f, 0.5f});
  ASSERT_TRUE(r && t);
  const float e = r->f.x * AbsCosTheta(r->wi) + t->f.x * AbsCosTheta(t->wi) * t->eta * t->eta;
  EXPECT_NEAR(e, 1, 1e-5);
  // Smooth coat over a white base: exactly one, whatever the angle.
  for (float cos_o : {1.0f, 0.5f, 0.1f}) {
    const double a = Albedo(CoatedLobe{TrowbridgeReitz(0, 0), 1.5f, Color(1), fbar},
                            Direction(cos_o, 0), 200000, 3);
    EXPECT_NEAR(a, 1, 0.01) << cos_o;
  }
  const ThinDielectricLobe sheet{1.5f};
  const auto sr = sheet.Sample(wo, 0.0f, {0, 0}), st = sheet.Sample(wo, 0.999f, {0, 0});
  ASSERT_TRUE(sr && st);
  EXPECT_NEAR(sr->f.x * AbsCosTheta(sr->wi) / sr->pdf, 1, 1e-5);
  EXPECT_NEAR(sr->pdf + st->pdf, 1, 1e-6);
}

// EvalPdf shares terms between Eval and Pdf; it must give exactly their numbers, through a
// tilted shading frame so the geometric-normal test takes both branches.
TEST(BsdfEvalPdf, EqualsEvalAndPdfExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uni(0, 1);
  const Vec3 ng = Normalize(Vec3(0.3f, 0.1f, 1));
  for (const Case& c : Cases()) {
    const Bsdf bsdf(c.lobe, Frame::FromZ(Vec3(0, 0, 1)), ng);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 wo = Direction(2 * uni(rng) - 1, 2 * kPi * uni(rng));
      const Vec3 wi = Direction(2 * uni(rng) - 1, 2 * kPi * uni(rng));
      float pdf = -1;
      const Color f = bsdf.EvalPdf(wo, wi, &pdf);
      const Color f_ref = bsdf.Eval(wo, wi);
      ASSERT_EQ(pdf, bsdf.Pdf(wo, wi)) << c.name;
      ASSERT_EQ(f.x, f_ref.x) << c.name;
      ASSERT_EQ(f.y, f_ref.y) << c.name;
      ASSERT_EQ(f.z, f_ref.z) << c.name;
    }
  }
}

// The warps' polynomial sine and cosine against libm in double, over several turns either
// side of zero (the reduction) and over the quarter-turn the polynomials cover.
TEST(Warps, SinCosMatchLibmToAFewUlp) {
  double worst_turns = 0, worst_quarter = 0;
  for (int i = -400000; i <= 400000; ++i) {
    const float turns = static_cast<float>(i) * 5e-6f;
    const SinCos t = SinCosTurns(turns);
    const double x = 2 * 3.14159265358979323846 * turns;
    worst_turns = std::max({worst_turns, std::abs(t.s - std::sin(x)), std::abs(t.c - std::cos(x))});
    const float a = turns * (kPi / 8);  // |a| <= π/4
    const SinCos q = SinCosQuarterPi(a);
    worst_quarter = std::max(
        {worst_quarter, std::abs(q.s - std::sin(double{a})), std::abs(q.c - std::cos(double{a}))});
  }
  EXPECT_LT(worst_turns, 2e-7);
  EXPECT_LT(worst_quarter, 2e-7);
  // Exact at the quarter turns.
  EXPECT_EQ(SinCosTurns(0).s, 0.0f);
  EXPECT_EQ(SinCosTurns(0.25f).c, 0.0f);
  EXPECT_EQ(SinCosTurns(0.5f).s, 0.0f);
  EXPECT_EQ(SinCosTurns(-0.25f).s, -1.0f);
}

TEST(Fresnel, KnownValues) {
  // Normal incidence: ((η − 1)/(η + 1))² = 0.04 for glass.
  EXPECT_NEAR(FrDielectric(1, 1.5f), 0.04f, 1e-6);
  // Total internal reflection beyond the critical angle from inside.
  EXPECT_FLOAT_EQ(FrDielectric(-0.3f, 1.5f), 1);
  // A conductor with k = 0 is a dielectric.
  EXPECT_NEAR(FrConductor(0.5f, Color(1.5f), Color(0)).x, FrDielectric(0.5f, 1.5f), 1e-5);
  // Hemispherical internal reflectance of glass (≈ 0.596, Walter et al. / pbrt).
  EXPECT_NEAR(InternalFresnelAverage(1.5f), 0.596f, 0.005f);
}

TEST(MaterialValidation, BadParametersThrowWhenBuilt) {
  MaterialParams p;
  p.name = "bad";
  p.roughness = 1.5f;
  EXPECT_THROW(Material{p}, Error);
  p.roughness = 0.5f;
  p.ior = 0.5f;
  EXPECT_THROW(Material{p}, Error);
  p.ior = 1.5f;
  p.base_color = Color(1.2f);
  EXPECT_THROW(Material{p}, Error);
  p.base_color = Color(0.5f);
  p.emission = Color(-1);
  EXPECT_THROW(Material{p}, Error);
  p.emission = Color(0);
  EXPECT_NO_THROW(Material{p});
}

}  // namespace
}  // namespace ph::raytrace
