// The random walk of subsurface scattering and Henyey–Greenstein sampling.
#include "raytrace/subsurface.h"

#include <cmath>

#include "raytrace/bsdf.h"

namespace ph::raytrace {
namespace {

Color Exp(const Color& c) {
  return {std::exp(c.x), std::exp(c.y), std::exp(c.z)};
}

}  // namespace

float HenyeyGreensteinPdf(float cos_theta, float g) {
  const float d = 1 + g * g - 2 * g * cos_theta;
  return (1 - g * g) / (4 * kPi * d * std::sqrt(std::max(d, 1e-12f)));
}

Vec3 SampleHenyeyGreenstein(const Vec3& forward, float g, Vec2 u) {
  float cos_theta;
  if (std::abs(g) < 1e-3f) {
    cos_theta = 1 - 2 * u.x;
  } else {
    // The inverse of the HG CDF in cos θ (pbrt-v4 §11.3.1, with θ from the forward axis).
    const float q = (1 - g * g) / (1 - g + 2 * g * u.x);
    cos_theta = std::clamp((1 + g * g - q * q) / (2 * g), -1.0f, 1.0f);
  }
  const float sin_theta = std::sqrt(std::max(0.0f, 1 - cos_theta * cos_theta));
  const float phi = 2 * kPi * u.y;
  return Frame::FromZ(forward).ToWorld(
      {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta});
}

std::optional<SubsurfaceExit> RandomWalk(const Scene& scene, const SurfaceHit& entry,
                                         const SubsurfaceMedium& m, Sampler& sampler,
                                         RayCounts* counts) {
  // Enter by diffuse transmission: a cosine-weighted direction into the surface, whose pdf
  // cancels the cosine of the transmitted light.
  Vec3 d = Frame::FromZ(-entry.ng).ToWorld(SampleCosineHemisphere(sampler.Get2D()));
  Vec3 p = OffsetRayOrigin(entry.p, entry.ng, d);
  Color weight(1);
  for (int step = 0; step < kMaxSubsurfaceSteps; ++step) {
    // The channel that samples the flight, in proportion to the throughput.
    const float total = weight.x + weight.y + weight.z;
    if (!(total > 0)) return std::nullopt;
    const Color pc = weight / total;
    const float uc = sampler.Get1D();
    const int c = uc < pc.x ? 0 : (uc < pc.x + pc.y ? 1 : 2);
    const float t = -std::log(1 - sampler.Get1D()) / m.sigma_t[c];
    if (counts) ++counts->extension;
    const auto hit = scene.Intersect(Ray{p, d, t, entry.time});
    const float dist = hit ? hit->t : t;
    const Color tr = Exp(-m.sigma_t * dist);
    if (hit) {
      // Hitting a surface from outside means another object cuts into this one.
      if (Dot(d, hit->ng) <= 0) return std::nullopt;
      // No collision before the surface: the probability of that, averaged over channels.
      const float pdf = Dot(pc, tr);
      if (!(pdf > 0)) return std::nullopt;
      return SubsurfaceExit{*hit, weight * tr / pdf};
    }
    // A collision at t: transmittance times σs, over the mixture pdf of the flight.
    const float pdf = Dot(pc, m.sigma_t * tr);
    if (!(pdf > 0)) return std::nullopt;
    weight *= m.sigma_s * tr / pdf;
    p += d * t;
    d = SampleHenyeyGreenstein(d, m.g, sampler.Get2D());
  }
  return std::nullopt;
}

}  // namespace ph::raytrace
