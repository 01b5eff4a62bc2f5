// `pianohands motion` then `pianohands metrics`, run as a user runs them: the metrics of the
// motion file equal those of the same motion scored in memory (the file loses nothing: notes,
// key poses, the frame rate and the shoulders' placement all come back).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/motion_builder.h"
#include "solver/motion_metrics.h"
#include "tests/apps/run_program.h"
#include "tests/test_util.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

using testing::RunProgram;

TEST(MotionMetricsCommandTest, FileMetricsEqualTheInMemoryOnes) {
  const fs::path dir = fs::path(::testing::TempDir()) / "motion_metrics_command";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path score = testing::SourceDir() / "scores/library/k545_opening.musicxml";
  // Not the defaults: method B, group a, 50 fps (the frame rate must reach the metrics).
  ASSERT_EQ(RunProgram("motion " + score.string() + " --method B --keyframes a --fps 50 -o " +
                           (dir / "m.json").string(),
                       dir / "motion.log"),
            0)
      << testing::ReadFile(dir / "motion.log");
  ASSERT_EQ(RunProgram("metrics --json " + (dir / "m.json").string(), dir / "metrics.json"), 0)
      << testing::ReadFile(dir / "metrics.json");
  const nlohmann::json file = nlohmann::json::parse(testing::ReadFile(dir / "metrics.json"));

  scores::Performance p = scores::ReadPerformance(score);
  solver::AssignFingering(p);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const solver::ArmModel left(solver::PlacedArmOptions({}, solver::Side::kLeft, p.notes, keyboard),
                              solver::Side::kLeft);
  const solver::ArmModel right(
      solver::PlacedArmOptions({}, solver::Side::kRight, p.notes, keyboard), solver::Side::kRight);
  solver::MotionOptions o;
  o.key_poses.ik.method = solver::IkMethod::kWeighted;
  o.key_frames.pre_keying = false;
  // The command's default: the whole hand kept out of the keys (MotionConfig::clearance).
  o.key_poses.hand_clearance = true;
  o.key_poses.finger_shape = true;
  const solver::BuiltMotion built = solver::BuildMotion(p, left, right, keyboard, o);
  solver::MetricsOptions mo;
  mo.fps = 50;
  const solver::MotionMetrics m =
      solver::ComputeMotionMetrics(built.motion, p.notes, left, right, keyboard, mo);

  EXPECT_EQ(file.at("frames").get<int>(), m.frames);
  EXPECT_EQ(file.at("true_positives").get<long>(), m.true_positives);
  EXPECT_EQ(file.at("false_positives").get<long>(), m.false_positives);
  EXPECT_EQ(file.at("false_negatives").get<long>(), m.false_negatives);
  EXPECT_EQ(file.at("false_presses").get<long>(), m.false_presses);
  EXPECT_EQ(file.at("missed_notes").get<int>(), m.missed_notes);
  EXPECT_EQ(file.at("notes_timed").get<std::size_t>(), m.onset_errors.size());
  EXPECT_EQ(file.at("key_poses").get<int>(), m.key_poses);
  EXPECT_EQ(file.at("limit_violations").get<long>(), m.limit_violations);
  // Doubles are written with round-trip precision: the same numbers, not just close ones.
  EXPECT_DOUBLE_EQ(file.at("f1").get<double>(), m.f1);
  EXPECT_DOUBLE_EQ(file.at("max_abs_onset_error_s").get<double>(), m.max_abs_onset_error_s);
  EXPECT_DOUBLE_EQ(file.at("mean_abs_onset_error_s").get<double>(), m.mean_abs_onset_error_s);
  EXPECT_DOUBLE_EQ(file.at("mean_prior_energy").get<double>(), m.mean_prior_energy);
  EXPECT_DOUBLE_EQ(file.at("max_ik_residual_m").get<double>(), m.max_ik_residual_m);
  EXPECT_DOUBLE_EQ(file.at("peak_arm_speed_rad_s").get<double>(), m.peak_arm_speed_rad_s);
  EXPECT_EQ(file.at("arm_snaps").get<long>(), m.arm_snaps);
  EXPECT_EQ(file.at("finger_flips").get<long>(), m.finger_flips);
  // The joints on a limit: every one that was, by arm, with its frames at each end.
  std::size_t on_limit = 0;
  for (int s = 0; s < 2; ++s) {
    for (int j = 0; j < solver::kNumJoints; ++j) {
      const solver::MotionMetrics::OnLimit& c = m.on_limit[s][j];
      if (c.lower == 0 && c.upper == 0) continue;
      ASSERT_LT(on_limit, file.at("on_limit").size());
      const nlohmann::json& entry = file.at("on_limit").at(on_limit++);
      EXPECT_EQ(entry.at("arm").get<std::string>(), s == 0 ? "left" : "right");
      EXPECT_EQ(entry.at("joint").get<std::string>(), std::string(solver::kJointNames[j]));
      EXPECT_EQ(entry.at("lower_frames").get<long>(), c.lower);
      EXPECT_EQ(entry.at("upper_frames").get<long>(), c.upper);
    }
  }
  EXPECT_EQ(file.at("on_limit").size(), on_limit);
  // q_b's pronation is on its upper limit: at least the arm at rest there.
  EXPECT_GT(on_limit, 0u);
  // Where the fastest arm step is: a joint of one arm, named, at a time of the motion.
  ASSERT_GE(m.peak_arm_joint, 0);
  EXPECT_EQ(file.at("peak_arm_side").get<std::string>(),
            m.peak_arm_side == solver::Side::kLeft ? "left" : "right");
  EXPECT_EQ(file.at("peak_arm_joint").get<std::string>(),
            std::string(solver::kJointNames[m.peak_arm_joint]));
  EXPECT_DOUBLE_EQ(file.at("peak_arm_time_s").get<double>(), m.peak_arm_time_s);
  EXPECT_DOUBLE_EQ(file.at("config").at("fps").get<double>(), 50.0);
  // 50 fps over the motion's span, not 60.
  EXPECT_EQ(m.frames,
            static_cast<int>(std::floor((built.motion.end_s() - built.motion.start_s()) * 50)) + 1);
}

}  // namespace
}  // namespace ph
