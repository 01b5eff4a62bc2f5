// Bump mapping: the shading normal tilted by the surface gradient of a height field that lives
// in a mesh's rest frame, so that detail finer than the triangles moves with a deforming skin.
#pragma once

#include "raytrace/material.h"
#include "raytrace/scene.h"

namespace ph::raytrace {

// The surface gradient in W (unitless, in the world triangle's plane) of a height h whose
// rest-frame gradient is grad_rest (unitless: m of height per m): the G in the triangle's plane
// with G · e_k = grad_rest · r_k for the world edges e_k and the rest edges r_k (k = 1, 2), i.e.
// the height's derivative along the surface carried through the triangle's rest-to-world map.
// Zero for a degenerate world triangle; finite for any finite input.
Vec3 SurfaceGradient(const Vec3& grad_rest, const Vec3 rest_edge[2], const Vec3 edge[2]);

// The unit shading normal of a surface displaced by h along ns: normalize(ns − G) (Mikkelsen,
// "Bump Mapping Unparametrized Surfaces on the GPU", 2010, eq. 2), for the unit shading normal
// ns, the surface gradient G, the unit geometric normal ng on ns's side and the unit direction
// wo toward the viewer. The tilt is halved until the normal keeps wo at least as far above it as
// min(ns · wo, 0.05) and stays on ng's side, so that a bump never turns a visible surface away
// from the eye (no black fringes at grazing angles); G = 0 returns ns exactly.
Vec3 BumpNormal(const Vec3& ns, const Vec3& surface_gradient, const Vec3& ng, const Vec3& wo);

// Tilts hit->ns by the material's bump (MaterialParams::bump) when it has one and the hit
// carries rest attributes (SurfaceHit::has_rest), with the triangle's edges from
// scene.Edges(*hit); leaves the hit as it is otherwise.
void ApplyBump(const Scene& scene, const Material& material, const Vec3& wo, SurfaceHit* hit);

}  // namespace ph::raytrace
