// Quality measures of a Motion against its notes: key presses, onsets, limits, prior, smoothness.
#pragma once

#include <array>
#include <numbers>
#include <vector>

#include "scores/performance.h"
#include "solver/arm_model.h"
#include "solver/keyboard.h"
#include "solver/motion.h"

namespace ph::solver {

struct MetricsOptions {
  double fps = 60;                // frames sampled from Motion::start_s() to end_s()
  double pressed_fraction = 0.9;  // a key counts as pressed at this fraction of its dip
  double false_fraction = 0.1;    // a key not being played may not go deeper than this
  // Per-frame scoring ignores a key within this time of one of its notes' onset or release: the
  // key is travelling then (pre-keying brings it down over the last ~7 ms before the onset).
  double transition_tolerance_s = 0.020;
  // A key struck again at (or within repeat_window_s of) the release of its previous note has
  // to rise in between: the last repeat_window_s of the previous note are not scored either.
  double repeat_window_s = 0.100;
  // A key is "being played" (so its depression is no false press) from the arm's key pose
  // before the note's onset, or approach_window_s before it if that is earlier (in-between
  // poses can sit just before an onset), to release_window_s after its release (the return).
  double approach_window_s = 0.150;
  double release_window_s = 0.050;
  // The key "reaches the bottom" when first at this fraction of its deepest depression within
  // [onset − onset_search_s, onset + onset_search_s / 2] (starting no earlier than the release
  // of the key's previous note).
  double bottom_fraction = 0.995;
  double onset_search_s = 0.15;
  // An arm joint (shoulder to wrist) turning faster than this between two frames is a snap,
  // rad/s. 15 rad/s (860°/s, 14° a frame at 60 fps) is our estimate [M] of a bound well above a
  // pianist's wrist and elbow motion; a jump between two arm configurations within a few
  // milliseconds (the solver's) is far above it.
  double arm_snap_rad_s = 15.0;
  // A finger whose pad moves less than still_pad_m between two frames (held on its key, or
  // waiting over it) while one of its joints turns faster than finger_flip_rad_s has flipped:
  // the IK's null space took another shape of that finger for the same pad, between two poses a
  // few milliseconds apart. 30 rad/s (29° a frame at 60 fps): a finger waiting over its key while
  // the hand moves on curls about its pad at up to 27 rad/s over several frames (Für Elise's left
  // index, pre-keying E3), which is the hand's motion and not a flip. 1 mm is a held pad's drift.
  double finger_flip_rad_s = 30.0;
  double still_pad_m = 0.001;
  // A joint within this of one of its limits is on it, rad (0.5°): a joint held on its limit
  // has nothing left to give, and the rest of the arm takes the task (the chords' right wrist
  // on its ulnar limit turns the fingers into a claw).
  double on_limit_rad = 0.5 * std::numbers::pi / 180.0;
};

struct MotionMetrics {
  int frames = 0;
  // Per-frame key presses (frame × key pairs) against the notes.
  long true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision = 1, recall = 1, f1 = 1;
  // Per note: signed time from the score onset to the key reaching the bottom, s (notes that
  // never reach pressed_fraction are missed and have no error).
  struct NoteTiming {
    int pitch = 0;
    double onset_s = 0;
    double error_s = 0;  // reaching the bottom − onset_s
  };
  std::vector<NoteTiming> onset_errors;  // one per timed note, by key then onset
  int missed_notes = 0;
  double mean_abs_onset_error_s = 0, max_abs_onset_error_s = 0;
  // Frame × key pairs with a key not being played deeper than false_fraction, and the deepest.
  long false_presses = 0;
  double max_false_depression = 0;
  // Frame × arm × joint samples outside the limits.
  long limit_violations = 0;
  // Frames with a joint on its lower or upper limit (MetricsOptions::on_limit_rad), by arm
  // (0 left, 1 right) and joint (kJointNames).
  struct OnLimit {
    long lower = 0, upper = 0;
  };
  std::array<std::array<OnLimit, kNumJoints>, 2> on_limit{};
  // Eq. (7) over frames and both arms.
  double mean_prior_energy = 0, max_prior_energy = 0;
  // Fingertip pads of both hands, by finite differences at fps: m/s and (m/s³)².
  double peak_fingertip_speed_mps = 0;
  double mean_squared_jerk = 0;
  // The arm joints (shoulder to wrist, both arms), by differences at fps: the fastest, rad/s,
  // and the frame-to-frame steps (per arm) with one faster than MetricsOptions::arm_snap_rad_s.
  double peak_arm_speed_rad_s = 0;
  long arm_snaps = 0;
  // Frame-to-frame steps (per finger) in which a finger flipped (MetricsOptions::
  // finger_flip_rad_s): its knuckles jump while its pad stays.
  long finger_flips = 0;
  // Where the fastest step is: its arm, its joint (kJointNames; −1 when no arm joint moves)
  // and the time it ends at, s: the key poses around that time are where a snap comes from.
  Side peak_arm_side = Side::kLeft;
  int peak_arm_joint = -1;
  double peak_arm_time_s = 0;
  // Key poses (both arms).
  int key_poses = 0, unreachable_poses = 0;
  double mean_ik_residual_m = 0, max_ik_residual_m = 0;
};

// Measures `motion` against `notes` (the played notes: Performance::notes with fingers; notes
// off the keyboard are ignored).
MotionMetrics ComputeMotionMetrics(const Motion& motion, const std::vector<scores::Note>& notes,
                                   const ArmModel& left, const ArmModel& right,
                                   const Keyboard& keyboard, const MetricsOptions& options = {});

}  // namespace ph::solver
