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
// 30 fps, scene_frame_test). Warnings (unplayable notes, unreachable poses) go to
// Motion::warnings; nothing throws for an unplayable score.
BuiltMotion BuildMotion(const scores::Performance& performance, const ArmModel& left,
                        const ArmModel& right, const Keyboard& keyboard,
                        const MotionOptions& options);

}  // namespace ph::solver
