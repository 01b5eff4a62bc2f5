// BSDF lobes (diffuse, GGX conductor and dielectric, clear coat, thin dielectric) and the
// per-hit Bsdf that places one in the shading frame. Every Sample returns value and pdf and
// is paired with Eval and Pdf (tested by χ² in tests/raytrace/bsdf_test.cpp).
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <variant>

#include "raytrace/microfacet.h"
#include "raytrace/vec.h"

namespace ph::raytrace {

enum BsdfFlags : uint8_t {
  kReflection = 1,
  kTransmission = 2,
  kDiffuse = 4,
  kGlossy = 8,
  kSpecular = 16,
};

// A sampled direction: f (1/sr), pdf (1/sr, or the discrete probability of a delta lobe),
// wi in the same frame as the wo given, and the relative IOR crossed (1 for reflection).
struct BsdfSample {
  Color f;
  Vec3 wi;
  float pdf = 0;
  uint8_t flags = 0;
  float eta = 1;
  bool IsSpecular() const { return flags & kSpecular; }
  bool IsTransmission() const { return flags & kTransmission; }
};

// In all lobes below, wo and wi are unit vectors in the local frame (z = shading normal),
// `uc` picks a lobe and `u` is a 2-D sample in [0, 1)².

// Lambertian reflection with albedo r, on both sides of the surface.
struct DiffuseLobe {
  Color r;
  Color Eval(const Vec3& wo, const Vec3& wi) const;
  float Pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u) const;
};

// A rough (or smooth) metal: GGX reflection with the complex Fresnel of eta + i k.
struct ConductorLobe {
  TrowbridgeReitz distrib;
  Color eta, k;
  Color Eval(const Vec3& wo, const Vec3& wi) const;
  float Pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u) const;
};

// A rough (or smooth) dielectric interface, reflection and refraction, IOR eta inside over
// outside (the normal points outside). Radiance transport: transmission scales by 1/eta².
struct DielectricLobe {
  TrowbridgeReitz distrib;
  float eta;
  Color Eval(const Vec3& wo, const Vec3& wi) const;
  float Pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u) const;
};

// A thin dielectric sheet (both faces smooth, inter-reflections summed): delta reflection and
// straight-through transmission (pbrt-v4 §9.5.1).
struct ThinDielectricLobe {
  float eta;
  Color Eval(const Vec3&, const Vec3&) const { return {}; }
  float Pdf(const Vec3&, const Vec3&) const { return 0; }
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u) const;
};

// A clear coat (GGX dielectric interface of IOR eta) over a Lambertian base of albedo `base`:
// f = f_coat + (1 − F(θo))(1 − F(θi)) base / (π eta² (1 − base F̄_int)), where F̄_int is the
// hemispherical average of internal reflection; light bouncing between base and coat is
// summed as a geometric series, so a white base under a smooth coat conserves energy.
struct CoatedLobe {
  TrowbridgeReitz distrib;
  float eta;
  Color base;
  float fbar_internal;  // from InternalFresnelAverage(eta), computed when the material is built
  // What EvalPdf and Sample compute of wo alone: the coat's Fresnel reflectance F(θo), the
  // probability of sampling the coat, and Λ(wo) (0 for a smooth coat, which never uses it).
  // A path vertex's light samples and BSDF sample share them (Bsdf::Prepare).
  struct Outgoing {
    float fo, ps, lambda_o;
  };
  Outgoing Prepare(const Vec3& wo) const;
  Color Eval(const Vec3& wo, const Vec3& wi) const;
  float Pdf(const Vec3& wo, const Vec3& wi) const;
  // Eval and Pdf at once, sharing the Fresnel terms, D and Λ(wo): the same numbers, cheaper.
  Color EvalPdf(const Vec3& wo, const Vec3& wi, float* pdf) const;
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u) const;
  // The same with Prepare(wo) given: the same numbers.
  Color EvalPdf(const Vec3& wo, const Vec3& wi, const Outgoing& prepared, float* pdf) const;
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u,
                                   const Outgoing& prepared) const;

 private:
  float SpecularProbability(float cos_o) const;
};

// 2 ∫ F(cos θ, 1/eta) cos θ dcos θ: the cosine-weighted internal reflectance of a coat.
float InternalFresnelAverage(float eta);

using Lobe =
    std::variant<DiffuseLobe, ConductorLobe, DielectricLobe, ThinDielectricLobe, CoatedLobe>;

// A lobe in a world-space shading frame, with the geometric normal to stop light leaks.
class Bsdf {
 public:
  Bsdf(const Lobe& lobe, const Frame& shading, const Vec3& ng)
      : lobe_(lobe), frame_(shading), ng_(ng) {}

  // f(wo, wi) for world directions (both pointing away from the surface), 1/sr.
  Color Eval(const Vec3& wo, const Vec3& wi) const;
  float Pdf(const Vec3& wo, const Vec3& wi) const;
  // Eval, with *pdf = Pdf(wo, wi): one change of frame, and the lobes share their terms.
  Color EvalPdf(const Vec3& wo, const Vec3& wi, float* pdf) const;
  // wi of the result is in world space.
  std::optional<BsdfSample> Sample(const Vec3& wo, float uc, Vec2 u) const;

