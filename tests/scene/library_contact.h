// A bundled score played by the default motion (method C, group b, with the hand clearance and
// the fingers' shape), and where its skin lies inside keys that no note is playing: shared by
// scene_frame_test, which bounds it, and the scene_contact_noise tool, which measures how much
// that count moves when the shoulders move by a nanometre.
#pragma once

#include <array>
#include <memory>
#include <set>
#include <string>

#include "raytrace/vec.h"
#include "scores/performance.h"
#include "solver/arm_model.h"
#include "solver/keyboard.h"
#include "solver/motion_builder.h"

namespace ph::scene::test_library {

struct Piece {
  scores::Performance performance;
  std::unique_ptr<solver::ArmModel> left_model, right_model;
  std::unique_ptr<solver::BuiltMotion> built;
  const solver::ArmModel& left() const { return *left_model; }
  const solver::ArmModel& right() const { return *right_model; }
  // Per arm, the times of the planned key frames (and the lead-in rest frame): every other
  // pose of the motion is an in-between one (key_poses.h).
  std::array<std::set<double>, 2> key_times;
};

// scores/library/NAME.musicxml, fingered, with the shoulders placed for the piece as `pianohands
// motion` and `render` place them, then both moved along x by shoulder_offset_m (0: the
// motion the program makes).
std::unique_ptr<Piece> LoadPiece(const std::string& name, double shoulder_offset_m = 0);

// True when note n is held, or about to be struck (0.15 s) or just released (0.1 s), at t: the
// window in which its key counts as played and its finger as playing.
bool InPlayedWindow(const scores::Note& n, double t);

// True when a note of `pitch` is in its played window at t.
bool BeingPlayed(const scores::Performance& p, int pitch, double t);

// True when `finger` of `hand` has no note in its played window at t.
bool FingerFree(const scores::Performance& p, scores::Hand hand, int finger, double t);

// The digit 1..5 a bone belongs to (thumb CMC..IP, then four joints a finger), or 0 (the arm
// and palm).
int DigitOfBone(int bone);

// How far (m) skin vertex v (in K) lies below the top of a key that is not being played at t,
// with the keys pressed by `depressions` (0..1 per key from A0), and that key in *key; 0 (and
// *key untouched) when it is in no such key by more than 0.5 mm.
double DepthInUnplayedKey(const raytrace::Vec3& v, const solver::Keyboard& keyboard,
                          const std::array<double, solver::kNumKeys>& depressions,
                          const scores::Performance& p, double t, const solver::Key** key);

}  // namespace ph::scene::test_library
