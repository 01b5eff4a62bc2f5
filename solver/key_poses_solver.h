// The solver behind SolveKeyPoses (solver/key_poses.h), shared by its two source files:
// key_poses.cpp (the frames, the IK, the in-between frames) and key_poses_clearance.cpp (the
// hand's shape and its way out of the keys). Not part of the solver's interface.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "solver/hand_clearance.h"
#include "solver/ik.h"
#include "solver/key_poses.h"

namespace ph::solver::key_poses_internal {

class PoseSolver {
 public:
  PoseSolver(const ArmModel& model, const Keyboard& keyboard, const KeyPoseOptions& options,
             std::vector<std::string>* warnings)
      : model_(model),
        keyboard_(keyboard),
        options_(options),
        warnings_(warnings),
        clearance_(model, keyboard, options.clearance),
        metric_(IkMethodMetric(model, options.ik.method)) {}

  // The frame's pose; an unreachable one is retried without its released fingers' targets, then
  // without its held keys, then without its waiting (pre-keying) fingers too.
  KeyPose Solve(const KeyFrame& frame, const JointVector& q0);
  // The fingers freed: none; released ones; released ones and holds; all but the striking ones.
  enum Drop { kKeepAll, kDropReleased, kDropHolds, kDropAll };
  KeyPose Solve(const KeyFrame& frame, const JointVector& q0, Drop drop);
  // SolveKeyPose from q0, and from q_b when q0 does not reach; guarded: a non-finite pose
  // (an IK defect, fixed, once seen with method B) is reported as unreachable at the start
  // pose instead of poisoning the following frames. `restart` false: q0 only (the clearance
  // passes, whose fallback is the height-only bound from the free solution).
  IkResult Ik(const KeyPoseTargets& targets, const JointVector& q0, bool restart = true);
  // The clearance active set from `result` (solved for `targets`): pin every free pad lower
  // than clearance_m over the keys within slack_m at its (x, z) at that height, or with
  // `height_only` bound its height alone (KeyPoseTargets::y_KF_min, x and z free), and
  // re-solve, max_clearance_passes times.
  IkResult Clear(KeyPoseTargets* targets, IkResult result, double clearance_m, double slack_m,
                 bool height_only, KeyPose* pose);
  // KeyPoseOptions::finger_shape from `result`, which reached *targets: bounds the knuckles
  // found below their floor (HandClearance::Floor, the keys their finger does not play in
  // `played`, or the arch's heights, whichever is higher) and re-solves from there,
  // finger_shape_passes times;
  // *targets keeps the bounds of the last pass that reached its targets, and that pass's
  // result is returned.
  IkResult Shape(KeyPoseTargets* targets, const PlayedKeys& played, IkResult result, KeyPose* pose);
  // The free fingers out of the keys (KeyPoseOptions::hand_clearance, HandClearance::Clear)
  // from `result`, which reached `targets`; records what is left in pose->clearance_depth_m.
  void ClearHand(const KeyPoseTargets& targets, const PlayedKeys& played, IkResult* result,
                 KeyPose* pose);
  // At a key frame, after the free fingers: each finger with a target by its own four joints,
  // its pad held where it is (the finger rolls about it), then the whole arm with every pad
  // held, out of the keys they do not play, each kept where it leaves the capsules shallower
  // (ClearanceOptions::playing_fingers, whole_arm).
  void ClearPlayingFingers(const KeyPoseTargets& targets, const PlayedKeys& played,
                           IkResult* result, KeyPose* pose);
  // In an in-between frame, after the free fingers: the whole arm with every pad held, out of
  // the other hand's capsules at that moment where it is inside them (ClearanceOptions::
  // hands_apart), kept where that leaves the overlap smaller.
  void StepApart(const KeyPoseTargets& targets, const PlayedKeys& played, IkResult* result,
                 KeyPose* pose);
  // The depth of capsule i at the pose in data_: in the keys not in `played`, or in the other
  // hand at the frame being solved, whichever is deeper (m, margins 0).
  double CapsuleDepth(int i, const PlayedKeys& played) const;
  // HandClearance::Clear from *q moving the joints of D (and out of the other hand's capsules,
  // when there are any), up to three times, each letting the capsules it could not clear stay as
  // deep as they are at *q; true and *q updated when it reached every target.
  bool StepOut(const KeyPoseTargets& targets, const PlayedKeys& played, const JointVector& D,
               JointVector* q, KeyPose* pose);
  // Whether `drop` lets a finger of this role go.
  static bool Dropped(Drop drop, FingerRole role);
  // The largest turn of an arm joint (shoulder to wrist) from q0 to q, rad.
  static double ArmChange(const JointVector& q, const JointVector& q0);
  // Frees the fingers the last Solve(frame, q0) let go in `frame`, so that the in-between frames
  // next to it do not bring them back; returns, per finger, the note whose held key it let go
  // (or −1).
  std::array<int, kNumFingers> FreeDropped(KeyFrame* frame) const;
  // Records a pose kept in the motion: an unreachable one becomes a warning.
  void Accept(const KeyPose& pose);
  // Appends the in-between frames and poses that (a, b) needs, in time order, bisecting where
  // a pad enters a key it should not, down to max_insertions levels.
  void Refine(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb, const KeyPose& b, int depth,
              std::vector<KeyFrame>* frames, std::vector<KeyPose>* poses);
  // The other hand, when this one keeps out of it (SolveKeyPoses).
  const OtherHand* other_hand = nullptr;
  bool Apart() const {
    return other_hand && options_.hand_clearance && options_.clearance.hands_apart;
  }
  // The deepest entry (m) of a pad into a key its finger targets in neither frame, over the
  // interior check points of the linear interpolation from a to b, and where it is.
  double WorstEntry(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb, const KeyPose& b,
                    double* t_worst);

