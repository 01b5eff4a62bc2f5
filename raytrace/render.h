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
//
// With a budget (mean_spp > 0) the film takes exactly mean_spp × width × height samples
// (rounded to a whole sample) instead, whatever the errors, with no pixel above
// RenderOptions::spp: each pass takes the film's total to 1.5 times what it was (min_spp a
// pixel, then 1.5 × min_spp on average, ..., then the rest of the budget) and shares it out
// where it lowers the summed squared relative error most. A pixel whose mean has relative
// error e after n samples has per-sample error s = e √n (the 3×3 mean of s² over its
// neighbours, as one pixel's estimate is noisy); the sum of s² / n over the film is least for
// its total when n ∝ s, so each pass gives every pixel max(n, λ s) samples (at most spp), λ
// the one that spends the pass's total. (The threshold rule makes every e equal, n ∝ s²: for
// a given total, too many samples for the noisiest pixels.) On issue 6's Für Elise crop, 61
// spp on average from 16 by the denoiser's error (RenderOptions::adaptive_errors, dark floor
// 0.1) takes the CPU time of 64 spp everywhere (within ±3%: the error estimates and the
// samples' going to costlier pixels take the other 3 spp) and cuts the denoised frame's
// corrected relMSE from 8.33e-4 to 6.56e-4 (means of three seeds), below the raw frame's at
// 1024 spp (6.88e-4); the threshold rule by the beauty's error (target 0.12, floor 0.05) did
// worse than the budget at the same time, and by the denoiser's error worse than uniform.
struct AdaptiveOptions {
  bool enabled = false;
  int min_spp = 16;                     // samples every pixel takes (a power of two)
  float target_relative_error = 0.02f;  // stop when σ_mean / (L + dark_floor) is below this
  float dark_floor = 0.02f;             // W/(m²·sr): below it, errors count as absolute
  // > 0: spend exactly this many samples a pixel on average, in [min_spp, spp], and ignore
  // target_relative_error (see above). 0: stop at the target.
  float mean_spp = 0;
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
