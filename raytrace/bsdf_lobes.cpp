// Diffuse, conductor and thin-dielectric lobes, and the warps they sample with.
#include "raytrace/bsdf.h"

namespace ph::raytrace {

Vec2 SampleUniformDisk(Vec2 u) {
  // Shirley–Chiu concentric map keeps the strata of u.
  const float ox = 2 * u.x - 1, oy = 2 * u.y - 1;
  if (ox == 0 && oy == 0) return {0, 0};
  if (std::abs(ox) > std::abs(oy)) {
    // θ = π/4 · oy/ox.
    const SinCos t = SinCosQuarterPi(kPi / 4 * (oy / ox));
    return {ox * t.c, ox * t.s};
  }
  // θ = π/2 − φ with φ = π/4 · ox/oy: cos θ = sin φ, sin θ = cos φ.
  const SinCos f = SinCosQuarterPi(kPi / 4 * (ox / oy));
  return {oy * f.s, oy * f.c};
}

Vec3 SampleCosineHemisphere(Vec2 u) {
  const Vec2 d = SampleUniformDisk(u);
  const float z = std::sqrt(std::max(0.0f, 1 - d.x * d.x - d.y * d.y));
  return {d.x, d.y, z};
}

Vec3 SampleUniformSphere(Vec2 u) {
  const float z = 1 - 2 * u.x;
  const float r = std::sqrt(std::max(0.0f, 1 - z * z));
  const SinCos phi = SinCosTurns(u.y);
  return {r * phi.c, r * phi.s, z};
}

Vec3 SampleUniformCone(Vec2 u, float cos_max) {
  const float cos_t = (1 - u.x) + u.x * cos_max;
  const float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
  const SinCos phi = SinCosTurns(u.y);
  return {sin_t * phi.c, sin_t * phi.s, cos_t};
}

// --- Diffuse ---

Color DiffuseLobe::Eval(const Vec3& wo, const Vec3& wi) const {
  if (!SameHemisphere(wo, wi)) return {};
  return r * kInvPi;
}

float DiffuseLobe::Pdf(const Vec3& wo, const Vec3& wi) const {
  if (!SameHemisphere(wo, wi)) return 0;
  return CosineHemispherePdf(AbsCosTheta(wi));
}

std::optional<BsdfSample> DiffuseLobe::Sample(const Vec3& wo, float, Vec2 u) const {
  Vec3 wi = SampleCosineHemisphere(u);
  if (wo.z < 0) wi.z = -wi.z;
  const float pdf = CosineHemispherePdf(AbsCosTheta(wi));
  if (pdf == 0) return std::nullopt;
  return BsdfSample{r * kInvPi, wi, pdf, kReflection | kDiffuse};
}

// --- Conductor (pbrt-v4 §9.6.2) ---

Color ConductorLobe::Eval(const Vec3& wo, const Vec3& wi) const {
  if (!SameHemisphere(wo, wi) || distrib.EffectivelySmooth()) return {};
  const float cos_o = AbsCosTheta(wo), cos_i = AbsCosTheta(wi);
  if (cos_i == 0 || cos_o == 0) return {};
  Vec3 wm = wi + wo;
  if (LengthSquared(wm) == 0) return {};
  wm = Normalize(wm);
  const Color f = FrConductor(AbsDot(wo, wm), eta, k);
  return distrib.D(wm) * f * distrib.G(wo, wi) / (4 * cos_i * cos_o);
}

float ConductorLobe::Pdf(const Vec3& wo, const Vec3& wi) const {
  if (!SameHemisphere(wo, wi) || distrib.EffectivelySmooth()) return 0;
  Vec3 wm = wo + wi;
  if (LengthSquared(wm) == 0) return 0;
  wm = FaceForward(Normalize(wm), Vec3(0, 0, 1));
  return distrib.Pdf(wo, wm) / (4 * AbsDot(wo, wm));
}

std::optional<BsdfSample> ConductorLobe::Sample(const Vec3& wo, float, Vec2 u) const {
  if (distrib.EffectivelySmooth()) {
    const Vec3 wi(-wo.x, -wo.y, wo.z);
    const float cos_i = AbsCosTheta(wi);
    if (cos_i == 0) return std::nullopt;
    return BsdfSample{FrConductor(cos_i, eta, k) / cos_i, wi, 1, kReflection | kSpecular};
  }
  if (wo.z == 0) return std::nullopt;
  // Sample in the upper hemisphere and mirror back, so both faces reflect.
  const float side = wo.z < 0 ? -1.0f : 1.0f;
  const Vec3 wo_up(wo.x, wo.y, wo.z * side);
  const Vec3 wm = distrib.SampleWm(wo_up, u);
  Vec3 wi = Reflect(wo_up, wm);
  if (wi.z <= 0) return std::nullopt;
  const float pdf = distrib.Pdf(wo_up, wm) / (4 * AbsDot(wo_up, wm));
  if (!(pdf > 0)) return std::nullopt;
  const float cos_o = AbsCosTheta(wo), cos_i = AbsCosTheta(wi);
  const Color f = distrib.D(wm) * FrConductor(AbsDot(wo_up, wm), eta, k) * distrib.G(wo_up, wi) /
                  (4 * cos_i * cos_o);
  wi.z *= side;
  return BsdfSample{f, wi, pdf, kReflection | kGlossy};
}

// --- Thin dielectric (pbrt-v4 §9.5.1) ---

std::optional<BsdfSample> ThinDielectricLobe::Sample(const Vec3& wo, float uc, Vec2) const {
  float r = FrDielectric(AbsCosTheta(wo), eta);
  float t = 1 - r;
  // Sum the light bouncing between the two faces: R' = R + T²R / (1 − R²).
  if (r < 1) {
    r += t * t * r / (1 - r * r);
    t = 1 - r;
  }
  const float cos_o = AbsCosTheta(wo);
  if (cos_o == 0) return std::nullopt;
  if (uc < r / (r + t)) {
    return BsdfSample{Color(r / cos_o), Vec3(-wo.x, -wo.y, wo.z), r / (r + t),
                      kReflection | kSpecular};
  }
  return BsdfSample{Color(t / cos_o), -wo, t / (r + t), kTransmission | kSpecular};
}

}  // namespace ph::raytrace