  // wo with what every call at a path vertex computes of it, its shading-frame coordinates and
  // its side of ng, so that the vertex's light samples and its BSDF sample share them. The
  // overloads taking it give the same numbers as those taking wo.
  // A clear coat's terms of wo are computed here once too (about 110 instructions each time
  // the coat is evaluated or sampled at the vertex).
  struct Outgoing {
    Vec3 local;
    float dot_ng;
    CoatedLobe::Outgoing coat{};  // set when the lobe is a CoatedLobe
  };
  Outgoing Prepare(const Vec3& wo) const {
    Outgoing out{frame_.ToLocal(wo), Dot(wo, ng_)};
    if (const auto* coat = std::get_if<CoatedLobe>(&lobe_)) out.coat = coat->Prepare(out.local);
    return out;
  }
  Color EvalPdf(const Outgoing& wo, const Vec3& wi, float* pdf) const;
  std::optional<BsdfSample> Sample(const Outgoing& wo, float uc, Vec2 u) const;
  // The unit normal of the hemisphere about the shading normal on wo's side when the lobe
  // only reflects (diffuse, conductor, clear coat): f is zero for any wi outside it. Zero
  // when the lobe also transmits.
  Vec3 ReflectionHemisphere(const Outgoing& wo) const {
    if (std::holds_alternative<DielectricLobe>(lobe_) ||
        std::holds_alternative<ThinDielectricLobe>(lobe_)) {
      return Vec3(0);
    }
    return wo.local.z < 0 ? -frame_.n : frame_.n;
  }
  // False when Sample ignores its `uc` (a diffuse or conductor lobe, which has one way to
  // scatter): the caller can skip drawing it.
  bool UsesLobeChoice() const {
    return !std::holds_alternative<DiffuseLobe>(lobe_) &&
           !std::holds_alternative<ConductorLobe>(lobe_);
  }
  // True when every lobe is a delta: light sampling cannot help.
  bool IsSpecular() const;
  // Hemispherical reflectance estimate for the albedo AOV (a colour in [0, 1]).
  Color Albedo() const { return Albedo(lobe_); }
  // The same of a lobe, without placing it in a frame (the first hit's AOV).
  static Color Albedo(const Lobe& lobe);
  const Frame& frame() const { return frame_; }

 private:
  Lobe lobe_;
  Frame frame_;
  Vec3 ng_;
};

// The sine and cosine of an angle.
struct SinCos {
  float s, c;
};
// sin and cos of |a| <= π/4 rad (Cephes' sinf/cosf polynomials, within 2 ulp there): the
// warps' angles come from samples in [0, 1), so they need no general range reduction, and a
// libm sincosf call was about 90 instructions in the renderer's profile.
inline SinCos SinCosQuarterPi(float a) {
  const float z = a * a;
  const float s = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * a + a;
  const float c =
      ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
      0.5f * z + 1;
  return {s, c};
}
// sin and cos of 2π·turns for |turns| < 2^20, reduced to a quarter turn without rounding
// error (4·turns and its distance to the nearest integer are exact in float).
inline SinCos SinCosTurns(float turns) {
  const float t = 4 * turns;
  const int q = static_cast<int>(t + (t >= 0 ? 0.5f : -0.5f));
  const SinCos r = SinCosQuarterPi((t - static_cast<float>(q)) * (kPi / 2));
  // Turned by q quarter turns without a branch (a switch on q & 3 mispredicted 4 times in 5
  // under callgrind's branch simulation on the benchmark scene): odd q swaps sin and cos, and
  // the sign bits flip as (s, c), (c, −s), (−s, −c), (−c, s) for q & 3 = 0..3. The same bits
  // as the switch: the swaps and negations are exact.
  const uint32_t odd = 0u - static_cast<uint32_t>(q & 1);
  const uint32_t s_bits = std::bit_cast<uint32_t>(r.s), c_bits = std::bit_cast<uint32_t>(r.c);
  const uint32_t sin_sign = static_cast<uint32_t>((q >> 1) & 1) << 31;
  const uint32_t cos_sign = static_cast<uint32_t>(((q + 1) >> 1) & 1) << 31;
  return {std::bit_cast<float>(((s_bits & ~odd) | (c_bits & odd)) ^ sin_sign),
          std::bit_cast<float>(((c_bits & ~odd) | (s_bits & odd)) ^ cos_sign)};
}

// Uniform and cosine-weighted warps of [0, 1)² with their pdfs.
Vec2 SampleUniformDisk(Vec2 u);
Vec3 SampleCosineHemisphere(Vec2 u);
inline float CosineHemispherePdf(float cos_theta) {
  return cos_theta * kInvPi;
}
Vec3 SampleUniformSphere(Vec2 u);
inline float UniformSpherePdf() {
  return 1 / (4 * kPi);
}
// Uniform direction in the cone of half-angle acos(cos_max) about +z.
Vec3 SampleUniformCone(Vec2 u, float cos_max);
inline float UniformConePdf(float cos_max) {
  return 1 / (2 * kPi * (1 - cos_max));
}
inline float PowerHeuristic(float f, float g) {
  return f * f == 0 ? 0 : (f * f) / (f * f + g * g);
}

}  // namespace ph::raytrace
