// `pianohands compare SCORE -o DIR`: the paper's eight patterns Aa..Db of one score rendered
// with the same camera, light, seed and frames, their metrics side by side, and the pair list
// and response sheet of a paired-comparison study (scripts/compare_clips.sh makes the movies).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "apps/commands.h"
#include "apps/compare_study.h"
#include "apps/frame_spec.h"
#include "apps/midi_command.h"
#include "apps/motion_json.h"
#include "apps/render_job.h"
#include "apps/score_flags.h"
#include "config/scene_config.h"
#include "core/atomic_file.h"
#include "core/check.h"
#include "core/error.h"
#include "core/sha256.h"
#include "scene/frame_builder.h"
#include "scores/midi_writer.h"
#include "solver/fingering.h"
#include "solver/motion_metrics.h"

#ifndef PH_VERSION
#define PH_VERSION "unknown"
#endif

namespace ph::apps {
namespace {

namespace fs = std::filesystem;
namespace rt = ph::raytrace;

struct CompareFlags {
  ScoreFlags score;
  MotionConfig motion;  // interp, hand_config, ignore_given; method and key frames per pattern
  std::string sigma;    // anatomical | identity; empty: the hand file's (anatomical by default)
  double metrics_fps = 60;
  uint32_t pair_seed = 1;
  bool metrics_only = false;
  std::string preset = "preview";
  std::string camera = "overhead";
  std::string scene_config;
  double fps = 0;
  std::string resolution;
  int spp = 0;
  int max_depth = 0;
  uint32_t seed = 0;
  int threads = 0;
  std::string frames;
  std::string output;
  bool overwrite = false;
  std::string progress = "auto";
  double lead_in_s = 0.5;
  double tail_s = 1.0;
  bool denoise = false;
};

// One pattern's motion, built once and kept for the metrics and the frames.
struct PatternMotion {
  ComparePattern pattern;
  MotionConfig config;
  solver::MotionOptions options;
  solver::BuiltMotion built;
};

// The motion file of a pattern in the format `pianohands metrics` reads (without the
// per-frame samples of `pianohands motion`).
void WriteMotionFile(const fs::path& path, const PatternMotion& m, const std::string& sigma,
                     const std::vector<scores::Note>& notes, const solver::ArmModel& left,
                     const solver::ArmModel& right) {
  nlohmann::json j;
  j["config"] = ConfigJson(m.config, m.options);
  // For the reader: `pianohands metrics` rebuilds the arms from hand_config alone.
  j["config"]["prior_covariance"] = sigma;
  j["joint_names"] = solver::kJointNames;
  for (const solver::ArmModel* model : {&left, &right})
    j["shoulders_K_m"][model == &left ? "left" : "right"] = {model->p_KS().x(), model->p_KS().y(),
                                                             model->p_KS().z()};
  j["warnings"] = m.built.motion.warnings;
  j["notes"] = NotesJson(notes);
  j["key_poses"] = KeyPosesJson(m.built.motion);
  WriteFileAtomically(path, j.dump() + "\n");
}

void Run(CompareFlags f) {
  if (f.output.empty()) throw Error("compare: -o DIR is required");
  const fs::path out_dir = f.output;

  // The render settings first: a bad flag fails before anything is computed.
  const RenderPreset& preset = FindRenderPreset(f.preset);
  int width = preset.width, height = preset.height;
  if (!f.resolution.empty()) ParseImageSize(f.resolution, &width, &height);
  const int spp = f.spp > 0 ? f.spp : preset.spp;
  const int max_depth = f.max_depth > 0 ? f.max_depth : preset.max_depth;
  const double fps = f.fps > 0 ? f.fps : preset.fps;

  // The notes, fingered once: every pattern plays the same fingers.
  f.motion.score = f.score.score;
  f.motion.fps = f.metrics_fps;
  scores::Performance p = f.score.Read();
  if (f.motion.ignore_given)
    for (scores::Note& n : p.notes)
      n.finger.reset();
  solver::AssignFingering(p);

  // The arms, each shoulder placed for its hand's keys as `pianohands motion` places them.
  // --sigma over the hand file's prior_covariance (anatomical unless the file says otherwise).
  f.motion.prior_covariance = f.sigma;
  const solver::ArmModelOptions arm = ToArmModelOptions(f.motion);
  f.sigma = arm.prior_covariance == solver::PriorCovariance::kIdentity ? "identity" : "anatomical";
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const solver::ArmModel left(solver::PlacedArmOptions(arm, solver::Side::kLeft, p.notes, keyboard),
                              solver::Side::kLeft);
  const solver::ArmModel right(
      solver::PlacedArmOptions(arm, solver::Side::kRight, p.notes, keyboard), solver::Side::kRight);

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir))
    throw Error(out_dir.string() + ": cannot create the output folder: " + ec.message());

