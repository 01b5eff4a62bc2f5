// The render job over the tiny scene as a program with the flags of `pianohands render` that
// the job uses (frames, output, chunk, plan, progress): what the kill test SIGKILLs, and what
// scripts/slurm_render.sh can be pointed at (PH_PROGRAM) to test the array machinery quickly.
//   render_job_driver render SCORE [--frame-count N] [--frames S] [-o PATTERN] [--chunk N]
//                     [--task N] [--plan] [--spp N] [--resolution WxH] [--progress F]
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "apps/render_job.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/apps/tiny_scene.h"

int main(int argc, char** argv) {
  namespace apps = ph::apps;
  CLI::App app{"The render job over the tiny test scene"};
  app.require_subcommand(1);
  CLI::App* cmd = app.add_subcommand("render", "Render the tiny scene's frames");
  std::string score, frames, output = "out/tiny/beauty.%04d.exr", progress = "lines";
  std::string resolution = "32x18";
  int frame_count = 4, chunk = 0, task = -1;
  bool plan = false, overwrite = false;
  apps::testing::TinyFrameOptions tiny;
  cmd->add_option("score", score, "Ignored: the scene is the tiny one")->required();
  cmd->add_option("--frame-count", frame_count, "Frames of the 'piece'");
  cmd->add_option("--frames", frames, "Frames to draw");
  cmd->add_option("-o,--output", output, "EXR pattern");
  cmd->add_option("--chunk", chunk, "Frames per array task");
  cmd->add_option("--task", task, "Array task instead of $SLURM_ARRAY_TASK_ID");
  cmd->add_option("--spp", tiny.spp, "Samples per pixel");
  cmd->add_option("--resolution", resolution, "WxH");
  cmd->add_option("--progress", progress, "auto, bar, lines, json, quiet");
  cmd->add_flag("--plan", plan, "Print the frames and folder, render nothing");
  cmd->add_flag("--overwrite", overwrite, "Redraw complete frames");
  try {
    app.parse(argc, argv);
    if (std::sscanf(resolution.c_str(), "%dx%d", &tiny.width, &tiny.height) != 2)
      throw ph::Error("--resolution: expected WxH");
    const apps::OutputPattern out(output);
    apps::RenderJobOptions options;
    options.timing.fps = 10;
    options.timing.end_s = (frame_count - 1) / options.timing.fps;
    options.timing.lead_in_s = options.timing.tail_s = 0;
    options.frames = apps::JobFrames(frames, frame_count, chunk, task);
    options.progress = apps::ParseProgressFormat(progress);
    options.overwrite = overwrite;
    if (plan) {
      std::printf("%s\n", nlohmann::json({{"frames", options.frames.size()},
                                          {"frame_count", frame_count},
                                          {"folder", out.Folder()}})
                              .dump()
                              .c_str());
      return 0;
    }
    apps::PrepareOutputFolder(out);
    const nlohmann::json record = {{"frames_per_second", options.timing.fps},
                                   {"frame_count", frame_count},
                                   {"png_pattern", out.PngFfmpegPattern()},
                                   {"audio_offset_s", options.timing.AudioOffsetS()}};
    ph::WriteFileAtomically(out.Folder() + "/render.json", record.dump(2) + "\n");
    apps::RunRenderJob(out, options,
                       [&](const apps::FrameTask& t) { apps::testing::RenderTinyFrame(t, tiny); });
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
