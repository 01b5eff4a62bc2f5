// Key poses: the IK of the chosen method at every key frame of one hand, warm-started.
#pragma once

#include <string>
#include <vector>

#include "solver/arm_model.h"
#include "solver/hand_clearance.h"
#include "solver/ik.h"
#include "solver/key_frames.h"
#include "solver/keyboard.h"

namespace ph::solver {

struct KeyPoseOptions {
  // A struck key counts as at the bottom from 99.5 % of its dip (MetricsOptions::bottom_fraction,
  // 0.05 mm of a white key's 10 mm): the pads reach their targets well within that, so that a
  // key is not still going down while held.
  IkOptions ik{.tolerance_m = 0.01e-3};
  // Free fingertip pads (no target at the frame) must stay this far above the key tops below
  // them (within clearance_slack_m sideways; FloorBelow), m. An active set: solve, pin every free
  // pad found lower than key top + clearance_m to its (x, z) at exactly that height, re-solve from
  // there, up to max_clearance_passes times. Where that point is out of reach (a stretch), the pose
  // is solved again from the free one with only the pads' heights bounded (IK height-only
  // inequalities, x and z free) before anything is let go.
  double clearance_m = 0.004;
  double clearance_slack_m = 0.008;
  double front_margin_m = 0.03;  // the floor reaches this far in front of the keys (FloorBelow)
  int max_clearance_passes = 4;
  // Between two key poses the interpolated pads are checked at interval_checks interior
  // points (more in long intervals, check_spacing_s apart); an in-between frame is inserted
  // where a pad enters a key that neither frame presses with that finger, enters the key it
  // strikes through its side, sinks below a pressed target, or (a held key, the same target in
  // both frames) strays from it by more than hold_tolerance_m; up to max_insertions deep. In it,
  // a finger changing keys travels the straight line in x and z lifted clearance_m above the keys
  // under it and at either end, one going down onto or up from its own key keeps the straight
  // line, one holding stays, the others are free and kept clear as above. It is solved from the
  // interpolated pose by the least change (method A, or B's weighted norm for B and D; no prior
  // pull, no retry from q_b), so that it stays on the path between its neighbours.
  int interval_checks = 7;
  double check_spacing_s = 0.008;  // and at least one check point this often
  // and one for every check_travel_m the farthest-moving pad travels (a black key's corner is
  // a few millimetres; a fast pad can pass it between two check points), up to 64 in all
  double check_travel_m = 0.003;
  double hold_tolerance_m = 0.0005;
  int max_insertions = 10;
  // Intervals shorter than this are not split further, s (a free finger swept through a key
  // between two in-between poses 2.7 ms apart: Für Elise, G#4 at 27.73 s, method C, group a).
  double min_interval_s = 0.001;
  // A struck key reaches its bottom (bottom_fraction of its dip, where MetricsOptions counts
  // it) no earlier than onset_tolerance_s before its onset: where the interpolated pad is there
  // sooner (at a check point, or at that moment), an in-between frame is inserted.
  double bottom_fraction = 0.995;
  double onset_tolerance_s = 0.0006;
  // A key struck without a pre-keying frame before it (group a) goes down within the last
  // strike_s before its onset (a pianist's key descent takes 10–30 ms): where the interpolated
  // pad enters it earlier, an in-between frame is inserted, with that finger kept clear above.
  double strike_s = 0.020;
  // A key frame that only lifts fingers (one released, none striking or approaching a key)
  // whose solution turns an arm joint (shoulder to wrist) more than this from the pose before
  // it is solved again like an in-between frame, by the least change from that pose and without
  // the prior's pull, and that pose kept where it reaches its targets with the smaller turn and
  // leaves the hand no deeper in the keys (by clearance.margin_m). The prior then relaxes the arm
  // over the interval to the next key frame instead of within the lift. Für Elise's left hand
  // took its index off E3 while its thumb held A3 with the wrist flexed 27° further by the
  // shape's floors, and let A3 go 0.2 s later with the wrist straightening 53° in 30 ms, 14
  // times (C b, clearance, 60 fps: 46 arm snaps, 33 rad/s peak → 17, 19 rad/s; K. 545 75 → 72,
  // the scale 9 → 7, the chords and the thumb-under study unchanged). Only with hand_clearance
  // or finger_shape (without them the paper's method is left alone); 0 turns it off.
  double lift_max_arm_change_rad = 0.35;
  // With hand_clearance, a finger that has let its key go no longer counts that key as its own
  // (the scene's test allows its skin there 0.1 s after the release), and its release-lift pad
  // goes this much higher than KeyFrameOptions::over_m, so that the skin can leave the key: a
  // thumb lies on its side, lower than its pad. K. 545's left hand rested 0.9 s between two
  // E3 + C4 chords with its thumb 3 mm inside C4 (the key it had let go was its own to the
  // solver) and its little finger in E3. Frames with skin in an unplayed key over five shoulder
  // offsets (scene_contact_noise), 0 → 5 mm: K. 545 88.8 → 43.8 (free fingers 60.4 → 14.8), the
  // thumb-under study 16.6 → 2.8, the scale 7.0 → 4.4, the chords 480 → 480, Für Elise 54.0 →
  // 56.8, but its arm snaps 18.2 → 29.4 (K. 545 67.4 → 54.0). 4 mm: Für Elise 53.0 (snaps
  // 32.4), K. 545 49.2; 6 mm: 56.4 (18.4), 45.2, but a free finger pressed F#4 (K. 545, C b);
  // 7 mm: 71.6, 43.2. The key no longer its own without the higher lift: Für Elise 71 (offset 0).
  double release_extra_m = 0.005;
  // In-between frames only guard the path: their iterations stop at this step, rad
  // (IkOptions::step_tolerance_rad for the key frames themselves).
  double in_between_step_tolerance_rad = 1e-3;
  // The rest of the hand (knuckles, the sides and ends of the fingers, the thumb; the capsules
  // of hand_clearance.h) is kept out of the keys it does not play too: once the pads are placed
  // and cleared, the fingers without a target are moved, by their own joints only, by the
  // least change that keeps the pads' bounds and lifts their capsules margin_m above every key
  // (a finger may enter only the key it plays); where a capsule cannot be lifted it may stay as
  // deep as it was and the others are lifted. In an in-between frame the arm, the palm and the
  // playing fingers keep the pads' solution (moving them there bent the striking pads' paths
  // and keys went down early) and only the fingers free at both its ends are moved (one free
  // at one end only may be on its way to a strike). At a key frame, next, each playing finger
  // rolls about its held pad by its own joints and then the whole arm moves with every pad
  // held (ClearanceOptions::playing_fingers, whole_arm): a pressing finger hooked back under
  // its pad or slanted across its key, or a hand collapsed onto the keys, has its knuckles in
  // the keys beside its own, which its free fingers' joints cannot change. Where the interpolation
  // takes a capsule clear at both ends more than interval_slack_m into a key, an in-between frame
  // is inserted (solved like the others, it shortens the interpolated stretch). At a key frame, a
  // finger free there and in the key frames either side whose capsules stay deeper than
  // clearance.reseed_depth_m (a finger hooked under the keys: the step is local) is tried again
  // from its rest shape, from a straight one and from one raised at its knuckle, and the shape
  // leaving the least depth is kept. So is a finger in an in-between frame of an interval at
  // least reseed_in_between_min_s long, where it is free and free at the interval's end (it
  // goes to no key before that end; the interval's start may be its release).
  // KeyPose::clearance_depth_m is what is left. Off by default: with it, the library's patterns
  // (solver_motion_library_test, all four methods, both groups) keep their bounds, but 3 of the
  // corpus cases of that test do not (Für Elise C a: 2 false presses; Mozart's sonata facile A a: a
  // note 16.3 ms off; C b: a pose out of reach).
  bool hand_clearance = false;
  ClearanceOptions clearance;
  // The chords' right middle finger let G4 go and lay hooked in G4 and G#4 for the 3.9 s of
  // C-F-A-C played 1-2-4-5: the key frames either side are its release and a frame 3.9 s later,
  // so it was never reseeded. Over five shoulder offsets (scene_contact_noise), frames with skin
  // in unplayed keys, ∞ (key frames only) → 0.25 s: the chords 114.8 → 78.8 (fingers playing
  // nothing 55 → 3), K. 545 49.6 → 46.6, Für Elise, the scale and the thumb-under study
  // unchanged (68.0, 1.0, 0.2). At 0.1 s, Für Elise's left hand in the bridge took new shapes
  // into C#5 (offset 0: 62 → 71 frames); at 0.5 s the chords kept 39 and K. 545 went back to 52.
  double reseed_in_between_min_s = 0.25;
  // The hand's shape: each finger keeps its PIP and DIP joint centres (the thumb's MCP and IP)
  // above the keys it does not play, by the skin's radius there (HandClearance::Floor with the
  // clearance capsules' radii, KnuckleRadius) plus finger_shape_margin_m; over its own key it may
  // go down with its pad. A pressing finger otherwise hooks back under its pad or slants across
  // its key, and its knuckles, 18–20 mm wide, sink into the keys beside it (scene_frame_test); a
  // free finger between two playing ones drops between the keys. And the hand keeps an arch
  // (arch_*): every long finger's MCP head at least arch_mcp_height_m above the white tops, each
  // long finger with a target its PIP arch_pip_rise_m and its DIP arch_dip_rise_m above its pad
  // (the PIP above the DIP above the pad, the distal phalanx steep); 0 turns one off. Without the
  // arch the knuckle floors were met by laying the finger straight along its key with the wrist
  // dropped (the flat hand of out/s8/contact); with it they are met by curving it. These are
  // floors of the pads' IK (KeyPoseTargets::knuckle_floor: one-row inequalities in the active
  // set, like the free pads' height bounds; beside a key's edge tilted by the floor's slope, so
  // that the knuckle also moves away from it), so the pads stay the task and the prior the
  // null-space term: the knuckles found below their floor are bounded there and the pose
  // re-solved from where it is, up to finger_shape_passes times; bounds that put the targets out
  // of reach are retried half way up, and a pose keeps the bounds of the last pass that reached
  // its targets. Where the free pads' pins are then out of reach, the pose is solved without the
  // shape. In the in-between frames too (finger_shape_in_between), but without the MCP heads'
  // floor (an arm row: it bent the striking pads' paths there, Für Elise C a pressed a key
  // falsely) and without the free fingers' floors (they took the chords' left ring finger deeper:
  // 66 → 127 frames). Measured (scene_frame_test, with hand_clearance, frames with skin more
  // than 0.5 mm in an unplayed key): Für Elise 753 → 480, K. 545 439 → 295, the chords 485 → 487
  // (the knuckle floors alone, at key frames: 562, 323, 485); at the key poses of Für Elise (the
  // arch at key frames only) the lowest MCP head was under 35 mm above the white tops in 52 of 649
  // (the arch out of reach with the pads held, kept half way or not at all), and no playing long
  // finger's DIP was below its pad (27 of 1765 before the knuckle floors). Off by default, on with
  // hand_clearance in the tests (solver_motion_library_test's _clear patterns).
  bool finger_shape = false;
  double finger_shape_margin_m = 0.001;
  int finger_shape_passes = 3;
  bool finger_shape_in_between = true;
  // An in-between frame whose shaped solution moves an arm joint (shoulder to wrist) more than
  // this from the interpolated pose it starts from is solved again without the shape, and the
  // smaller move kept. With two or three pads held the shape's floors can turn the arm about them
  // into another configuration (20–27° at the shoulder, forearm and wrist), and the next
  // in-between frame back: poses a millisecond apart alternated, the joint-space line between
  // them left the held pads, and keys came up and went down again. The corpus Für Elise (method
  // C, group b, with hand_clearance) struck 10 notes 1.5–96 ms off; with this bound none is 1 ms
  // off (2°: 1 false press; 4°: 1; 8°: none). Measured on scene_frame_test, frames with skin in
  // an unplayed key: Für Elise 185 → 200, K. 545 137 → 139, the chords 483 → 483.
  double finger_shape_in_between_arm_rad = 0.14;
  // Likewise, an in-between frame kept apart from the other hand (OtherHand) whose solution
  // moves an arm joint more than this from the interpolated pose is solved again without the
  // other hand, and the smaller move kept. Where the hands cannot both keep out (Für Elise's
  // bars 13–15, the hands in turn on E5 and D#5), the push of each in-between frame threw the
  // arm into another configuration and the next one back: poses 0.5 ms apart, the left wrist
  // turning 44 rad/s. Für Elise over five shoulder offsets (contact_noise): arm snaps
  // 26.6 → 14.8 with this alone, frames with the hands more than 2 mm inside each other
  // 70.2 → 82.8, with skin in an unplayed key 63.6 → 69.2.
  double apart_in_between_arm_rad = 0.07;
  // In an in-between frame, the fingers free there move out of the keys they do not play (their
  // own joints, the pad kept above the keys), not only those free at both ends of the interval:
  // a finger on its way from the key it released to the next it strikes hung its distal bones
  // into the keys beside them (the scale's single frames between two poses). Its change from
  // the interpolated pose is scaled by the time to the nearer end over this (at most 1), so it
  // does not jump beside the pose it leaves or reaches: unscaled, a released index finger went
  // 55 mm in 0.5 ms and through D#5 (the corpus sonatina, method C, group a). 0: only fingers
  // free at both ends. Frames with skin in an unplayed key (scene_frame_test), 0 → 0.05 s:
  // Für Elise 205 → 119, K. 545 142 → 99, the chords 483 → 481, the scale 52 → 7, the
  // thumb-under study 60 → 26 (0.02 s: 117, 98, 481, 4, 26; 0.1 s: 134, 103, 481, 13, 36).
  double free_finger_ramp_s = 0.05;
  // MCP 40 mm: a pianist's knuckles are 40–60 mm above the keys' fronts; DIP 10 mm above the pad
  // is the distal phalanx about 30° from the key (its bone; the pad is 4.8 mm palmar of it), PIP
  // 20 mm: the middle phalanx steeper still. One setting measured, not tuned.
  double arch_mcp_height_m = 0.040;
  double arch_dip_rise_m = 0.010;
  double arch_pip_rise_m = 0.020;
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
  // How far the deepest clearance capsule is inside a key the frame does not play, past the
  // margin (m; ≤ 0 when the whole hand is clear, KeyPoseOptions::hand_clearance).
  double clearance_depth_m = 0;
  // How far the deepest is inside the other hand's capsules at that moment (m; 0 when apart or
  // solved without the other hand).
  double hand_overlap_m = 0;
};

// The highest key top under the point (x, z) of K, within `slack_m` sideways (key gaps are
// 1 mm) or behind it (toward the hinge: a black key's front end), or −inf when no key is
// there. m.
double KeyTopBelow(const Keyboard& keyboard, double x, double z, double slack_m = 0.002);

// What a pad at (x, z) of K must stay above: KeyTopBelow, and in front of the keys (0 < z ≤
// front_margin_m, over the keyboard's width) the white tops' height, where the key slip and the
// front rail are. m.
double FloorBelow(const Keyboard& keyboard, double x, double z, double slack_m,
                  double front_margin_m);

// Solves every frame in order, each from the previous pose (the first from q_start; a key frame
// whose targets are not reached from it is retried from q_b, not its clearance pins, whose
// fallback is the height-only bound), and inserts the in-between frames of
// KeyPoseOptions into `frames` (poses and frames stay one to one). A frame out of reach is
// retried with its released fingers free, then its held keys let go, then its pre-keying fingers
// free too. An unreachable frame is a value: its pose is the IK's best, and a warning names it.
// With `other_hand` (and hand_clearance, clearance.hands_apart), the hand keeps out of it: at key
// frames the clearance steps keep its capsules out of the other hand's at that moment too, and
// an in-between frame is inserted where the interpolation takes a capsule apart at both ends
// into it, in which the whole arm moves out of its way with the pads held (StepApart).
std::vector<KeyPose> SolveKeyPoses(const ArmModel& model, const Keyboard& keyboard,
                                   std::vector<KeyFrame>* frames, const JointVector& q_start,
                                   const KeyPoseOptions& options,
                                   std::vector<std::string>* warnings = nullptr,
                                   const OtherHand* other_hand = nullptr);

}  // namespace ph::solver
