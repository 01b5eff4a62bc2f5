// Unidirectional path tracing with next-event estimation and MIS for every light.
#pragma once

#include <cstdint>

#include "raytrace/sampler.h"
#include "raytrace/scene.h"

namespace ph::raytrace {

struct PathOptions {
  // Longest path, in segments from the camera: 1 sees emitters only, 2 adds direct light.
  int max_depth = 8;
  // Russian roulette starts after this many segments.
  int rr_min_depth = 3;
  // Next-event estimation: true takes one sample and one shadow ray of every light at each
  // vertex, each MIS-weighted against the BSDF; false picks one light uniformly. Both are
  // unbiased (Render.OneLightAndAllLightsAgreeInTheMean).
  bool sample_all_lights = true;
};

// What the first hit of a camera path was, for the AOVs.
struct FirstHit {
  bool hit = false;
  Vec3 p;       // W, m
  Vec3 normal;  // unit shading normal, W
  // The BSDF's albedo (Bsdf::Albedo, the skin's subsurface albedo); for a clear coat, its
  // Fresnel reflectance at the view angle plus the base seen through it.
  Color albedo;
  int object = -1;
  int material = -1;
  // The fraction of the first hit's light samples that reached their lights unoccluded: 0 or
  // 1 with one light sampled, k / (number of lights) with all (the same mean; the denoiser's
  // visibility feature, see Film::visibility).
  float visibility = 0;
};

// Rays traced, for the benchmark's rays-per-second figure.
struct RayCounts {
  uint64_t extension = 0;  // closest-hit rays, camera rays included
  uint64_t shadow = 0;
};

// Radiance arriving along `ray` (W/(m²·sr), linear RGB); `first` and `counts` may be null.
// The sampler's dimensions are consumed in path order, so equal inputs give equal results.
Color TracePath(const Scene& scene, Ray ray, Sampler& sampler, const PathOptions& options,
                FirstHit* first, RayCounts* counts);

}  // namespace ph::raytrace
