// Image comparisons for the denoise benchmark: relative MSE, SSIM, a frame's film read back
// from its EXR, and the benchmark's --compare and --compare-corrected modes.
#pragma once

#include <string>
#include <vector>

#include "raytrace/film.h"
#include "raytrace/vec.h"

namespace ph::raytrace {

// Relative MSE (Rousselle et al. 2011): (x − r)² / (r² + 0.01), over pixels and channels.
double RelativeMse(const std::vector<Color>& x, const std::vector<Color>& r);
// SSIM (Wang et al. 2004) of the display-referred images, averaged over pixels and channels.
double Ssim(const std::vector<Color>& x, const std::vector<Color>& r, int w, int h);
// A film from the layers of a frame's EXR: the raw beauty, variance, albedo, normal and depth;
// coverage 1 where something was hit and `spp` samples a pixel. Throws ph::Error.
Film ReadFrame(const std::string& path, int spp);
// An image argument: FILE.exr (its R, G, B) or FILE.exr:raw (a denoised frame's raw.R, G, B).
bool IsRawArgument(const std::string& arg);
std::vector<Color> ReadImage(const std::string& arg, int* width, int* height);

// --compare REFERENCE.exr IMAGE...: relMSE and SSIM of each image against the reference.
int Compare(int argc, char** argv);
// --compare-corrected REF1.exr REF2.exr IMAGE...: the same against the mean of two independent
// references, the error also corrected for their noise (the environment options are in
// denoise_benchmark.cpp's header).
int CompareCorrected(int argc, char** argv);

}  // namespace ph::raytrace
