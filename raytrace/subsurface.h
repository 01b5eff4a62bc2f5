// Subsurface scattering by a volumetric random walk under a surface: the light a kSkin
// surface transmits scatters through a homogeneous medium until it leaves the mesh.
#pragma once

#include <optional>

#include "raytrace/integrator.h"
#include "raytrace/material.h"
#include "raytrace/scene.h"

namespace ph::raytrace {

// Where a walk left the medium: the boundary hit (p on the surface, ng and ns pointing out
// of the medium) and the walk's throughput per channel (unitless, the estimate of the
// fraction of the entering light that leaves here, divided by the sampling pdf).
struct SubsurfaceExit {
  SurfaceHit hit;
  Color weight;
};

// The most scattering events a walk may take (Cycles' limit); longer walks are dropped.
inline constexpr int kMaxSubsurfaceSteps = 256;

// A random walk in the manner of Cycles (Chiang, Kutz & Burley, "Practical and Controllable
// Subsurface Scattering for Production Path Tracing", SIGGRAPH 2016 talk): the light enters
// at `entry` (a hit whose ray came from outside) in a cosine-weighted direction about −ng,
// flies exponentially distributed distances, the channel chosen in proportion to the
// throughput and the distance pdfs of all channels combined (spectral MIS, the one-sample
// balance heuristic), scatters by Henyey–Greenstein with probability σs/σt per channel, and
// leaves where the next flight crosses the surface; the caller then sends it out
// Lambertian-distributed about the exit's normal. Returns nothing when the walk is absorbed
// to nothing, runs past kMaxSubsurfaceSteps or hits a surface from its outside.
std::optional<SubsurfaceExit> RandomWalk(const Scene& scene, const SurfaceHit& entry,
                                         const SubsurfaceMedium& medium, Sampler& sampler,
                                         RayCounts* counts);

// A direction about `forward` (unit) with Henyey–Greenstein anisotropy g for u in [0, 1)²;
// its pdf (1/sr) is HenyeyGreensteinPdf(dot(forward, result), g).
Vec3 SampleHenyeyGreenstein(const Vec3& forward, float g, Vec2 u);
float HenyeyGreensteinPdf(float cos_theta, float g);

}  // namespace ph::raytrace
