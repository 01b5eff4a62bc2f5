// `pianohands metrics MOTION.json`: how well a motion plays its notes, and how naturally.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/motion_json.h"
#include "solver/motion_builder.h"
#include "solver/motion_metrics.h"

namespace ph::apps {
namespace {

struct MetricsFlags {
  std::string motion;
  bool json = false;
};

// The joints on a limit in at least a tenth of the frames, most often first: where the solver
// has run out of range, and the rest of the arm takes the task.
void PrintOnLimit(const solver::MotionMetrics& m) {
  struct Entry {
    double share;
    std::string text;
  };
  std::vector<Entry> entries;
  for (int s = 0; s < 2; ++s) {
    for (int j = 0; j < solver::kNumJoints; ++j) {
      for (int end = 0; end < 2; ++end) {
        const long frames = end == 0 ? m.on_limit[s][j].lower : m.on_limit[s][j].upper;
        const double share = m.frames > 0 ? double(frames) / m.frames : 0.0;
        if (share < 0.1) continue;
        char text[96];
        std::snprintf(text, sizeof text, "%s %s %s %.0f%%", s == 0 ? "left" : "right",
                      std::string(solver::kJointNames[j]).c_str(), end == 0 ? "lower" : "upper",
                      100 * share);
        entries.push_back({share, text});
      }
    }
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.share > b.share; });
  std::printf("joints on a limit (in 10%% of the frames or more):");
  if (entries.empty()) std::printf(" none");
  for (std::size_t i = 0; i < entries.size(); ++i)
    std::printf("%s %s", i == 0 ? "" : ",", entries[i].text.c_str());
  std::printf("\n");
}

void PrintText(const LoadedMotion& l, const solver::MotionMetrics& m,
               const solver::MetricsOptions& options) {
  const MotionConfig& c = l.config;
  std::printf("%s: method %s, key frames %s, %s, %.0f fps, %d frames\n", c.score.c_str(),
              c.method.c_str(), c.keyframes.c_str(), c.interp.c_str(), c.fps, m.frames);
  std::printf("key presses: precision %.4f recall %.4f F1 %.4f (tp %ld fp %ld fn %ld)\n",
              m.precision, m.recall, m.f1, m.true_positives, m.false_positives, m.false_negatives);
  std::printf("onsets: %zu timed, %d missed, |error| mean %.3f ms max %.3f ms\n",
              m.onset_errors.size(), m.missed_notes, 1e3 * m.mean_abs_onset_error_s,
              1e3 * m.max_abs_onset_error_s);
  std::printf("false presses: %ld (deepest %.3f of the dip)\n", m.false_presses,
              m.max_false_depression);
  std::printf("joint-limit violations: %ld\n", m.limit_violations);
  PrintOnLimit(m);
  std::printf("prior energy E(q): mean %.3f max %.3f\n", m.mean_prior_energy, m.max_prior_energy);
  std::printf("fingertips: peak speed %.3f m/s, mean squared jerk %.4g (m/s^3)^2\n",
              m.peak_fingertip_speed_mps, m.mean_squared_jerk);
  std::printf("arm joints: peak speed %.2f rad/s", m.peak_arm_speed_rad_s);
  if (m.peak_arm_joint >= 0)
    std::printf(" (%s %s at %.3f s)", m.peak_arm_side == solver::Side::kLeft ? "left" : "right",
                std::string(solver::kJointNames[m.peak_arm_joint]).c_str(), m.peak_arm_time_s);
  std::printf(", %ld snaps (faster than %.0f rad/s)\n", m.arm_snaps, options.arm_snap_rad_s);
  std::printf("finger flips (a joint faster than %.0f rad/s, the pad still): %ld\n",
              options.finger_flip_rad_s, m.finger_flips);
  std::printf("key poses: %d, %d unreachable, IK residual mean %.4f mm max %.4f mm\n", m.key_poses,
              m.unreachable_poses, 1e3 * m.mean_ik_residual_m, 1e3 * m.max_ik_residual_m);
  std::printf("warnings: %zu\n", l.warnings.size());
}

}  // namespace

void AddMetricsCommand(CLI::App& app) {
  auto flags = std::make_shared<MetricsFlags>();
  CLI::App* cmd = app.add_subcommand("metrics", "Score a motion file of `pianohands motion`");
  cmd->add_option("motion", flags->motion, "motion.json")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", flags->json, "Print the metrics as JSON");
  cmd->callback([flags] {
    const LoadedMotion loaded = ReadMotionFile(flags->motion);
    const solver::ArmModelOptions arm = ToArmModelOptions(loaded.config);
    // The shoulders where `motion` placed them: from the same notes.
    const solver::Keyboard& keyboard = solver::DefaultKeyboard();
    const solver::ArmModel left(
        solver::PlacedArmOptions(arm, solver::Side::kLeft, loaded.notes, keyboard),
        solver::Side::kLeft);
    const solver::ArmModel right(
        solver::PlacedArmOptions(arm, solver::Side::kRight, loaded.notes, keyboard),
        solver::Side::kRight);
    solver::MetricsOptions options;
    options.fps = loaded.config.fps;
    const solver::MotionMetrics m =
        solver::ComputeMotionMetrics(*loaded.motion, loaded.notes, left, right, keyboard, options);
    if (flags->json) {
      nlohmann::json j = MetricsJson(m);
      j["config"] = {{"score", loaded.config.score},
                     {"method", loaded.config.method},
                     {"keyframes", loaded.config.keyframes},
                     {"interp", loaded.config.interp},
                     {"fps", loaded.config.fps}};
      std::cout << j.dump(2) << '\n';
    } else {
      PrintText(loaded, m, options);
    }
  });
}

}  // namespace ph::apps
