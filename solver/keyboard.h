// The 88-key piano layout in frame K: key outlines, heights, dips, hinges and strike points.
#pragma once

#include <Eigen/Core>

#include <array>
#include <span>
#include <vector>

namespace ph::solver {

inline constexpr int kLowestPitch = 21;    // A0
inline constexpr int kHighestPitch = 108;  // C8
inline constexpr int kNumKeys = 88;
inline constexpr int kNumWhiteKeys = 52;

// True for the five black pitch classes (C#, D#, F#, G#, A#).
bool IsBlackPitch(int pitch);

// Dimensions of the keyboard in metres (anatomy.md §2.3, sources there). Defaults:
// white key pitch 23.5 mm = 22.5 mm key + 1.0 mm gap, so an octave is 7 × 23.5 = 164.5 mm
// (RoboPianist piano_constants.py; datagenetics.com gives 164–165 mm); white visible length
// 150 mm and body height 22.5 mm (RoboPianist); black key 11.9 mm wide at its base and 11.1 mm at
// its top, 95 mm long (Kawai measurement: 100 mm at the base, 92 mm at the top; RoboPianist
// models 90 mm) and 12.5 mm above the white tops (RoboPianist); dips 10 mm white (Kawai
// regulation manual via RoboPianist) and 8 mm black (RoboPianist, weak).
// Black-key centres: equal spacing at the back, C..E in 5 slots of 3W/5 and F..B in 7 slots of
// 4W/7 (anatomy.md §2.3), i.e. 0.9, 2.1, 27/7, 5 and 43/7 white pitches from C's left edge.
struct KeyboardOptions {
  double white_pitch_m = 0.0235;
  double gap_m = 0.0010;              // between neighbouring keys, white–white and white–black
  double white_length_m = 0.150;      // visible top, front edge to the hinge
  double white_height_m = 0.0225;     // key body below the top
  double black_width_m = 0.0119;      // at the base: the outline used for collisions
  double black_top_width_m = 0.0111;  // at the top: the surface fingers strike
  double black_length_m = 0.095;      // visible top, front end to the hinge
  double black_height_m = 0.0125;     // black top above the white tops
  double white_dip_m = 0.010;         // vertical travel of the front edge when fully down
  double black_dip_m = 0.008;
  // A long finger's width where it strikes, for the rule of StrikePoint that keeps a finger too
  // wide for a white key's back part in front of the black keys (the distal phalanx across the
  // pad and the middle phalanx behind it: 14–16 mm and 16–18 mm in an adult, the scene's mesh
  // 15–17 mm, every default back part between two black keys 12.7–14.3 mm). 0: every finger
  // reaches in between them, the default: with 0.016 the pressing fingers' sides were in the
  // keys beside theirs in 752 instead of 842 frames of the bundled Für Elise
  // (scene_frame_test), but three corpus cases of solver_motion_library_test broke (Für Elise
  // A b and C b struck a note 14 and 7 ms early, the sonatina's C b had a pose out of reach).
  double finger_width_m = 0.0;
  // A hand whose notes around a note (StrikeContext) span at least this many semitones is
  // stretched: its long fingers are extended, and an extended finger lies across the black keys
  // beside a white key's back part instead of dropping between them, so it strikes the white
  // key's front part, in front of the black keys (Für Elise's left hand on E2–E3–G#3 with
  // 5-2-1: on E3's back part the index's middle phalanx was 17 mm inside D#3).
  int stretch_semitones = 12;
};

// One key in frame K (x toward the treble, y up, z toward the player), metres. A white key is
// two boxes stacked front to back: the full-width front part x ∈ [front_x_min, front_x_max],
// z ∈ [notch_z, front_z], and the narrower back part between the black keys
// x ∈ [back_x_min, back_x_max], z ∈ [back_z, notch_z]. A black key is one box; its front and
// back x-ranges are equal and notch_z = front_z. Every key's top is the plane y = top_y at rest.
struct Key {
  int pitch = 60;
  bool black = false;
  int white_index = -1;  // 0..51 from A0 for white keys, -1 for black ones
  double centre_x = 0;   // the key's centre line (black) / the front part's centre (white)
  double front_x_min = 0, front_x_max = 0;
  double back_x_min = 0, back_x_max = 0;
  double front_z = 0;    // 0 for white keys, −(white − black length) for black keys
  double notch_z = 0;    // where a white key narrows: the black keys' front end + the gap
  double back_z = 0;     // the hinge line's z
  double top_y = 0;      // 0 for white keys, black_height_m for black keys
  double bottom_y = 0;   // bottom of the key body: −white_height_m for both
  double top_width = 0;  // black keys: the narrower top face (centred); white: front width
  double dip_m = 0;      // vertical travel at front_z when fully down
  // The hinge: keys rotate about the line through pivot_K along +x; a press turns the front
  // down by up to max_angle_rad = asin(dip_m / (front_z − back_z)).
  Eigen::Vector3d pivot_K = Eigen::Vector3d::Zero();
  double max_angle_rad = 0;

