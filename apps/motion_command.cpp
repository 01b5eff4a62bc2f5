// `pianohands motion SCORE`: both arms' joint angles, fingertips and key depressions per frame.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/motion_frames.h"
#include "apps/motion_json.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/kinematics.h"
#include "solver/motion_builder.h"

namespace ph::apps {
namespace {

struct MotionFlags {
  MotionConfig config;
  std::string output;
  bool csv = false;
};

nlohmann::json FramesJson(const std::vector<MotionFrame>& frames) {
  nlohmann::json out = nlohmann::json::array();
  for (const MotionFrame& f : frames) {
    nlohmann::json frame = {{"t_s", f.t_s}};
    for (int s = 0; s < 2; ++s) {
      nlohmann::json tips = nlohmann::json::array();
      for (const Eigen::Vector3d& p : f.pads[s])
        tips.push_back({p.x(), p.y(), p.z()});
      frame[s == 0 ? "left" : "right"] = {
          {"q", std::vector<double>(f.q[s].data(), f.q[s].data() + solver::kNumJoints)},
          {"fingertips", std::move(tips)}};
    }
    frame["keys"] = f.keys;
    out.push_back(std::move(frame));
  }
  return out;
}

// Warnings of one kind at neighbouring key poses ("left arm: held keys released early at
// 3.315 s (out of reach)", then at 3.317 s, …) become one line with the time span and count.
std::vector<std::string> SummariseWarnings(const std::vector<std::string>& warnings) {
  struct Run {
    std::string head, tail;
    double first_s, last_s;
    int count;
  };
  std::vector<Run> runs;
  for (const std::string& w : warnings) {
    const std::size_t at = w.find(" at ");
    const std::size_t s = at == std::string::npos ? at : w.find(" s", at + 4);
    char* end = nullptr;
    const double t = s == std::string::npos ? 0 : std::strtod(w.c_str() + at + 4, &end);
    if (s == std::string::npos || end != w.c_str() + s) {
      runs.push_back({w, "", 0, 0, 0});
      continue;
    }
    const std::string head = w.substr(0, at);
    std::string tail = w.substr(s + 2);
    // The residual in "(residual 2.8 mm)" varies within a run; keep only its kind.
    if (const std::size_t r = tail.find(" (residual"); r != std::string::npos)
      tail = tail.substr(0, r) + " (residual above tolerance)";
    if (!runs.empty() && runs.back().count > 0 && runs.back().head == head &&
        runs.back().tail == tail && t - runs.back().last_s < 0.5) {
      runs.back().last_s = t;
      ++runs.back().count;
    } else {
      runs.push_back({head, tail, t, t, 1});
    }
  }
  std::vector<std::string> lines;
  char span[96];
  for (const Run& r : runs) {
    if (r.count == 0) {
      lines.push_back(r.head);
    } else if (r.count == 1) {
      std::snprintf(span, sizeof span, " at %.3f s", r.first_s);
      lines.push_back(r.head + span + r.tail);
    } else {
      std::snprintf(span, sizeof span, " at %.3f-%.3f s (%d key poses)", r.first_s, r.last_s,
                    r.count);
      lines.push_back(r.head + span + r.tail);
    }
  }
  return lines;
}

void Run(const MotionFlags& flags) {
  const MotionConfig& c = flags.config;
  const solver::MotionOptions options = ToMotionOptions(c);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  // Each shoulder placed for its hand's keys (`metrics` places them again from the notes).
  const ScoreMotion made(scores::ReadPerformance(c.score), c);
  const scores::Performance& p = made.performance;
  const solver::ArmModel &left = made.left, &right = made.right;
  const solver::BuiltMotion& built = made.built;
  const solver::Motion& motion = built.motion;

  std::vector<MotionFrame> frames;
  solver::ArmData data;
  const int count = static_cast<int>(std::floor((motion.end_s() - motion.start_s()) * c.fps)) + 1;
  for (int k = 0; k < count; ++k)
    frames.push_back(
        SampleMotionFrame(motion, left, right, keyboard, motion.start_s() + k / c.fps, &data));
  for (const std::string& w : SummariseWarnings(motion.warnings))
    std::fprintf(stderr, "warning: %s\n", w.c_str());

  // Written under a temporary name and renamed when complete: never a half-written file.
  WriteAtomically(flags.output, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    if (flags.csv) {
      WriteMotionFramesCsv(out, frames, AngleUnit::kRadians);
    } else {
      nlohmann::json j;
      j["config"] = ConfigJson(c, options);
      j["joint_names"] = solver::kJointNames;
      // The shoulder joint centres the arms were placed at (K, m; PlacedArmOptions).
      for (const solver::ArmModel* model : {&left, &right})
        j["shoulders_K_m"][model == &left ? "left" : "right"] = {
            model->p_KS().x(), model->p_KS().y(), model->p_KS().z()};
      j["warnings"] = motion.warnings;
      j["notes"] = NotesJson(p.notes);
      j["key_poses"] = KeyPosesJson(motion);
      j["frames"] = FramesJson(frames);
      out << j.dump() << '\n';
    }
    out.close();
    if (!out) throw Error(flags.output + ": cannot write");
  });
  // The effective configuration beside the table.
  if (flags.csv)
    WriteFileAtomically(flags.output + ".config.json", ConfigJson(c, options).dump(2) + "\n");
  std::fprintf(stderr, "%s: %zu notes, %zu + %zu key poses, %zu frames, %zu warnings -> %s\n",
               c.score.c_str(), p.notes.size(), motion.track(solver::Side::kLeft).time_s.size(),
               motion.track(solver::Side::kRight).time_s.size(), frames.size(),
               motion.warnings.size(), flags.output.c_str());
}

}  // namespace

void AddMotionCommand(CLI::App& app) {
  auto flags = std::make_shared<MotionFlags>();
  CLI::App* cmd = app.add_subcommand(
      "motion", "Generate both arms' motion for a score: joint angles, fingertips, key depression");
  MotionConfig& c = flags->config;
  cmd->add_option("score", c.score, "MusicXML (.musicxml, .xml) or .mxl file")->required();
  cmd->add_option("--method", c.method, "IK method: A simple, B weighted, C prior, D both")
      ->check(CLI::IsMember({"A", "B", "C", "D"}));
  cmd->add_option("--keyframes", c.keyframes, "Key-frame group: a (no pre-keying) or b")
      ->check(CLI::IsMember({"a", "b"}));
  cmd->add_option("--interp", c.interp, "Interpolation between key poses")
      ->check(CLI::IsMember({"linear", "smooth"}));
  cmd->add_option("--fps", c.fps, "Frames per second sampled")->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--hand", c.hand_config, "Arm-hand model file (config/hand/*.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--ignore-given", c.ignore_given, "Drop the score's fingers and choose all");
  cmd->add_flag("--clearance,!--no-clearance", c.clearance,
                "Keep the whole hand out of the keys it does not play, not only the fingertips "
                "(default; --no-clearance: the paper's method alone)");
  cmd->add_flag("--csv", flags->csv,
                "Write a flat CSV table (one row a frame) and OUTPUT.config.json beside it");
  cmd->add_option("-o,--output", flags->output, "Output file")->required();
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace ph::apps