  // The eight motions and their metrics.
  std::vector<std::unique_ptr<PatternMotion>> motions;
  std::vector<MetricsRow> rows;
  solver::MetricsOptions metrics_options;
  metrics_options.fps = f.metrics_fps;
  for (const ComparePattern& pattern : kComparePatterns) {
    MotionConfig config = f.motion;
    config.method = pattern.method;
    config.keyframes = pattern.keyframes;
    const solver::MotionOptions options = ToMotionOptions(config);
    auto m = std::make_unique<PatternMotion>(PatternMotion{
        pattern, config, options, solver::BuildMotion(p, left, right, keyboard, options)});
    rows.push_back({std::string(pattern.name),
                    solver::ComputeMotionMetrics(m->built.motion, p.notes, left, right, keyboard,
                                                 metrics_options)});
    const fs::path folder = out_dir / std::string(pattern.name);
    fs::create_directories(folder);
    WriteMotionFile(folder / "motion.json", *m, f.sigma, p.notes, left, right);
    motions.push_back(std::move(m));
  }
  const std::string title = fs::path(f.score.score).stem().string() + ": the eight patterns (" +
                            f.sigma + " prior covariance)";
  WriteFileAtomically(out_dir / "metrics.csv", MetricsTableCsv(rows));
  WriteFileAtomically(out_dir / "metrics.md", MetricsTableMarkdown(rows, title));
  std::vector<std::string> names;
  for (const ComparePattern& pattern : kComparePatterns)
    names.emplace_back(pattern.name);
  const std::vector<ComparePair> pairs = MakeComparePairs(names, f.pair_seed);
  WriteFileAtomically(out_dir / "pairs.csv", PairsCsv(pairs));
  WriteFileAtomically(out_dir / "responses_template.csv", ResponsesTemplateCsv(pairs));

  // One timing for all: from the earliest first key pose to the latest last one.
  FrameTiming timing;
  timing.start_s = motions[0]->built.motion.start_s();
  timing.end_s = motions[0]->built.motion.end_s();
  for (const auto& m : motions) {
    timing.start_s = std::min(timing.start_s, m->built.motion.start_s());
    timing.end_s = std::max(timing.end_s, m->built.motion.end_s());
  }
  timing.fps = fps;
  timing.lead_in_s = f.lead_in_s;
  timing.tail_s = f.tail_s;
  const int frame_count = timing.FrameCount();
  const std::vector<int> frames = ParseFrameList(f.frames, frame_count);