 private:
  const ArmModel& model_;
  const Keyboard& keyboard_;
  const KeyPoseOptions& options_;
  std::vector<std::string>* warnings_;
  HandClearance clearance_;
  JointVector metric_;
  IkWorkspace ws_;
  ArmData data_;
  bool in_between_ = false;  // solving an in-between frame
  // Solving a key frame that only lifts fingers by the least change, like an in-between frame
  // (KeyPoseOptions::lift_max_arm_change_rad).
  bool least_change_ = false;
  // The in-between frame being solved keeps the hand's shape (KeyPoseOptions::
  // finger_shape_in_between; Refine turns it off for a frame the shape would swing the arm in).
  bool shape_in_between_ = true;
  // Likewise it keeps apart from the other hand (KeyPoseOptions::apart_in_between_arm_rad).
  bool apart_in_between_ = true;
  // The fingers ClearHand may move (bit f for finger f + 1): all at a key frame; in an
  // in-between frame those free there (KeyPoseOptions::free_finger_ramp_s).
  unsigned movable_ = (1u << kNumFingers) - 1;
  // Of those, the ones with a target at an end of the interval: their change is scaled by
  // ramp_weight_, the time to the nearer end over KeyPoseOptions::free_finger_ramp_s (≤ 1).
  unsigned ramped_ = 0;
  double ramp_weight_ = 1;
  // The other hand's capsules at the frame being solved (empty without other_hand).
  std::vector<PlacedCapsule> others_;

 public:
  // The free fingers ClearHand may try other shapes for at a key frame
  // (ClearanceOptions::reseed_depth_m): those without a target in the key frames either side
  // too (one about to strike or just released keeps its way). Refine sets it for an in-between
  // frame (KeyPoseOptions::reseed_in_between_min_s) and puts the key frame's back.
  unsigned reseedable = (1u << kNumFingers) - 1;

 private:
  Drop drop_ = kKeepAll;  // what the last Solve(frame, q0) let go
};

}  // namespace ph::solver::key_poses_internal
