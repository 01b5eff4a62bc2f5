// Where a seated pianist's shoulders are in the keyboard frame K (anatomy.md §2.4).
#pragma once

#include <Eigen/Core>

namespace ph::solver {

enum class Side;

// A pianist seated square to the keyboard, centred on middle C. Heights are from the floor.
struct ShoulderPlacementOptions {
  // x of the body midline in K: the centre of middle C, the 24th white key from A0 at a
  // 23.5 mm white-key pitch (23.5 × 23.5 mm).
  double centre_x_m = 0.55225;
  // Horizontal distance from the front edge of the keys to the shoulder joint centres (the
  // bench distance; anatomy.md: 0.35–0.45 m).
  double bench_distance_m = 0.40;
  double bench_height_m = 0.51;                 // seat top above the floor (about 20 in)
  double keyboard_height_m = 0.74;              // white-key top above the floor (28–30 in)
  double seated_shoulder_height_ratio = 0.343;  // shoulder above the seat, of stature (0.6 m)
  double shoulder_half_breadth_ratio = 0.115;   // shoulder centre from midline, of stature
};

// p_KS: the shoulder joint centre of one side in K, m.
Eigen::Vector3d ShoulderPosition(const ShoulderPlacementOptions& options, double stature_m,
                                 Side side);

// A seated pianist leans and shifts the trunk toward a hand's far keys (an extension of the
// paper, whose shoulders are fixed): a hand whose keys lie farther sideways from its shoulder than
// these reaches moves its shoulder along x by the excess, for the whole piece (the shoulder stays
// fixed while it plays), at most max_shift_m. Measured along x in K, m.
struct ShoulderShiftOptions {
  // Toward the body's midline and past it (the left hand in the treble): the arm crosses the
  // body, the shoulder's adduction limits it.
  double cross_reach_m = 0.36;
  // Away from the midline (abduction, the elbow out): farther.
  double outward_reach_m = 0.50;
  double max_shift_m = 0.10;
};

// The shift along x of K (m, toward the treble positive) of `side`'s shoulder, at x
// `shoulder_x_m`, for a hand that plays keys whose centres span [lowest_x_m, highest_x_m]: toward
// the keys beyond their reach as far as those at the other end stay within theirs; 0 when both
// ends are within reach or both beyond.
double ShoulderShiftX(double shoulder_x_m, double lowest_x_m, double highest_x_m, Side side,
                      const ShoulderShiftOptions& options = {});

}  // namespace ph::solver
