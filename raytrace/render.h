// Renders a film: tiles on a pool of threads, per-pixel seeded samples, filter sampling.
#pragma once

#include <cstdint>

#include "raytrace/camera.h"
#include "raytrace/film.h"
#include "raytrace/integrator.h"

namespace ph::raytrace {

struct RenderOptions {
  int width = 256, height = 256;  // pixels
  int spp = 16;                   // samples per pixel (powers of two stratify best)
  uint32_t seed = 0;
  uint32_t frame = 0;  // frame number: a different pattern per frame of a sequence
  int threads = 0;     // 0: all cores
  int tile_px = 16;
  PathOptions path;
  FilterParams filter;
};

struct RenderStats {
  uint64_t camera_rays = 0;
  RayCounts rays;           // includes the camera rays
  uint64_t non_finite = 0;  // samples that came out NaN or Inf and were dropped
  double seconds = 0;
  int threads = 0;
  uint64_t TotalRays() const { return rays.extension + rays.shadow; }
};

// Validates the options (ph::Error) and renders. The result depends only on the scene,
// camera and options other than `threads`: the same bytes at any thread count.
Film Render(const Scene& scene, const Camera& camera, const RenderOptions& options,
            RenderStats* stats = nullptr);

}  // namespace ph::raytrace
