// The frame loop of a render job: resume, write-then-rename, progress, failures that name
// the frame. What a frame looks like is the caller's: a callback renders and writes it.
#pragma once

#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/frame_spec.h"
#include "config/scene_config.h"
#include "raytrace/camera.h"
#include "raytrace/denoiser.h"
#include "raytrace/display.h"
#include "raytrace/film.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "raytrace/scene.h"

namespace ph::apps {

// One frame to draw: its number (from 1), the time it shows in the piece (s) and the two files
// it must leave, each complete or absent (WriteFrameFiles does this).
struct FrameTask {
  int frame = 1;
  double time_s = 0;
  std::string exr_path, png_path;
};

enum class ProgressFormat { kAuto, kBar, kLines, kJson, kQuiet };

// "auto", "bar", "lines", "json", "quiet"; ph::Error otherwise.
ProgressFormat ParseProgressFormat(const std::string& name);

struct RenderJobOptions {
  std::vector<int> frames;  // the frames of this job (1-based), e.g. one Slurm chunk
  FrameTiming timing;
  bool overwrite = false;  // redraw frames whose EXR and PNG already exist
  ProgressFormat progress = ProgressFormat::kAuto;
  std::FILE* progress_out = stderr;  // the bar or the lines
  std::FILE* json_out = stdout;      // --progress json: one object a line
  // Seconds since an arbitrary start; the steady clock unless a test supplies its own.
  std::function<double()> clock;
};

struct RenderJobResult {
  int rendered = 0;  // frames drawn by this run
  int skipped = 0;   // frames found complete and left alone
};

// Creates the folder of the frames and checks that it can be written to: a ph::Error naming
// it otherwise, before any time is spent rendering.
void PrepareOutputFolder(const OutputPattern& output);

// Draws the job's frames in order. A frame whose EXR and PNG both exist is skipped unless
// `overwrite`; temporary files a killed run left for the job's frames are removed first (only
// the job's own, so that array tasks sharing the folder never touch each other's). When
// `render` throws, the run stops with a ph::Error "frame N (t = T s): what".
RenderJobResult RunRenderJob(const OutputPattern& output, const RenderJobOptions& options,
                             const std::function<void(const FrameTask&)>& render);

// The rest of a frame's work after its render (denoising, writing the files); empty when none.
using FrameFinish = std::function<void()>;

// RunRenderJob with each frame in two parts: `render` draws the frame and returns its finish,
// which runs on a second thread while `render` draws the next frame (one finish at a time, in
// frame order), so that the single-threaded writing does not leave a core idle. A frame counts
// as done when its finish returns; an exception from either part stops the run as above, after
// the finish in flight has ended, naming the earliest frame that failed.
RenderJobResult RunPipelinedRenderJob(const OutputPattern& output, const RenderJobOptions& options,
                                      const std::function<FrameFinish(const FrameTask&)>& render);

// Writes one rendered frame: the EXR (with the frame number, its time and `meta`, without the
// render time and date so that a rerun gives the same bytes), then the PNG of the beauty (the
// denoised one when the film has it) through `display`. Each is encoded in memory and written
// under a temporary name, renamed into place only when every byte reached the file
// (raytrace/image_io.h), so that neither is ever left truncated.
void WriteFrameFiles(const FrameTask& task, const raytrace::Film& film,
                     const raytrace::Camera& camera, const raytrace::DisplayTransform& display,
                     raytrace::ExrMetadata meta);

// What a --preset sets unless a flag says otherwise (config/render/presets.toml). Shared by
// `render` and `compare`.
using RenderPreset = config::RenderPreset;

// The bundled preset "test", "preview" or "film"; ph::Error naming the choices otherwise.
const RenderPreset& FindRenderPreset(const std::string& name);
// The same among `presets` (e.g. a --render-config file's).
const RenderPreset& FindRenderPreset(const config::RenderPresets& presets, const std::string& name);

// "WxH" into width and height (px, 1..16384); ph::Error quoting the text otherwise.
void ParseImageSize(const std::string& text, int* width, int* height);

// Renders one frame of `scene` as frame `task.frame` of the sequence (its own sampling pattern),
// denoised when `denoise` (with options.threads threads), and writes it with WriteFrameFiles.
void RenderAndWriteFrame(const FrameTask& task, const raytrace::Scene& scene,
                         const raytrace::Camera& camera, raytrace::RenderOptions options,
                         bool denoise, const raytrace::DisplayTransform& display,
                         raytrace::ExrMetadata meta);

// RenderAndWriteFrame in the two parts of RunPipelinedRenderJob: renders now, and returns the
// denoising (with `denoise`, none when empty) and writing, which hold what they need (the film,
// copies of the options and `meta`) but refer to `camera` and `display`, which must outlive
// the finish.
FrameFinish RenderFrameThenFinish(const FrameTask& task, const raytrace::Scene& scene,
                                  const raytrace::Camera& camera, raytrace::RenderOptions options,
                                  std::optional<raytrace::DenoiseOptions> denoise,
                                  const raytrace::DisplayTransform& display,
                                  raytrace::ExrMetadata meta);

}  // namespace ph::apps
