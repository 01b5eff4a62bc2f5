// Image files through OpenImageIO: the multi-layer EXR (beauty + AOVs + metadata) and 8-bit
// PNG, each written under a temporary name and renamed when complete.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "raytrace/camera.h"
#include "raytrace/film.h"

namespace ph::raytrace {

struct ExrMetadata {
  int spp = 0;
  uint32_t seed = 0;
  std::string version;
  double render_seconds = 0;
  double frames_per_second = 24;
  uint64_t non_finite = 0;
  const Camera* camera = nullptr;  // camera matrices are written when given
  // A frame of a sequence: its number (from 1; 0 when not one) and the time it shows (s).
  int frame = 0;
  double time_s = 0;
  // The render time and the capture date change from run to run; true leaves both out, so
  // that a rerun of a frame gives the same bytes.
  bool reproducible = false;
  // Adaptive sampling: true adds a float samples.Y channel, each pixel's camera samples
  // (Film::sample_count), and pianohands:meanSpp, their mean over the film.
  bool sample_counts = false;
  // More string attributes, each written as pianohands:<name> (a job's render settings).
  std::vector<std::pair<std::string, std::string>> attributes;
};

// Writes beauty (half R, G, B) and the AOVs (float albedo.R/G/B, N.X/Y/Z, depth.Z,
// id.object, id.material, and variance.R/G/B: the variance of the beauty estimate) into one
// EXR with standard chromaticities, FramesPerSecond, worldToCamera/worldToNDC and our
// pianohands:* attributes. When film.denoised is set, R, G, B hold it and raw.R/G/B (half)
// the path tracer's raw beauty. Throws ph::Error on failure.
void WriteExr(const std::string& path, const Film& film, const ExrMetadata& meta);

// Writes every buffer of `film` as float channels of one EXR (beauty R, G, B; even.R/G/B and
// odd.R/G/B, the half buffers; variance.R/G/B, albedo.R/G/B, N.X/Y/Z, depth.Z, id.object,
// id.material, spp.Y, coverage.Y, visibility.Y; buffers the film lacks are left out): the
// denoiser's whole input, so that it can be run again on a rendered frame without the render
// (tests/raytrace/denoise_benchmark.cpp's --denoise-film). Throws ph::Error on failure.
void WriteFilmBuffers(const std::string& path, const Film& film);

// Reads a film written by WriteFilmBuffers; buffers absent from the file stay empty (the
// beauty, albedo, normal and depth are required). Throws ph::Error when the file cannot be read
// or lacks them.
Film ReadFilmBuffers(const std::string& path);

// Writes linear RGB (rows from the top) as a small half-float EXR: golden images.
void WriteRgbExr(const std::string& path, int width, int height, const std::vector<Color>& rgb);

// Writes width × height × 3 bytes (sRGB-encoded RGB, rows from the top) as a PNG.
void WritePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

// Reads the R, G, B channels of any image as linear floats (no colour conversion); for
// tests and golden images. Throws ph::Error when the file cannot be read.
std::vector<Color> ReadRgb(const std::string& path, int* width, int* height);

}  // namespace ph::raytrace
