// Key poses: the IK of the chosen method at every key frame of one hand, warm-started.
#pragma once

#include <string>
#include <vector>

#include "solver/arm_model.h"
#include "solver/ik.h"
#include "solver/key_frames.h"
#include "solver/keyboard.h"

namespace ph::solver {

struct KeyPoseOptions {
  IkOptions ik;
  // Free fingertip pads (no target at the frame) must stay this far above the key tops below
  // them (within clearance_slack_m sideways), m. An active set: solve, pin every free pad found
  // lower than key top + clearance_m to its (x, z) at exactly that height, re-solve from there,
  // up to max_clearance_passes times. Where that point is out of reach (a stretch), the pose is
  // solved again from the free one with only the pads' heights bounded (IK height-only
  // inequalities, x and z free) before anything is let go.
  double clearance_m = 0.004;
  double clearance_slack_m = 0.008;
  int max_clearance_passes = 4;
  // Between two key poses the interpolated pads are checked at interval_checks interior
  // points; where a pad enters a key that neither frame targets with that finger, an
  // in-between frame is inserted there (fingers with targets in both frames on the straight
  // line between them, the others free and kept clear as above), up to max_insertions deep;
  // likewise where a pad with the same target in both frames (a held key) strays from it by
  // more than hold_tolerance_m.
  int interval_checks = 7;
  double hold_tolerance_m = 0.0005;
  int max_insertions = 10;
  // In-between frames only guard the path: their prior (null-space) iterations stop at this
  // step, rad (IkOptions::step_tolerance_rad for the key frames themselves).
  double in_between_step_tolerance_rad = 1e-3;
};

struct KeyPose {
  double time_s = 0;
  JointVector q;  // rad, within the model's limits
  IkStatus status = IkStatus::kConverged;
  double residual_m = 0;  // the IK's largest distance of a constrained pad from its target
  int iterations = 0;     // summed over the clearance passes
  int pinned = 0;         // free pads pinned (or height-bounded) above the key tops
  // The frame's held keys were out of reach together with its other targets and were let go.
  bool released_holds = false;
};

// The highest key top under the point (x, z) of K, within `slack_m` sideways (key gaps are
// 1 mm), or −inf when no key is there. m.
double KeyTopBelow(const Keyboard& keyboard, double x, double z, double slack_m = 0.002);

// Solves every frame in order, each from the previous pose (the first from q_start), and
// inserts the in-between frames of KeyPoseOptions into `frames` (poses and frames stay one to
// one). An unreachable frame is a value: its pose is the IK's best, and a warning names it.
std::vector<KeyPose> SolveKeyPoses(const ArmModel& model, const Keyboard& keyboard,
                                   std::vector<KeyFrame>* frames, const JointVector& q_start,
                                   const KeyPoseOptions& options,
                                   std::vector<std::string>* warnings = nullptr);

}  // namespace ph::solver
