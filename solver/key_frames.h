// The key-frame planner of the paper's §IV-A: pre-keying, keying and releasing moments per hand.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <vector>

#include "scores/performance.h"
#include "solver/arm_model.h"
#include "solver/keyboard.h"

namespace ph::solver {

struct KeyFrameOptions {
  // Group b of the paper (true) adds a pre-keying frame before each onset; group a omits it.
  bool pre_keying = true;
  double pre_keying_s = 0.100;  // dt of §IV-C: pre-keying at t' = t − dt
  // y_over − y_top: the striking pad this far above its key. A steep fingertip reaches up to
  // ~4.5 mm below its pad point (the distal phalanx's last quarter); with 3 mm the tips of
  // fingers waiting over their keys were up to 2.8 mm inside them (K. 545's left little finger
  // over E3 for 0.8 s), more than the skin gives (2 mm). 5 and 6 mm clear more still
  // (scene_frame_test), but struck corpus notes early (solver_motion_library_test).
  double over_m = 0.004;
  // A held key stays down until its release: the finger holds at the release moment and is
  // y_over above the key release_lift_s later, so the key rises just after the note ends (a
  // released piano key is back up within a few tens of milliseconds).
  double release_lift_s = 0.030;
  // A key struck again less than release_lift_s after its release (legato repeats, or the
  // reader's "released at the new onset") is let go this long before the new onset instead (at
  // most half way into the note), so that it rises before it is struck.
  double repeat_gap_s = 0.060;
  // A finger that plays another key next, less than this after its release (a legato line the
  // fingering gives one finger), is let go this long before that onset (at most half way into
  // its note): it needs the time to come out of one key and get over the next.
  double finger_transfer_s = 0.050;
  // A finger lets go of a key and waits over it, unless the other hand is on that key or comes
  // to it less than this before its pre-keying: then the finger is free, out of the other
  // hand's way. Für Elise's bars 13–15, where the hands take turns on E5 and D#5, over five
  // shoulder offsets (contact_noise, with KeyPoseOptions::apart_in_between_arm_rad): frames with
  // the hands more than 2 mm inside each other 82.8 → 39.0, arm snaps 14.8 → 21.0, with skin in
  // an unplayed key 69.2 → 68.0. 0: only while the other hand pre-keys, strikes or holds it.
  double other_hand_s = 0.3;
  // Moments closer than this are one key frame (a chord's notes, a release at the next onset).
  double merge_s = 1e-4;
  // Dense passages: a pre-keying frame squeezed between its lower bound and the onset is
  // dropped when less than this remains before the onset.
  double min_pre_keying_s = 0.002;
};

// What one finger does at a key frame.
enum class FingerRole {
  kFree,       // no target: the IK's null space decides, kept above the key tops
  kPreKeying,  // the pad y_over above its key's strike point
  kKeying,     // the pad at the strike point of the pressed key (y_key), the key's first moment
  kHolding,    // the pad stays at the pressed strike point
  kReleased,   // the pad y_over above the key it just released
  kTransit,    // an inserted in-between frame (key_poses.h): on the line between two targets
};

struct FingerTarget {
  FingerRole role = FingerRole::kFree;
  int pitch = -1;                                  // the key concerned, MIDI; −1 when free
  int note = -1;                                   // index into Performance::notes; −1 when free
  Eigen::Vector3d p_KF = Eigen::Vector3d::Zero();  // m, in K; meaningful unless free
};

// One key frame of one hand: a time and a target (or none) for each finger 1..5 (index 0..4).
struct KeyFrame {
  double time_s = 0;
  std::array<FingerTarget, kNumFingers> fingers;
};

// The striking point of each note on its key at rest (K, m), from Keyboard::StrikePoint with
// the hand's neighbouring pitches as context. Notes without a finger or outside the keyboard
// get NaN-free zeros and are skipped by the planner.
std::vector<Eigen::Vector3d> StrikePoints(const scores::Performance& performance,
                                          const Keyboard& keyboard);

// The release each note is played with: its release_s, or earlier for a key struck again
// (KeyFrameOptions::repeat_gap_s) or a finger going on to another key
// (KeyFrameOptions::finger_transfer_s). One per note of the performance, s.
std::vector<double> PlayedReleases(const scores::Performance& performance,
                                   const KeyFrameOptions& options);

// The key frames of one hand, sorted by time. Every note of the hand needs a finger 1..5
// (run AssignFingering first) and a pitch on the keyboard; others are skipped, with a warning
// appended to `warnings` (may be null). Rules:
//  keying at each onset; holding at every frame after the onset up to and including the
//  played release (PlayedReleases); released (pad y_over above the key) at release +
//  release_lift_s; group b adds pre-keying at onset − pre_keying_s, and the finger waits y_over
//  above its key at any frame between its pre-keying and its onset. Dense passages: the pre-keying
//  moment has a lower bound, the later of the same finger's previous release and the hand's
//  previous keying or release moment; it is onset − pre_keying_s or the middle between that bound
//  and the onset, whichever is later (so the hand never has to get there in less time than it
//  then waits), and is dropped when less than min_pre_keying_s would remain. When one finger gets
//  two roles at one frame, keying and holding win over pre-keying, which wins over released;
//  between equals, the later note. A finger released over a key that another finger pre-keys,
//  strikes or holds at that frame (a repeated note with a change of finger), or that the other
//  hand plays then or soon after (KeyFrameOptions::other_hand_s), is free there.
std::vector<KeyFrame> PlanKeyFrames(const scores::Performance& performance, scores::Hand hand,
                                    const Keyboard& keyboard, const KeyFrameOptions& options,
                                    std::vector<std::string>* warnings = nullptr);

}  // namespace ph::solver
