// GGX distribution, masking, visible-normal sampling and the Fresnel equations.
#include "raytrace/microfacet.h"

#include <complex>

namespace ph::raytrace {

bool Refract(const Vec3& wi, Vec3 n, float eta, float* etap, Vec3* wt) {
  float cos_i = Dot(n, wi);
  if (cos_i < 0) {
    eta = 1 / eta;
    cos_i = -cos_i;
    n = -n;
  }
  const float sin2_i = std::max(0.0f, 1 - cos_i * cos_i);
  const float sin2_t = sin2_i / (eta * eta);
  if (sin2_t >= 1) return false;
  const float cos_t = std::sqrt(1 - sin2_t);
  *wt = -wi / eta + (cos_i / eta - cos_t) * n;
  *etap = eta;
  return true;
}

namespace {

float FrComplex(float cos_i, std::complex<float> eta) {
  using C = std::complex<float>;
  cos_i = std::clamp(cos_i, 0.0f, 1.0f);
  const float sin2_i = 1 - cos_i * cos_i;
  const C sin2_t = sin2_i / (eta * eta);
  const C cos_t = std::sqrt(C(1) - sin2_t);
  const C r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const C r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return (std::norm(r_parl) + std::norm(r_perp)) / 2;
}

// (cos φ, sin φ) of unit direction w in the shading frame, whose sin²θ is sin2; (1, 0) at the
// pole.
Vec2 CosSinPhi(const Vec3& w, float sin2) {
  if (!(sin2 > 0)) return {1, 0};
  const float sin_theta = std::sqrt(sin2);
  return {std::clamp(w.x / sin_theta, -1.0f, 1.0f), std::clamp(w.y / sin_theta, -1.0f, 1.0f)};
}

}  // namespace

Color FrConductor(float cos_i, const Color& eta, const Color& k) {
  return {FrComplex(cos_i, {eta.x, k.x}), FrComplex(cos_i, {eta.y, k.y}),
          FrComplex(cos_i, {eta.z, k.z})};
}

float TrowbridgeReitz::D(const Vec3& wm) const {
  const float cos2 = wm.z * wm.z;
  const float sin2 = std::max(0.0f, 1 - cos2);
  if (cos2 <= 0) return 0;
  const float tan2 = sin2 / cos2;
  const float cos4 = cos2 * cos2;
  if (cos4 < 1e-16f) return 0;
  // Isotropic (every material's): cos²φ + sin²φ = 1, without the azimuth's square root and
  // divisions (the same value up to rounding).
  float e = tan2 / (ax_ * ax_);
  if (ax_ != ay_) {
    const Vec2 phi = CosSinPhi(wm, sin2);
    e = tan2 * (phi.x * phi.x / (ax_ * ax_) + phi.y * phi.y / (ay_ * ay_));
  }
  return 1 / (kPi * ax_ * ay_ * cos4 * (1 + e) * (1 + e));
}

float TrowbridgeReitz::Lambda(const Vec3& w) const {
  const float cos2 = w.z * w.z;
  const float sin2 = std::max(0.0f, 1 - cos2);
  if (cos2 <= 0) return 1e30f;
  const float tan2 = sin2 / cos2;
  // Isotropic: as in D.
  float alpha2 = ax_ * ax_;
  if (ax_ != ay_) {
    const Vec2 phi = CosSinPhi(w, sin2);
    alpha2 = phi.x * phi.x * ax_ * ax_ + phi.y * phi.y * ay_ * ay_;
  }
  return (std::sqrt(1 + alpha2 * tan2) - 1) / 2;
}

Vec3 TrowbridgeReitz::SampleWm(const Vec3& w, Vec2 u) const {
  // Stretch the view direction to the hemisphere configuration.
  Vec3 wh = Normalize(Vec3(ax_ * w.x, ay_ * w.y, w.z));
  if (wh.z < 0) wh = -wh;
  // An orthonormal basis around it.
  const Vec3 t1 = wh.z < 0.99999f ? Normalize(Cross(Vec3(0, 0, 1), wh)) : Vec3(1, 0, 0);
  const Vec3 t2 = Cross(wh, t1);
  // A point on the unit disc, warped to the projected visible hemisphere.
  const float r = std::sqrt(u.x);
  const float phi = 2 * kPi * u.y;
  float px = r * std::cos(phi);
  float py = r * std::sin(phi);
  const float h = std::sqrt(std::max(0.0f, 1 - px * px));
  const float s = (1 + wh.z) / 2;
  py = (1 - s) * h + s * py;
  const float pz = std::sqrt(std::max(0.0f, 1 - px * px - py * py));
  const Vec3 nh = px * t1 + py * t2 + pz * wh;
  // Unstretch back to the ellipsoid configuration.
  return Normalize(Vec3(ax_ * nh.x, ay_ * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace ph::raytrace
