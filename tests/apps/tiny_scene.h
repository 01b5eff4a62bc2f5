// A tiny animated scene for the render-job tests: a box sliding over a floor, a few ms a frame.
#pragma once

#include "apps/render_job.h"

namespace ph::apps::testing {

struct TinyFrameOptions {
  int width = 32, height = 18;  // pixels
  int spp = 4;
  int threads = 1;
};

// Renders the box at task.time_s (it slides 0.2 m a second along x) and writes the task's EXR
// and PNG with WriteFrameFiles.
void RenderTinyFrame(const FrameTask& task, const TinyFrameOptions& options = {});

}  // namespace ph::apps::testing