  nlohmann::json record;
  record["program"] = "pianohands compare";
  record["version"] = PH_VERSION;
  record["score"] = f.score.score;
  record["score_sha256"] = Sha256OfFile(f.score.score);
  record["patterns"] = names;
  record["sigma"] = f.sigma;
  record["metrics_fps"] = f.metrics_fps;
  record["pair_seed"] = f.pair_seed;
  record["camera_from"] = "Cb";
  record["options"] = {{"preset", f.preset},
                       {"camera", f.camera},
                       {"scene_config", f.scene_config},
                       {"width", width},
                       {"height", height},
                       {"spp", spp},
                       {"max_depth", max_depth},
                       {"seed", f.seed},
                       {"frames", f.frames},
                       {"lead_in_s", f.lead_in_s},
                       {"tail_s", f.tail_s},
                       {"denoise", f.denoise},
                       {"interp", f.motion.interp},
                       {"hand_config", f.motion.hand_config}};
  record["frames_per_second"] = fps;
  record["frame_count"] = frame_count;
  record["motion_start_s"] = timing.start_s;
  record["motion_end_s"] = timing.end_s;
  record["first_frame_time_s"] = timing.Time(1);
  record["png_pattern"] = "beauty.%04d.png";
  record["rendered"] = !f.metrics_only;
  WriteFileAtomically(out_dir / "compare.json", record.dump(2) + "\n");
  std::fprintf(stderr, "compare: 8 patterns, metrics -> %s\n", (out_dir / "metrics.csv").c_str());
  if (f.metrics_only) return;

  // The look, the display transform and the render settings, the same for every pattern.
  const scene::SceneOptions look = f.scene_config.empty()
                                       ? config::DefaultSceneOptions()
                                       : config::LoadSceneOptions(f.scene_config);
  WriteFileAtomically(out_dir / "scene.toml", config::SceneOptionsToToml(look));
  scene::FrameBuilderOptions builder_options;
  builder_options.look = look;
  rt::DisplayOptions display_options;
  display_options.exposure_stops = look.studio.exposure_stops;
  const rt::DisplayTransform display(display_options);
  rt::RenderOptions ro;
  ro.width = width;
  ro.height = height;
  ro.spp = spp;
  ro.seed = f.seed;
  ro.threads = DefaultThreadCount(f.threads);
  ro.path.max_depth = max_depth;

  // One camera for all, framed on pattern Cb (the paper's best): the same picture frame lets
  // the judges see differences of motion, not of view. One builder for all, too: its meshes and
  // skin weights depend on the arms only (seconds to build), and it samples the motion it refers
  // to at every Build, so each pattern's motion is assigned to `shown` in turn; its camera and
  // played range stay Cb's.
  const auto cb = std::find_if(motions.begin(), motions.end(),
                               [](const auto& m) { return m->pattern.name == "Cb"; });
  PH_CHECK(cb != motions.end());
  solver::Motion shown = (*cb)->built.motion;
  scene::FrameBuilder builder(shown, left, right, keyboard, builder_options);
  const rt::Camera camera(builder.Camera(f.camera, static_cast<double>(width) / height), width,
                          height);

  for (const auto& m : motions) {
    const std::string name(m->pattern.name);
    shown = m->built.motion;
    const OutputPattern output((out_dir / name / "beauty.%04d.exr").string());
    PrepareOutputFolder(output);
    const fs::path folder = output.Folder();
    // What scripts/make_movie.sh reads: frame rate, PNG names, sound and its offset.
    scores::WriteMidiFile(folder / "performance.mid", PlayedPerformance(p, m->options.key_frames));
    nlohmann::json j = record;
    j["program"] = "pianohands compare";
    j["pattern"] = name;
    j["motion"] = ConfigJson(m->config, m->options);
    j["audio_offset_s"] = timing.AudioOffsetS();
    j["midi"] = "performance.mid";
    j["warnings"] = m->built.motion.warnings;
    WriteFileAtomically(folder / "render.json", j.dump(2) + "\n");

    rt::ExrMetadata meta;
    meta.spp = spp;
    meta.seed = f.seed;
    meta.version = PH_VERSION;
    meta.frames_per_second = fps;
    meta.attributes = {
        {"score", f.score.score}, {"preset", f.preset},         {"camera", f.camera},
        {"pattern", name},        {"method", m->config.method}, {"keyframes", m->config.keyframes},
        {"sigma", f.sigma}};
    RenderJobOptions job;
    job.frames = frames;
    job.timing = timing;
    job.overwrite = f.overwrite;
    job.progress = ParseProgressFormat(f.progress);
    std::fprintf(stderr, "compare: %s, %zu of %d frames, %dx%d, %d spp\n", name.c_str(),
                 frames.size(), frame_count, width, height, spp);
    RunRenderJob(output, job, [&](const FrameTask& task) {
      RenderAndWriteFrame(task, builder.Build(task.time_s), camera, ro, f.denoise, display, meta);
    });
  }
  std::fprintf(stderr, "compare: frames done; movies: scripts/compare_clips.sh %s\n",
               out_dir.c_str());
}

}  // namespace

