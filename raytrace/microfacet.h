// The GGX (Trowbridge–Reitz) microfacet distribution with visible-normal sampling, and Fresnel.
#pragma once

#include <algorithm>
#include <cmath>

#include "raytrace/vec.h"

namespace ph::raytrace {

// Directions here are in the local shading frame: z is the normal, all unit length.
inline float CosTheta(const Vec3& w) {
  return w.z;
}
inline float AbsCosTheta(const Vec3& w) {
  return std::abs(w.z);
}
inline bool SameHemisphere(const Vec3& a, const Vec3& b) {
  return a.z * b.z > 0;
}
inline Vec3 Reflect(const Vec3& wo, const Vec3& n) {
  return -wo + 2 * Dot(wo, n) * n;
}

// Refracts `wi` through the interface with normal `n` and relative IOR `eta` (inside over
// outside, for n pointing outside). Returns false on total internal reflection; `etap` is
// the relative IOR actually crossed (eta, or 1/eta from the inside).
bool Refract(const Vec3& wi, Vec3 n, float eta, float* etap, Vec3* wt);

// Unpolarised Fresnel reflectance of a dielectric interface; cos_theta_i < 0 means the
// light arrives from inside. pbrt-v4 §9.3 Eq. (9.4)–(9.5).
// Inline: a clear coat evaluates it up to three times a light sample, through a call.
inline float FrDielectric(float cos_i, float eta) {
  cos_i = std::clamp(cos_i, -1.0f, 1.0f);
  if (cos_i < 0) {
    eta = 1 / eta;
    cos_i = -cos_i;
  }
  const float sin2_t = (1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return 1;
  const float cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
  const float r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return (r_parl * r_parl + r_perp * r_perp) / 2;
}

// Fresnel reflectance of a conductor with complex IOR eta + i k, per RGB channel.
Color FrConductor(float cos_theta_i, const Color& eta, const Color& k);

// Anisotropic GGX with roughness alpha_x, alpha_y (unitless, alpha = perceptual roughness²).
class TrowbridgeReitz {
 public:
  TrowbridgeReitz(float alpha_x, float alpha_y) : ax_(alpha_x), ay_(alpha_y) {}

  // Below this roughness the surface is treated as perfectly smooth (a delta lobe).
  bool EffectivelySmooth() const { return std::max(ax_, ay_) < 1e-3f; }
  // Normal distribution D(wm), per steradian of microfacet normal.
  float D(const Vec3& wm) const;
  float Lambda(const Vec3& w) const;
  float G1(const Vec3& w) const { return 1 / (1 + Lambda(w)); }
  // Height-correlated masking-shadowing G(wo, wi) (Heitz 2014, Eq. 99).
  float G(const Vec3& wo, const Vec3& wi) const { return 1 / (1 + Lambda(wo) + Lambda(wi)); }
  // Distribution of normals visible from w, D_w(wm) (Heitz 2018, Eq. 3).
  float D(const Vec3& w, const Vec3& wm) const {
    return G1(w) / AbsCosTheta(w) * D(wm) * AbsDot(w, wm);
  }
  float Pdf(const Vec3& w, const Vec3& wm) const { return D(w, wm); }
  // Samples a visible normal for direction w (Heitz, "Sampling the GGX Distribution of Visible
  // Normals", JCGT 2018, Listing 1).
  Vec3 SampleWm(const Vec3& w, Vec2 u) const;

  float alpha_x() const { return ax_; }
  float alpha_y() const { return ay_; }

 private:
  float ax_, ay_;
};

}  // namespace ph::raytrace
