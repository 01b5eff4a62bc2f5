// The surface gradient through a triangle's rest-to-world map, and the bumped shading normal.
#include "raytrace/bump.h"

#include <algorithm>
#include <cmath>

namespace ph::raytrace {

Vec3 SurfaceGradient(const Vec3& grad_rest, const Vec3 rest_edge[2], const Vec3 edge[2]) {
  // G = a e1 + b e2 with [e1·e1 e1·e2; e1·e2 e2·e2] [a b]ᵀ = [d1 d2]ᵀ, d_k = ∇h · r_k.
  const float d1 = Dot(grad_rest, rest_edge[0]), d2 = Dot(grad_rest, rest_edge[1]);
  const float g11 = Dot(edge[0], edge[0]), g12 = Dot(edge[0], edge[1]), g22 = Dot(edge[1], edge[1]);
  const float det = g11 * g22 - g12 * g12;  // |e1 × e2|²
  // A sliver (or a collapsed triangle) has no plane to tilt in: leave the normal.
  if (!(det > 1e-6f * g11 * g22) || !std::isfinite(d1) || !std::isfinite(d2)) return Vec3(0);
  const float a = (g22 * d1 - g12 * d2) / det, b = (g11 * d2 - g12 * d1) / det;
  const Vec3 g = a * edge[0] + b * edge[1];
  return IsFinite(g) ? g : Vec3(0);
}

Vec3 BumpNormal(const Vec3& ns, const Vec3& surface_gradient, const Vec3& ng, const Vec3& wo) {
  if (surface_gradient.x == 0 && surface_gradient.y == 0 && surface_gradient.z == 0) return ns;
  const float floor = std::min(Dot(ns, wo), 0.05f);
  float s = 1;
  for (int i = 0; i < 8; ++i, s *= 0.5f) {
    const Vec3 n = ns - s * surface_gradient;
    const float len2 = LengthSquared(n);
    if (!(len2 > 0)) continue;
    const Vec3 u = n / std::sqrt(len2);
    if (Dot(u, wo) >= floor && Dot(u, ng) > 0) return u;
  }
  return ns;
}

void ApplyBump(const Scene& scene, const Material& material, const Vec3& wo, SurfaceHit* hit) {
  if (!material.HasBump() || !hit->has_rest) return;
  const MaterialParams& p = material.params();
  const TextureContext ctx{hit->p, hit->uv, hit->p_rest};
  const Vec3 grad = p.bump_scale * p.bump->RestGradient(ctx, p.bump_step_m);
  const HitEdges e = scene.Edges(*hit);
  const Vec3 g = SurfaceGradient(grad, e.rest_edge, e.edge);
  hit->ns = BumpNormal(hit->ns, g, hit->ng, wo);
}

}  // namespace ph::raytrace