void AddCompareCommand(CLI::App& app) {
  auto f = std::make_shared<CompareFlags>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Render the paper's eight patterns Aa..Db of a score alike, with their metrics table and "
      "a paired-comparison pair list; scripts/compare_clips.sh assembles the movies");
  AddScoreFlags(cmd, &f->score);
  cmd->add_option("-o,--output", f->output, "Output folder (e.g. out/compare/NAME)")->required();
  cmd->add_option("--sigma", f->sigma,
                  "Prior covariance: anatomical (the default), or identity as in the paper's "
                  "experiment")
      ->check(CLI::IsMember({"anatomical", "identity"}));
  cmd->add_flag("--metrics-only", f->metrics_only,
                "Write the metrics table, motions and pair list only; render nothing");
  cmd->add_option("--metrics-fps", f->metrics_fps, "Frames per second the metrics sample")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--pair-seed", f->pair_seed, "Seed of the pairs' order and sides")
      ->capture_default_str();
  cmd->add_option("--interp", f->motion.interp, "Interpolation between key poses")
      ->check(CLI::IsMember({"linear", "smooth"}));
  cmd->add_option("--hand", f->motion.hand_config, "Arm-hand model file (config/hand/*.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--ignore-given", f->motion.ignore_given, "Drop the score's fingers");
  f->motion.clearance = false;  // the paper's eight patterns as published, unless asked
  cmd->add_flag("--clearance,!--no-clearance", f->motion.clearance,
                "Keep the whole hand out of the keys it does not play in all eight patterns "
                "(default: off, the paper's methods as published)");
  cmd->add_option("--preset", f->preset, "Resolution, samples and fps: test, preview or film")
      ->check(CLI::IsMember({"test", "preview", "film"}))
      ->capture_default_str();
  cmd->add_option("--camera", f->camera, "Camera preset")
      ->check(CLI::IsMember({"overhead", "player", "side", "closeup-right"}))
      ->capture_default_str();
  cmd->add_option("--scene", f->scene_config, "Look of the frame (config/scene/*.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--fps", f->fps, "Frames per second (default: the preset's)")
      ->check(CLI::Range(1.0, 240.0));
  cmd->add_option("--resolution", f->resolution, "Image size WxH (default: the preset's)");
  cmd->add_option("--spp", f->spp, "Samples per pixel (default: the preset's)")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--max-depth", f->max_depth, "Longest path in segments (default: preset's)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--seed", f->seed, "Sampler seed, the same for every pattern")
      ->capture_default_str();
  cmd->add_option("--threads", f->threads, "Render threads (default: all cores)")
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--frames", f->frames, "Frames to draw, from 1: 1-240 or 1-10,20,30-40");
  cmd->add_flag("--overwrite", f->overwrite, "Redraw frames that are already complete");
  cmd->add_option("--progress", f->progress, "auto (bar on a terminal), bar, lines, json, quiet")
      ->check(CLI::IsMember({"auto", "bar", "lines", "json", "quiet"}))
      ->capture_default_str();
  cmd->add_option("--lead-in", f->lead_in_s, "Seconds shown before the motion starts")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--tail", f->tail_s, "Seconds shown after the motion ends")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_flag("--denoise", f->denoise, "Denoise each frame");
  cmd->callback([f] { Run(*f); });
}

}  // namespace ph::apps
