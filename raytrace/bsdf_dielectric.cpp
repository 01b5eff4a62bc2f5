// The rough dielectric (GGX reflection and refraction) and the clear coat over a diffuse base.
#include <cmath>

#include "raytrace/bsdf.h"

namespace ph::raytrace {
namespace {

float Sqr(float x) {
  return x * x;
}

// The generalised half vector of wo and wi (Walter et al. 2007, Eq. 16), facing +z, and the
// relative IOR of the event; false when the pair cannot come from one microfacet.
bool HalfVector(const Vec3& wo, const Vec3& wi, float eta, Vec3* wm, float* etap) {
  const float cos_o = CosTheta(wo), cos_i = CosTheta(wi);
  const bool reflect = cos_i * cos_o > 0;
  *etap = reflect ? 1 : (cos_o > 0 ? eta : 1 / eta);
  Vec3 m = wi * *etap + wo;
  if (cos_i == 0 || cos_o == 0 || LengthSquared(m) == 0) return false;
  m = FaceForward(Normalize(m), Vec3(0, 0, 1));
  // Back-facing microfacets contribute nothing.
  if (Dot(m, wi) * cos_i < 0 || Dot(m, wo) * cos_o < 0) return false;
  *wm = m;
  return true;
}

}  // namespace

// --- Dielectric (pbrt-v4 §9.7) ---

Color DielectricLobe::Eval(const Vec3& wo, const Vec3& wi) const {
  if (eta == 1 || distrib.EffectivelySmooth()) return {};
  Vec3 wm;
  float etap;
  if (!HalfVector(wo, wi, eta, &wm, &etap)) return {};
  const float f = FrDielectric(Dot(wo, wm), eta);
  const float cos_o = CosTheta(wo), cos_i = CosTheta(wi);
  if (etap == 1) {
    return Color(distrib.D(wm) * distrib.G(wo, wi) * f / std::abs(4 * cos_i * cos_o));
  }
  const float denom = Sqr(Dot(wi, wm) + Dot(wo, wm) / etap) * cos_i * cos_o;
  float ft =
      distrib.D(wm) * (1 - f) * distrib.G(wo, wi) * std::abs(Dot(wi, wm) * Dot(wo, wm) / denom);
  ft /= Sqr(etap);
  return Color(ft);
}

float DielectricLobe::Pdf(const Vec3& wo, const Vec3& wi) const {
  if (eta == 1 || distrib.EffectivelySmooth()) return 0;
  Vec3 wm;
  float etap;
  if (!HalfVector(wo, wi, eta, &wm, &etap)) return 0;
  const float r = FrDielectric(Dot(wo, wm), eta);
  const float t = 1 - r;
  if (etap == 1) return distrib.Pdf(wo, wm) / (4 * AbsDot(wo, wm)) * r / (r + t);
  const float denom = Sqr(Dot(wi, wm) + Dot(wo, wm) / etap);
  const float dwm_dwi = AbsDot(wi, wm) / denom;
  return distrib.Pdf(wo, wm) * dwm_dwi * t / (r + t);
}

std::optional<BsdfSample> DielectricLobe::Sample(const Vec3& wo, float uc, Vec2 u) const {
  if (eta == 1 || distrib.EffectivelySmooth()) {
    // Specular: reflect or refract with the Fresnel probabilities.
    const float r = FrDielectric(CosTheta(wo), eta), t = 1 - r;
    if (uc < r / (r + t)) {
      const Vec3 wi(-wo.x, -wo.y, wo.z);
      return BsdfSample{Color(r / AbsCosTheta(wi)), wi, r / (r + t), kReflection | kSpecular};
    }
    Vec3 wi;
    float etap;
    if (!Refract(wo, Vec3(0, 0, 1), eta, &etap, &wi)) return std::nullopt;
    const float ft = t / AbsCosTheta(wi) / Sqr(etap);
    return BsdfSample{Color(ft), wi, t / (r + t), kTransmission | kSpecular, etap};
  }
  // Rough: a visible microfacet normal, then Fresnel chooses reflection or refraction.
  if (wo.z == 0) return std::nullopt;
  const Vec3 wm = distrib.SampleWm(wo, u);
  const float r = FrDielectric(Dot(wo, wm), eta), t = 1 - r;
  if (uc < r / (r + t)) {
    const Vec3 wi = Reflect(wo, wm);
    if (!SameHemisphere(wo, wi)) return std::nullopt;
    const float pdf = distrib.Pdf(wo, wm) / (4 * AbsDot(wo, wm)) * r / (r + t);
    if (!(pdf > 0)) return std::nullopt;
    const float f =
        distrib.D(wm) * distrib.G(wo, wi) * r / std::abs(4 * CosTheta(wi) * CosTheta(wo));
    return BsdfSample{Color(f), wi, pdf, kReflection | kGlossy};
  }
  Vec3 wi;
  float etap;
  if (!Refract(wo, wm, eta, &etap, &wi)) return std::nullopt;
  if (SameHemisphere(wo, wi) || wi.z == 0) return std::nullopt;
  const float denom = Sqr(Dot(wi, wm) + Dot(wo, wm) / etap);
  const float dwm_dwi = AbsDot(wi, wm) / denom;
  const float pdf = distrib.Pdf(wo, wm) * dwm_dwi * t / (r + t);
  if (!(pdf > 0)) return std::nullopt;
  float ft = t * distrib.D(wm) * distrib.G(wo, wi) *
             std::abs(Dot(wi, wm) * Dot(wo, wm) / (CosTheta(wi) * CosTheta(wo) * denom));
  ft /= Sqr(etap);
  return BsdfSample{Color(ft), wi, pdf, kTransmission | kGlossy, etap};
}

// --- Clear coat over a diffuse base ---

float InternalFresnelAverage(float eta) {
  // Midpoint rule in cos θ; smooth enough that 512 steps give 4 digits.
  constexpr int kSteps = 512;
  double sum = 0;
  for (int i = 0; i < kSteps; ++i) {
    const float c = (i + 0.5f) / kSteps;
    sum += FrDielectric(-c, eta) * c;
  }
  return static_cast<float>(2 * sum / kSteps);
}

float CoatedLobe::SpecularProbability(float cos_o) const {
  const float f = FrDielectric(cos_o, eta);
  const float base_weight = (1 - f) * Luminance(base);
  return std::clamp(f / (f + base_weight + 1e-6f), 0.1f, 0.9f);
}

Color CoatedLobe::Eval(const Vec3& wo_in, const Vec3& wi_in) const {
  if (!SameHemisphere(wo_in, wi_in)) return {};
  // Two-sided: evaluate in the upper hemisphere.
  const Vec3 wo(wo_in.x, wo_in.y, std::abs(wo_in.z)), wi(wi_in.x, wi_in.y, std::abs(wi_in.z));
  const float fo = FrDielectric(wo.z, eta), fi = FrDielectric(wi.z, eta);
  Color f = (1 - fo) * (1 - fi) / (kPi * eta * eta) * base / (Color(1) - base * fbar_internal);
  if (!distrib.EffectivelySmooth()) {
    Vec3 wm = wo + wi;
    if (LengthSquared(wm) > 0) {
      wm = Normalize(wm);
      const float fr = FrDielectric(Dot(wo, wm), eta);
      f += Color(distrib.D(wm) * distrib.G(wo, wi) * fr / (4 * wo.z * wi.z));
    }
  }
  return f;
}

float CoatedLobe::Pdf(const Vec3& wo_in, const Vec3& wi_in) const {
  if (!SameHemisphere(wo_in, wi_in)) return 0;
  const Vec3 wo(wo_in.x, wo_in.y, std::abs(wo_in.z)), wi(wi_in.x, wi_in.y, std::abs(wi_in.z));
  const float ps = SpecularProbability(wo.z);
  float pdf = (1 - ps) * CosineHemispherePdf(wi.z);
  if (!distrib.EffectivelySmooth()) {
    Vec3 wm = wo + wi;
    if (LengthSquared(wm) > 0) {
      wm = Normalize(wm);
      pdf += ps * distrib.Pdf(wo, wm) / (4 * AbsDot(wo, wm));
    }
  }
  return pdf;
}

CoatedLobe::Outgoing CoatedLobe::Prepare(const Vec3& wo_in) const {
  const Vec3 wo(wo_in.x, wo_in.y, std::abs(wo_in.z));
  // F(θo) and the coat's sampling probability as SpecularProbability computes them.
  const float fo = FrDielectric(wo.z, eta);
  const float ps = std::clamp(fo / (fo + (1 - fo) * Luminance(base) + 1e-6f), 0.1f, 0.9f);
  return {fo, ps, distrib.EffectivelySmooth() ? 0.0f : distrib.Lambda(wo)};
}

Color CoatedLobe::EvalPdf(const Vec3& wo_in, const Vec3& wi_in, float* pdf_out) const {
  return EvalPdf(wo_in, wi_in, Prepare(wo_in), pdf_out);
}

Color CoatedLobe::EvalPdf(const Vec3& wo_in, const Vec3& wi_in, const Outgoing& prepared,
                          float* pdf_out) const {
  *pdf_out = 0;
  if (!SameHemisphere(wo_in, wi_in)) return {};
  // The terms of Eval and Pdf above, each computed once, in the same order of operations.
  const Vec3 wo(wo_in.x, wo_in.y, std::abs(wo_in.z)), wi(wi_in.x, wi_in.y, std::abs(wi_in.z));
  const float fo = prepared.fo, fi = FrDielectric(wi.z, eta);
  const float ps = prepared.ps;
  Color f = (1 - fo) * (1 - fi) / (kPi * eta * eta) * base / (Color(1) - base * fbar_internal);
  float pdf = (1 - ps) * CosineHemispherePdf(wi.z);
  if (!distrib.EffectivelySmooth()) {
    Vec3 wm = wo + wi;
    if (LengthSquared(wm) > 0) {
      wm = Normalize(wm);
      const float d = distrib.D(wm);
      const float lambda_o = prepared.lambda_o, lambda_i = distrib.Lambda(wi);
      const float fr = FrDielectric(Dot(wo, wm), eta);
      const float g = 1 / (1 + lambda_o + lambda_i);
      f += Color(d * g * fr / (4 * wo.z * wi.z));
      const float cos_om = AbsDot(wo, wm);
      const float visible = 1 / (1 + lambda_o) / AbsCosTheta(wo) * d * cos_om;
      pdf += ps * visible / (4 * cos_om);
    }
  }
  *pdf_out = pdf;
  return f;
}

std::optional<BsdfSample> CoatedLobe::Sample(const Vec3& wo_in, float uc, Vec2 u) const {
  return Sample(wo_in, uc, u, Prepare(wo_in));
}

std::optional<BsdfSample> CoatedLobe::Sample(const Vec3& wo_in, float uc, Vec2 u,
                                             const Outgoing& prepared) const {
  if (wo_in.z == 0) return std::nullopt;
  const float side = wo_in.z < 0 ? -1.0f : 1.0f;
  const Vec3 wo(wo_in.x, wo_in.y, std::abs(wo_in.z));
  const float ps = prepared.ps;  // SpecularProbability(wo.z)
  Vec3 wi;
  if (uc < ps) {
    if (distrib.EffectivelySmooth()) {
      // The delta lobe of a smooth coat: its probability is the discrete ps.
      const float fr = prepared.fo;
      return BsdfSample{Color(fr / wo.z), Vec3(-wo.x, -wo.y, wo_in.z), ps, kReflection | kSpecular};
    }
    wi = Reflect(wo, distrib.SampleWm(wo, u));
    if (wi.z <= 0) return std::nullopt;
  } else {
    wi = SampleCosineHemisphere(u);
  }
  wi.z *= side;
  float pdf;
  const Color f = EvalPdf(wo_in, wi, prepared, &pdf);
  if (pdf == 0) return std::nullopt;
  const bool glossy = uc < ps;
  return BsdfSample{f, wi, pdf, static_cast<uint8_t>(kReflection | (glossy ? kGlossy : kDiffuse))};
}

}  // namespace ph::raytrace