  // The outline seen from above as (x, z) pairs, m, counter-clockwise seen from +y (front-left
  // corner first): eight corners for a white key with a notch on each side, six with one, four
  // for a black key or a white key without black neighbours (C8).
  std::vector<Eigen::Vector2d> Outline() const;
  // True when (x, z) lies inside the outline (the top face for black keys), inclusive.
  bool ContainsTop(double x, double z) const;
};

// Where on its key a finger strikes, as the hand shapes itself around the black keys.
struct StrikeContext {
  int finger = 2;  // 1 thumb … 5 little finger
  // Other pitches the same hand plays around this note (the chord and its neighbours in time).
  // A black key among them within a fifth (7 semitones) puts the hand "in" among the black
  // keys, and its long fingers strike white keys on their narrow back part.
  std::span<const int> neighbour_pitches = {};
  // The other pitches the same hand strikes together with this note (its chord). A chord of three
  // notes or more that spans stretch_semitones or more is an octave stretch: its thumb and
  // little finger strike white keys where a hand spread over an octave reaches them
  // (StrikePoint).
  std::span<const int> chord_pitches = {};
};

// The immutable layout of the 88 keys, A0 (MIDI 21) to C8 (MIDI 108). x = 0 is the left edge of
// A0's white-key slot, so white key i's slot is [i·W, (i+1)·W] and its body is inset by half the
// gap on each side; middle C (MIDI 60, white index 23) is centred at 23.5·W = 0.55225 m.
class Keyboard {
 public:
  explicit Keyboard(const KeyboardOptions& options = {});

  const KeyboardOptions& options() const { return options_; }
  // The key of a MIDI pitch 21..108 (PH_CHECK otherwise).
  const Key& key(int pitch) const;
  const std::array<Key, kNumKeys>& keys() const { return keys_; }
  static bool HasKey(int pitch) { return pitch >= kLowestPitch && pitch <= kHighestPitch; }

  // The strike point on the key's top at rest, in K, m. The rule set (deterministic):
  //  black key: on the centre line, 15 mm behind its front end for fingers 2–4, 10 mm for the
  //    shorter thumb and little finger (anatomy.md: 10–20 mm);
  //  white key, no black key near (see StrikeContext): on the front part's centre line, 30 mm
  //    behind the front edge for fingers 2–4, 25 mm for 5, 20 mm for the thumb; in a chord of
  //    three notes or more spanning an octave (stretch_semitones), 5 mm for the thumb and 30 mm
  //    for 5;
  //  white key among black keys: fingers 2–5 on the back part's centre line, 12 mm behind the
  //    black keys' front ends (the hand reaches in), when that back part is at least
  //    finger_width_m + 2 gaps wide (always with the default 0) and the hand is not stretched
  //    (its notes around this one span less than stretch_semitones); a finger wider than that
  //    (with 16 mm, every key but A0 and C8) cannot go down between the black keys without
  //    pressing them with its sides, and a stretched hand's extended finger lies across them:
  //    both strike the front part's centre line 10 mm in front of the black keys' front ends
  //    (and at least 30 mm behind the front edge); the thumb stays on the front part, 45 mm
  //    behind the front edge, just in front of the black keys.
  Eigen::Vector3d StrikePoint(int pitch, const StrikeContext& context) const;

  // The point p_K (on the key's top at rest) once the key is pressed by a fraction 0..1 of its
  // full dip, rotated about the hinge: a point at distance d from the hinge moves down by
  // d·sin(angle) (so exactly dip_m at the front edge and proportionally less further back) and
  // toward the hinge by d·(1 − cos(angle)). m, in K.
  Eigen::Vector3d PressedPoint(int pitch, const Eigen::Vector3d& p_K, double fraction = 1) const;
  // y of the pressed strike point: y_key of the key-frame planner, m.
  double PressedHeight(int pitch, const StrikeContext& context) const {
    return PressedPoint(pitch, StrikePoint(pitch, context)).y();
  }

 private:
  KeyboardOptions options_;
  std::array<Key, kNumKeys> keys_;
};

// A shared layout with the default options.
const Keyboard& DefaultKeyboard();

}  // namespace ph::solver
