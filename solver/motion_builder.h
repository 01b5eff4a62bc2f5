// From a fingered Performance to a Motion: key frames, key poses and interpolation, both hands.
#pragma once

#include <array>
#include <vector>

#include "scores/performance.h"
#include "solver/arm_model.h"
#include "solver/key_frames.h"
#include "solver/key_poses.h"
#include "solver/keyboard.h"
#include "solver/motion.h"

namespace ph::solver {

struct MotionOptions {
  KeyFrameOptions key_frames;  // group b by default; pre_keying = false is group a
  KeyPoseOptions key_poses;    // key_poses.ik.method: A..D
  Interpolation interpolation = Interpolation::kLinear;
};

// The motion and what it was made of; index 0 is the left arm, 1 the right (Side's order).
struct BuiltMotion {
  Motion motion;
  std::array<std::vector<KeyFrame>, 2> frames;
  std::array<std::vector<KeyPose>, 2> poses;
};

// `arm` with `side`'s shoulder placed for the notes that side's hand plays
// (ShoulderShiftX over the centres of its keys; shoulder_placement.h), for the whole piece: the
// model to build that arm with, for BuildMotion and for everything that replays its motion.
ArmModelOptions PlacedArmOptions(const ArmModelOptions& arm, Side side,
                                 const std::vector<scores::Note>& notes, const Keyboard& keyboard,
                                 const ShoulderShiftOptions& shift = {});

// Plans and solves both hands of `performance` (every note needs a finger: AssignFingering
// first). Each arm starts from its rest pose q_b, settled above the keys before the first key
// frame; an arm without notes stays there. With key_poses.hand_clearance and
// clearance.hands_apart the hands keep out of each other: the right is solved alone, the left
// around it (OtherHand), and the right again around that left, so that both give way (Für
// Elise: frames with the hands' capsules more than 2 mm inside each other 111 → 79 of 1260 at
// 30 fps, scene_frame_test). Warnings (unplayable notes, unreachable poses, the hands inside
// each other: FindHandsOverlaps) go to Motion::warnings; nothing throws for an unplayable score.
BuiltMotion BuildMotion(const scores::Performance& performance, const ArmModel& left,
                        const ArmModel& right, const Keyboard& keyboard,
                        const MotionOptions& options);

// A stretch of a motion in which the two hands are inside each other: the left hand's clearance
// capsules (hand_clearance.h; they hold the rendered skin) overlap the right's by more than the
// threshold: first_s and last_s are the first and last samples over it (gaps shorter than
// merge_s bridged), deepest_m the deepest overlap, at deepest_s.
struct HandsOverlap {
  double first_s = 0, last_s = 0;
  double deepest_s = 0, deepest_m = 0;
};

struct HandsOverlapOptions {
  double threshold_m = 0.005;
  double step_s = 1.0 / 60;  // the motion sampled this often over [start_s, end_s]
  double merge_s = 0.25;     // stretches closer than this are one
};

// The stretches of `motion` (arms `left` and `right`) with the hands inside each other, in
// time order. BuildMotion names each in a warning: in Für Elise's bridge (both hands on D#5 and
// E5 in turn) the hands-apart step leaves them up to 49 mm inside each other over 28.6–30.4 s.
std::vector<HandsOverlap> FindHandsOverlaps(const Motion& motion, const ArmModel& left,
                                            const ArmModel& right, const Keyboard& keyboard,
                                            const HandsOverlapOptions& options = {});

}  // namespace ph::solver
