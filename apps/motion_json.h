// The motion file of `pianohands motion` (JSON): writing it, and reading back what metrics need.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

#include "scores/performance.h"
#include "solver/arm_model.h"
#include "solver/motion.h"
#include "solver/motion_builder.h"
#include "solver/motion_metrics.h"

namespace ph::apps {

// The settings a motion was made with; written as the file's "config" object.
struct MotionConfig {
  std::string score;
  std::string method = "C";     // A..D
  std::string keyframes = "b";  // a | b
  std::string interp = "linear";
  double fps = 60;
  std::string hand_config;  // empty: the built-in defaults (= config/hand/default.toml)
  // "anatomical" | "identity" over the hand file's prior covariance; empty: the file's.
  std::string prior_covariance;
  bool ignore_given = false;
  // The whole hand kept out of the keys it does not play, not only the pads
  // (KeyPoseOptions::hand_clearance with finger_shape): what the scene's tests hold. Off, the
  // paper's method alone, whose knuckles and free fingers go through the keys beside the played
  // ones: frames with skin in an unplayed key (scene_frame_test's measure), off → on, Für Elise
  // 1101 → 200 of 1260, K. 545 620 → 139 of 660, the chords 497 → 483 of 499.
  bool clearance = true;
};

// "A".."D" → IkMethod; ph::Error otherwise.
solver::IkMethod MethodFromLetter(const std::string& letter);
// The MotionOptions of a configuration (key frames group, method, interpolation).
solver::MotionOptions ToMotionOptions(const MotionConfig& config);
// The arm model options of a configuration (its hand_config file, or the defaults, with
// prior_covariance over the file's).
solver::ArmModelOptions ToArmModelOptions(const MotionConfig& config);

// A score's motion as `pianohands motion` makes it: the score's fingers (dropped first under
// ignore_given) completed by AssignFingering, each shoulder placed for its hand's keys
// (PlacedArmOptions), then BuildMotion on the default keyboard. Built in place: the motion
// refers to nothing, but FrameBuilder and the exporters refer to its members.
struct ScoreMotion {
  ScoreMotion(scores::Performance score, const MotionConfig& config);
  ScoreMotion(const ScoreMotion&) = delete;
  ScoreMotion& operator=(const ScoreMotion&) = delete;

  scores::Performance performance;
  solver::ArmModelOptions hand;  // the configuration's hand file, before the shoulders are placed
  solver::ArmModel left, right;
  solver::BuiltMotion built;
};

nlohmann::json ConfigJson(const MotionConfig& config, const solver::MotionOptions& options);
nlohmann::json NotesJson(const std::vector<scores::Note>& notes);
nlohmann::json KeyPosesJson(const solver::Motion& motion);
nlohmann::json MetricsJson(const solver::MotionMetrics& metrics);

// What `pianohands metrics` rebuilds from a motion file. Throws ph::Error (with the file's
// name) on a file that is not a motion file.
struct LoadedMotion {
  MotionConfig config;
  std::vector<scores::Note> notes;
  std::unique_ptr<solver::Motion> motion;
  std::vector<std::string> warnings;
};
LoadedMotion ReadMotionFile(const std::string& path);

}  // namespace ph::apps
