// `pianohands render SCORE`: the frames of the movie of a score, resumable, as EXR and PNG.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/frame_spec.h"
#include "apps/midi_command.h"
#include "apps/motion_json.h"
#include "apps/render_job.h"
#include "apps/score_flags.h"
#include "config/scene_config.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "raytrace/denoiser.h"
#include "raytrace/render.h"
#include "scene/frame_builder.h"
#include "scores/midi_writer.h"
#include "solver/fingering.h"

#ifndef PH_VERSION
#define PH_VERSION "unknown"
#endif

namespace ph::apps {
namespace {

namespace fs = std::filesystem;
namespace rt = ph::raytrace;

struct RenderFlags {
  ScoreFlags score;
  MotionConfig motion;  // method, keyframes, interp, hand_config, ignore_given (and fps)
  std::string preset = "preview";
  std::string render_config;  // a presets file of the user's; empty: the bundled presets
  std::string camera = "overhead";
  std::string scene_config;
  double fps = 0;  // 0: the preset's
  std::string resolution;
  int spp = 0;
  int max_depth = 0;
  uint32_t seed = 0;
  int threads = 0;
  std::string frames;
  std::string output;
  bool overwrite = false;
  std::string progress = "auto";
  int chunk = 0;
  int task = -1;
  double lead_in_s = 0.5;
  double tail_s = 1.0;
  std::string ocio_config;
  bool plan = false;
  bool denoise = false, no_denoise = false;  // neither: the preset's
  std::string skin;                          // empty: the preset's
  double shutter_deg = -1;                   // motion blur; < 0: the preset's
  int shutter_steps = 0;                     // 0: the preset's
  bool shutter_open_at_frame = false;        // else centred on the frame's time
  std::string crop;                          // "X,Y,W,H" of the image; empty: all of it
};

// "X,Y,W,H" (pixels, from the top-left corner) inside an image of width × height, into
// options->crop_x/y and the film size; ph::Error quoting the text otherwise.
void ParseCrop(const std::string& s, int width, int height, rt::RenderOptions* options) {
  int v[4] = {};
  int used = 0;
  const bool parsed =
      std::sscanf(s.c_str(), "%d,%d,%d,%d%n", &v[0], &v[1], &v[2], &v[3], &used) == 4 &&
      used == static_cast<int>(s.size());
  if (!parsed || v[0] < 0 || v[1] < 0 || v[2] <= 0 || v[3] <= 0 || v[0] + v[2] > width ||
      v[1] + v[3] > height) {
    throw Error("--crop: expected X,Y,W,H inside the " + std::to_string(width) + "x" +
                std::to_string(height) + " image, got '" + s + "'");
  }
  options->crop_x = v[0];
  options->crop_y = v[1];
  options->width = v[2];
  options->height = v[3];
}

// "180 deg centred, 5 steps" or "off": the shutter as the EXR header records it.
std::string ShutterText(const ph::raytrace::ShutterOptions& s, int steps) {
  if (!s.enabled) return "off";
  char text[64];
  std::snprintf(text, sizeof text, "%g deg %s, %d steps", s.angle_deg,
                s.centred ? "centred" : "opening at the frame", steps);
  return text;
}

// The adaptive.error key's value for the preset's choice.
std::string AdaptiveErrorName(ph::config::RenderPreset::AdaptiveError e) {
  using E = ph::config::RenderPreset::AdaptiveError;
  return e == E::kBeauty ? "beauty" : e == E::kDenoised ? "denoised" : "denoised_cv";
}

// Warnings of the score and the solver, once, before any frame: a few lines and a count.
void PrintWarnings(const std::vector<std::string>& warnings) {
  const size_t shown = std::min<size_t>(warnings.size(), 8);
  for (size_t i = 0; i < shown; ++i)
    std::fprintf(stderr, "warning: %s\n", warnings[i].c_str());
  if (warnings.size() > shown)
    std::fprintf(stderr, "warning: ... and %zu more (all of them are in render.json)\n",
                 warnings.size() - shown);
}

void Run(RenderFlags f) {
  // Settings: the preset, then the flags over it.
  const config::RenderPresets presets = f.render_config.empty()
                                            ? config::DefaultRenderPresets()
                                            : config::LoadRenderPresets(f.render_config);
  const RenderPreset& preset = FindRenderPreset(presets, f.preset);
  int width = preset.width, height = preset.height;
  if (!f.resolution.empty()) ParseImageSize(f.resolution, &width, &height);
  const int spp = f.spp > 0 ? f.spp : preset.spp;
  const int max_depth = f.max_depth > 0 ? f.max_depth : preset.max_depth;
  const double fps = f.fps > 0 ? f.fps : preset.fps;
  const bool denoise = f.no_denoise ? false : (f.denoise || preset.denoise);
  const bool denoised_error =
      preset.adaptive.enabled && preset.adaptive_error != RenderPreset::AdaptiveError::kBeauty;
  if (denoised_error && !(denoise && preset.denoise_regression)) {
    throw Error("render: adaptive.error \"" + AdaptiveErrorName(preset.adaptive_error) +
                "\" needs the denoiser and its regression stage");
  }
  // Motion blur (issue 6): the bundled film preset 180° over 5 poses, the others off.
  const double shutter_deg = f.shutter_deg >= 0 ? f.shutter_deg : preset.shutter_deg;
  const int shutter_steps = f.shutter_steps > 0 ? f.shutter_steps : preset.shutter_steps;
  const bool surface_skin =
      f.skin.empty() ? preset.skin == RenderPreset::Skin::kSurface : f.skin == "surface";
  const int threads = DefaultThreadCount(f.threads);
  if (f.output.empty())
    f.output = "out/" + fs::path(f.score.score).stem().string() + "/beauty.%04d.exr";
  const OutputPattern output(f.output);
  const ProgressFormat progress = ParseProgressFormat(f.progress);
  scene::SceneOptions look = f.scene_config.empty() ? config::DefaultSceneOptions()
                                                    : config::LoadSceneOptions(f.scene_config);
  if (surface_skin) look.skin = scene::SurfaceSkin(look.skin);

  // The motion, as `pianohands motion` makes it.
  f.motion.score = f.score.score;
  f.motion.fps = fps;
  const solver::MotionOptions motion_options = ToMotionOptions(f.motion);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  // The shoulders placed for the piece, as `pianohands motion` places them.
  const ScoreMotion made(f.score.Read(), f.motion);
  const scores::Performance& p = made.performance;
  const solver::ArmModel &left = made.left, &right = made.right;
  const solver::BuiltMotion& built = made.built;
  const solver::Motion& motion = built.motion;
  std::vector<std::string> warnings;
  for (const scores::Warning& w : p.warnings)
    warnings.push_back(w.ToString());
  for (const std::string& w : motion.warnings)
    warnings.push_back(w);
  PrintWarnings(warnings);

  // The frames: all of the piece, or --frames, or one Slurm chunk of those.
  FrameTiming timing;
  timing.start_s = motion.start_s();
  timing.end_s = motion.end_s();
  timing.fps = fps;
  timing.lead_in_s = f.lead_in_s;
  timing.tail_s = f.tail_s;
  const int frame_count = timing.FrameCount();
  const std::vector<int> frames = JobFrames(f.frames, frame_count, f.chunk, f.task);
  if (f.plan) {
    // For scripts/slurm_render.sh: the frames to draw and their folder, nothing written.
    std::printf("%s\n", nlohmann::json({{"frames", frames.size()},
                                        {"frame_count", frame_count},
                                        {"folder", output.Folder()}})
                            .dump()
                            .c_str());
    return;
  }

  // The effective configuration and the sound track beside the frames, before any frame: an
  // unwritable folder fails here, not after the first render.
  PrepareOutputFolder(output);
  const fs::path folder = output.Folder();
  scores::WriteMidiFile(folder / "performance.mid",
                        PlayedPerformance(p, motion_options.key_frames));
  nlohmann::json j;
  j["program"] = "pianohands render";
  j["version"] = PH_VERSION;
  j["score"] = f.score.score;
  j["score_sha256"] = Sha256OfFile(f.score.score);
  j["options"] = {{"preset", f.preset},
                  {"render_config", f.render_config},
                  {"camera", f.camera},
                  {"scene_config", f.scene_config},
                  {"as_written", f.score.as_written},
                  {"hands", f.score.hands},
                  {"width", width},
                  {"height", height},
                  {"crop", f.crop},
                  {"spp", spp},
                  {"max_depth", max_depth},
                  {"seed", f.seed},
                  {"threads", f.threads},
                  {"frames", f.frames},
                  {"chunk", f.chunk},
                  {"output", f.output},
                  {"overwrite", f.overwrite},
                  {"lead_in_s", f.lead_in_s},
                  {"tail_s", f.tail_s},
                  {"ocio_config", f.ocio_config},
                  {"denoise", denoise},
                  {"denoise_regression", preset.denoise_regression},
                  {"skin", surface_skin ? "surface" : "subsurface"},
                  {"shutter_deg", shutter_deg},
                  {"shutter_steps", shutter_steps},
                  {"shutter_open_at_frame", f.shutter_open_at_frame},
                  {"adaptive",
                   {{"enabled", preset.adaptive.enabled},
                    {"min_spp", preset.adaptive.min_spp},
                    {"target_relative_error", preset.adaptive.target_relative_error},
                    {"dark_floor", preset.adaptive.dark_floor},
                    {"mean_spp", preset.adaptive.mean_spp},
                    {"error", AdaptiveErrorName(preset.adaptive_error)}}}};
  j["motion"] = ConfigJson(f.motion, motion_options);
  j["frames_per_second"] = fps;
  j["frame_count"] = frame_count;
  j["motion_start_s"] = timing.start_s;
  j["motion_end_s"] = timing.end_s;
  j["first_frame_time_s"] = timing.Time(1);
  j["audio_offset_s"] = timing.AudioOffsetS();
  j["midi"] = "performance.mid";
  j["png_pattern"] = output.PngFfmpegPattern();
  j["warnings"] = warnings;
  WriteFileAtomically(folder / "render.json", j.dump(2) + "\n");
  WriteFileAtomically(folder / "scene.toml", config::SceneOptionsToToml(look));

  // The display transform now (a bad OCIO config fails before any work); the scene and its
  // camera on the first frame that needs drawing, so that a rerun with every frame complete
  // does not spend seconds meshing the arms.
  scene::FrameBuilderOptions builder_options;
  builder_options.look = look;
  std::unique_ptr<scene::FrameBuilder> builder;
  std::optional<rt::Camera> camera;
  rt::DisplayOptions display_options;
  display_options.ocio_config = f.ocio_config;
  display_options.exposure_stops = look.studio.exposure_stops;
  const rt::DisplayTransform display(display_options);
  rt::RenderOptions ro;
  ro.width = width;
  ro.height = height;
  ro.spp = spp;
  ro.seed = f.seed;
  ro.threads = threads;
  ro.path.max_depth = max_depth;
  ro.adaptive = preset.adaptive;
  // The camera keeps the whole image's size; the film is the crop's.
  if (!f.crop.empty()) ParseCrop(f.crop, width, height, &ro);
  ro.shutter.enabled = shutter_deg > 0 && shutter_steps >= 2;
  if (ro.shutter.enabled) {
    ro.shutter.angle_deg = static_cast<float>(shutter_deg);
    ro.shutter.centred = !f.shutter_open_at_frame;
  }
  rt::ExrMetadata meta;
  meta.spp = spp;
  meta.seed = f.seed;
  meta.version = PH_VERSION;
  meta.frames_per_second = fps;
  meta.sample_counts = ro.adaptive.enabled;
  meta.attributes = {{"score", f.score.score},
                     {"scoreSha256", j["score_sha256"].get<std::string>()},
                     {"preset", f.preset},
                     {"camera", f.camera},
                     {"method", f.motion.method},
                     {"keyframes", f.motion.keyframes},
                     {"interp", f.motion.interp},
                     {"clearance", f.motion.clearance ? "on" : "off"},
                     {"maxDepth", std::to_string(max_depth)},
                     {"denoise", denoise ? "on" : "off"},
                     {"skin", surface_skin ? "surface" : "subsurface"},
                     {"shutter", ShutterText(ro.shutter, shutter_steps)}};

  std::optional<rt::DenoiseOptions> denoise_options;
  if (denoise) {
    // A few samples a pixel (the preview's 2) take the denoiser's parameters for them.
    denoise_options.emplace(spp < 8 ? rt::FewSampleDenoiseOptions() : rt::DenoiseOptions{});
    denoise_options->threads = threads;
    denoise_options->regression = preset.denoise_regression;
  }
  if (denoised_error) {
    // Between passes the film so far is denoised in halves and the samples go where the
    // denoised frame is still wrong. Its cost: 0.26 CPU s a pass on the issue-6 crop (192×160,
    // one thread), 1.0 s for the 4 passes from 16 to 64 spp, 3.5% of the 64-spp frame's 29 s.
    const bool cv = preset.adaptive_error == RenderPreset::AdaptiveError::kDenoisedCrossValidated;
    ro.adaptive_errors = [d = *denoise_options, floor = ro.adaptive.dark_floor,
                          cv](const rt::Film& film) {
      return rt::DenoisedRelativeErrors(film, d, floor, cv);
    };
  }

  RenderJobOptions job;
  job.frames = frames;
  job.timing = timing;
  job.overwrite = f.overwrite;
  job.progress = progress;
  std::fprintf(stderr, "render: %zu of %d frames, %dx%d, %d spp, %d threads -> %s\n", frames.size(),
               frame_count, width, height, spp, threads, f.output.c_str());
  // Each frame's denoising and writing overlap the next frame's build and render.
  const RenderJobResult result = RunPipelinedRenderJob(output, job, [&](const FrameTask& task) {
    if (!builder) {
      builder =
          std::make_unique<scene::FrameBuilder>(motion, left, right, keyboard, builder_options);
      camera.emplace(builder->Camera(f.camera, static_cast<double>(width) / height), width, height);
    }
    const scene::FrameShutter shutter =
        scene::MakeFrameShutter(ro.shutter, task.time_s, fps, shutter_steps);
    return RenderFrameThenFinish(task, builder->Build(task.time_s, shutter), *camera, ro,
                                 denoise_options, display, meta);
  });
  std::fprintf(stderr, "render: %d frames drawn, %d already complete\n", result.rendered,
               result.skipped);
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto f = std::make_shared<RenderFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render the movie's frames of a score (EXR + PNG), resumable; see make_movie.sh");
  AddScoreFlags(cmd, &f->score);
  cmd->add_option("--preset", f->preset,
                  "Size, samples, fps, denoising and skin: test, preview, film or "
                  "film-adaptive (or a preset of --render-config)")
      ->capture_default_str();
  cmd->add_option("--render-config", f->render_config,
                  "Presets file (config/render/presets.toml; a preset needs only the keys it "
                  "changes)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--camera", f->camera, "Camera preset")
      ->check(CLI::IsMember({"overhead", "player", "side", "closeup-right"}))
      ->capture_default_str();
  cmd->add_option("--scene", f->scene_config, "Look of the frame (config/scene/*.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--method", f->motion.method, "IK method: A simple, B weighted, C prior, D both")
      ->check(CLI::IsMember({"A", "B", "C", "D"}));
  cmd->add_option("--keyframes", f->motion.keyframes, "Key-frame group: a (no pre-keying) or b")
      ->check(CLI::IsMember({"a", "b"}));
  cmd->add_option("--interp", f->motion.interp, "Interpolation between key poses")
      ->check(CLI::IsMember({"linear", "smooth"}));
  cmd->add_option("--hand", f->motion.hand_config, "Arm-hand model file (config/hand/*.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--ignore-given", f->motion.ignore_given, "Drop the score's fingers");
  cmd->add_flag("--clearance,!--no-clearance", f->motion.clearance,
                "Keep the whole hand out of the keys it does not play, not only the fingertips "
                "(default; --no-clearance: the paper's method alone)");
  cmd->add_option("--fps", f->fps, "Frames per second (default: the preset's)")
      ->check(CLI::Range(1.0, 240.0));
  cmd->add_option("--resolution", f->resolution, "Image size WxH (default: the preset's)");
  cmd->add_option("--spp", f->spp, "Samples per pixel (default: the preset's)")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--max-depth", f->max_depth, "Longest path in segments (default: preset's)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--seed", f->seed, "Sampler seed")->capture_default_str();
  cmd->add_option("--threads", f->threads,
                  "Render threads (default: $SLURM_CPUS_PER_TASK, $OMP_NUM_THREADS, all cores)")
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--frames", f->frames, "Frames to draw, from 1: 1-240 or 1-10,20,30-40");
  cmd->add_option("-o,--output", f->output,
                  "EXR pattern, %04d or #### for the frame (default out/SCORE/beauty.%04d.exr)");
  cmd->add_flag("--overwrite", f->overwrite, "Redraw frames that are already complete");
  cmd->add_option("--progress", f->progress, "auto (bar on a terminal), bar, lines, json, quiet")
      ->check(CLI::IsMember({"auto", "bar", "lines", "json", "quiet"}))
      ->capture_default_str();
  cmd->add_option("--chunk", f->chunk,
                  "Frames per Slurm array task: task $SLURM_ARRAY_TASK_ID draws entries "
                  "[id*N, (id+1)*N) of the frames")
      ->check(CLI::Range(1, 1 << 30));
  cmd->add_option("--task", f->task, "The array task id instead of $SLURM_ARRAY_TASK_ID")
      ->check(CLI::Range(0, 1 << 30));
  cmd->add_option("--lead-in", f->lead_in_s, "Seconds shown before the motion starts")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--tail", f->tail_s, "Seconds shown after the motion ends")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--ocio-config", f->ocio_config, "OpenColorIO config for the PNGs ($OCIO)");
  CLI::Option* denoise =
      cmd->add_flag("--denoise", f->denoise,
                    "Denoise each frame (the EXR keeps the raw beauty as raw.R/G/B); default: the "
                    "preset's");
  cmd->add_flag("--no-denoise", f->no_denoise, "Do not denoise, whatever the preset says")
      ->excludes(denoise);
  cmd->add_option("--skin", f->skin,
                  "subsurface (the random walk) or surface (its colour without the walk); "
                  "default: the preset's")
      ->check(CLI::IsMember({"subsurface", "surface"}));
  cmd->add_option("--shutter", f->shutter_deg,
                  "Motion blur: shutter angle in degrees, 0 off (default: 180 for film, else 0)")
      ->check(CLI::Range(0.0, 360.0));
  cmd->add_option("--shutter-steps", f->shutter_steps,
                  "Poses over the open shutter, 1 (no blur) to 129 (default: 5 for film, else 3)")
      ->check(CLI::Range(1, 129));
  cmd->add_flag("--shutter-open-at-frame", f->shutter_open_at_frame,
                "The shutter opens at each frame's time instead of centring on it");
  cmd->add_option("--crop", f->crop,
                  "Render only the window X,Y,W,H (px) of the image, each pixel as in the whole");
  cmd->add_flag("--plan", f->plan,
                "Print the frames to draw and their folder as JSON, and render nothing");
  cmd->callback([f] { Run(*f); });
}

}  // namespace ph::apps
