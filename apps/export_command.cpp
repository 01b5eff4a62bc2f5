// `pianohands export SCORE`: the motion for other tools — a binary glTF 2.0 animation (--gltf)
// and, for researchers, per-frame tables of named joint angles, fingertips and keys (--json,
// --csv).
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/motion_frames.h"
#include "apps/motion_json.h"
#include "apps/score_flags.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/gltf_content.h"
#include "scene/gltf_export.h"
#include "solver/fingering.h"
#include "solver/kinematics.h"
#include "solver/motion_builder.h"

namespace ph::apps {
namespace {

struct ExportFlags {
  ScoreFlags score;
  MotionConfig config;
  std::string gltf, json, csv;
  double aspect = 16.0 / 9.0;
  bool skeleton_only = false;
};

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::array<const char*, 2> kArmNames = {"left", "right"};

std::vector<MotionFrame> SampleFrames(const solver::Motion& motion,
                                      const std::array<const solver::ArmModel*, 2>& arms,
                                      const solver::Keyboard& keyboard, double fps) {
  std::vector<MotionFrame> frames;
  solver::ArmData data;
  for (double t : scene::SampleTimes(motion, fps))
    frames.push_back(SampleMotionFrame(motion, *arms[0], *arms[1], keyboard, t, &data));
  return frames;
}

// Self-describing frames: joint angles (deg) by name, fingertip pads by finger number (K, m),
// key depressions (0..1 of the full dip) in pitch order 21..108.
std::string FramesJson(const MotionConfig& c, const solver::MotionOptions& options,
                       const scores::Performance& p, const solver::Motion& motion,
                       const std::array<const solver::ArmModel*, 2>& arms,
                       const std::vector<MotionFrame>& frames) {
  nlohmann::json j;
  j["config"] = ConfigJson(c, options);
  j["units"] = {{"joints", "deg"}, {"fingertips", "m, keyboard frame K"}, {"keys", "0..1"}};
  j["joint_names"] = solver::kJointNames;
  std::vector<int> pitches;
  for (int pitch = solver::kLowestPitch; pitch <= solver::kHighestPitch; ++pitch)
    pitches.push_back(pitch);
  j["key_pitches"] = pitches;
  j["warnings"] = motion.warnings;
  j["notes"] = NotesJson(p.notes);
  for (int s = 0; s < 2; ++s)
    j["shoulders_K_m"][kArmNames[s]] = {arms[s]->p_KS().x(), arms[s]->p_KS().y(),
                                        arms[s]->p_KS().z()};
  nlohmann::json out = nlohmann::json::array();
  for (const MotionFrame& f : frames) {
    nlohmann::json frame = {{"t_s", f.t_s}};
    for (int s = 0; s < 2; ++s) {
      nlohmann::json joints = nlohmann::json::object();
      for (int i = 0; i < solver::kNumJoints; ++i)
        joints[std::string(solver::kJointNames[i])] = f.q[s][i] * kRadToDeg;
      nlohmann::json tips = nlohmann::json::object();
      for (int i = 0; i < solver::kNumFingers; ++i)
        tips[std::to_string(i + 1)] = {f.pads[s][i].x(), f.pads[s][i].y(), f.pads[s][i].z()};
      frame[kArmNames[s]] = {{"joints_deg", std::move(joints)}, {"fingertips_m", std::move(tips)}};
    }
    frame["keys"] = f.keys;
    out.push_back(std::move(frame));
  }
  j["frames"] = std::move(out);
  return j.dump() + "\n";
}

void Run(ExportFlags& flags) {
  if (flags.gltf.empty() && flags.json.empty() && flags.csv.empty())
    throw Error("export: name at least one output: --gltf FILE.glb, --json FILE or --csv FILE");
  MotionConfig& c = flags.config;
  c.score = flags.score.score;
  const solver::MotionOptions options = ToMotionOptions(c);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  // The shoulders placed for each hand's keys, as `pianohands motion` places them.
  const ScoreMotion made(flags.score.Read(), c);
  const scores::Performance& p = made.performance;
  const solver::ArmModel &left = made.left, &right = made.right;
  const solver::BuiltMotion& built = made.built;
  const solver::Motion& motion = built.motion;
  if (!motion.warnings.empty())
    std::fprintf(stderr, "warning: %zu warnings from the motion (see `pianohands motion`)\n",
                 motion.warnings.size());

  if (!flags.gltf.empty()) {
    scene::GltfExportOptions o;
    o.fps = c.fps;
    o.aspect = flags.aspect;
    scene::GltfContentOptions content;
    content.arm_meshes = !flags.skeleton_only;
    content.aspect = flags.aspect;
    scene::WriteGlb(flags.gltf, motion, left, right, keyboard,
                    scene::BuildGltfContent(motion, left, right, keyboard, content), o);
    std::fprintf(stderr, "%s -> %s\n", c.score.c_str(), flags.gltf.c_str());
  }
  if (!flags.json.empty() || !flags.csv.empty()) {
    const std::vector<MotionFrame> frames = SampleFrames(motion, {&left, &right}, keyboard, c.fps);
    if (!flags.json.empty()) {
      WriteFileAtomically(flags.json, FramesJson(c, options, p, motion, {&left, &right}, frames));
      std::fprintf(stderr, "%s: %zu frames -> %s\n", c.score.c_str(), frames.size(),
                   flags.json.c_str());
    }
    if (!flags.csv.empty()) {
      std::ostringstream csv;
      WriteMotionFramesCsv(csv, frames, AngleUnit::kDegrees);
      WriteFileAtomically(flags.csv, csv.str());
      WriteFileAtomically(flags.csv + ".config.json", ConfigJson(c, options).dump(2) + "\n");
      std::fprintf(stderr, "%s: %zu frames -> %s\n", c.score.c_str(), frames.size(),
                   flags.csv.c_str());
    }
  }
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto flags = std::make_shared<ExportFlags>();
  flags->config.fps = 30;
  CLI::App* cmd = app.add_subcommand(
      "export", "Export the motion: glTF 2.0 animation (--gltf), per-frame tables (--json, --csv)");
  AddScoreFlags(cmd, &flags->score);
  MotionConfig& c = flags->config;
  cmd->add_option("--method", c.method, "IK method: A simple, B weighted, C prior, D both")
      ->check(CLI::IsMember({"A", "B", "C", "D"}));
  cmd->add_option("--keyframes", c.keyframes, "Key-frame group: a (no pre-keying) or b")
      ->check(CLI::IsMember({"a", "b"}));
  cmd->add_option("--interp", c.interp, "Interpolation between key poses")
      ->check(CLI::IsMember({"linear", "smooth"}));
  cmd->add_option("--fps", c.fps, "Frames per second sampled (default 30)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--hand", c.hand_config, "Arm-hand model file (config/hand/*.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--ignore-given", c.ignore_given, "Drop the score's fingers and choose all");
  cmd->add_flag("--clearance,!--no-clearance", c.clearance,
                "Keep the whole hand out of the keys it does not play, not only the fingertips "
                "(default; --no-clearance: the paper's method alone)");
  cmd->add_option("--gltf", flags->gltf, "Binary glTF 2.0 file (.glb) to write");
  cmd->add_option("--json", flags->json, "Per-frame JSON table to write");
  cmd->add_option("--csv", flags->csv, "Per-frame CSV table to write (and FILE.config.json)");
  cmd->add_option("--aspect", flags->aspect, "Aspect (width / height) of the glTF cameras")
      ->check(CLI::Range(0.1, 10.0));
  cmd->add_flag("--skeleton-only", flags->skeleton_only,
                "glTF without the arm meshes (skeletons, keys, cameras): fast, small");
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace ph::apps
