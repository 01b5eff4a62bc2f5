// Renders a film: tiles on a pool of threads, per-pixel seeded samples, filter sampling.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "raytrace/camera.h"
#include "raytrace/film.h"
#include "raytrace/integrator.h"

namespace ph::raytrace {

// Adaptive sampling: every pixel takes min_spp samples, then passes double the samples of
// the pixels whose estimated relative error (the standard error of the mean luminance over
// luminance + dark_floor, the largest in the pixel's 3×3 neighbourhood) is above the target,
// up to RenderOptions::spp. Passes end at barriers and each pixel's samples keep their
// indices, so the result is the same at any thread count.
struct AdaptiveOptions {
  bool enabled = false;
  int min_spp = 16;                     // samples every pixel takes (a power of two)
  float target_relative_error = 0.02f;  // stop when σ_mean / (L + dark_floor) is below this
  float dark_floor = 0.02f;             // W/(m²·sr): below it, errors count as absolute
};

// The shutter. Motion-blurred geometry (Scene::UpdateMesh and SetInstanceTransform with time
// steps) gives its steps evenly over [open, close]; each camera sample takes a time in it.
struct ShutterOptions {
  bool enabled = false;   // false: every ray at the frame's time (no motion blur)
  float angle_deg = 180;  // the open fraction of the frame interval, × 360°
  bool centred = true;    // centred on the frame's time; false: opening at it
  // The open interval (s) of the frame shown at frame_time_s at `fps` frames per second.
  double Open(double frame_time_s, double fps) const {
    return frame_time_s - (centred ? 0.5 : 0.0) * angle_deg / 360 / fps;
  }
  double Close(double frame_time_s, double fps) const {
    return Open(frame_time_s, fps) + angle_deg / 360 / fps;
  }
};

struct RenderOptions {
  int width = 256, height = 256;  // pixels
  // Samples per pixel (powers of two stratify best); the maximum when adaptive is enabled.
  int spp = 16;
  uint32_t seed = 0;
  uint32_t frame = 0;  // frame number: a different pattern per frame of a sequence
  int threads = 0;     // 0: all cores
  int tile_px = 16;
  // A crop: the film's width × height pixels are those from (crop_x, crop_y) on of the image
  // the camera was made for (pixels from its top-left corner), each the same bytes as in the
  // whole image. 0, 0 with the camera's own size renders the whole image.
  int crop_x = 0, crop_y = 0;
  PathOptions path;
  FilterParams filter;
  AdaptiveOptions adaptive;
  // Optional, with adaptive sampling: each pixel's relative error from the film so far
  // (film.width × film.height values, e.g. the denoiser's own, raytrace::DenoisedRelativeErrors),
  // used between passes in place of the beauty's σ_mean / (L + dark_floor) against
  // adaptive.target_relative_error. It must depend only on the film (determinism).
  std::function<std::vector<float>(const Film&)> adaptive_errors;
  ShutterOptions shutter;
};

struct RenderStats {
  uint64_t camera_rays = 0;
  RayCounts rays;           // includes the camera rays
  uint64_t non_finite = 0;  // samples that came out NaN or Inf and were dropped
  double seconds = 0;
  int threads = 0;
  int passes = 0;       // sampling passes (1 without adaptive sampling)
  double mean_spp = 0;  // camera samples per pixel, averaged over the film
  uint64_t TotalRays() const { return rays.extension + rays.shadow; }
};

// Validates the options (ph::Error) and renders. The result depends only on the scene,
// camera and options other than `threads`: the same bytes at any thread count.
Film Render(const Scene& scene, const Camera& camera, const RenderOptions& options,
            RenderStats* stats = nullptr);

}  // namespace ph::raytrace
