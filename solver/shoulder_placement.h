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

}  // namespace ph::solver
