// Shoulder joint centres of a seated pianist in the keyboard frame K.
#include "solver/shoulder_placement.h"

#include <algorithm>

#include "solver/arm_model.h"

namespace ph::solver {

Eigen::Vector3d ShoulderPosition(const ShoulderPlacementOptions& options, double stature_m,
                                 Side side) {
  // K: x toward the treble, y up from the white-key tops, z toward the player.
  const double half_breadth = options.shoulder_half_breadth_ratio * stature_m;
  const double x = options.centre_x_m + (side == Side::kRight ? half_breadth : -half_breadth);
  const double y = options.bench_height_m + options.seated_shoulder_height_ratio * stature_m -
                   options.keyboard_height_m;
  return {x, y, options.bench_distance_m};
}

double ShoulderShiftX(double shoulder_x_m, double lowest_x_m, double highest_x_m, Side side,
                      const ShoulderShiftOptions& options) {
  // Mirror the left side: `in` is the distance toward the midline, `out` away from it.
  const bool left = side == Side::kLeft;
  const double in = left ? highest_x_m - shoulder_x_m : shoulder_x_m - lowest_x_m;
  const double out = left ? shoulder_x_m - lowest_x_m : highest_x_m - shoulder_x_m;
  const double in_excess = in - options.cross_reach_m, out_excess = out - options.outward_reach_m;
  // Toward the far keys by their excess, as far as the keys at the other end stay in reach.
  double shift = 0.0;
  if (in_excess > 0) {
    shift = std::min(in_excess, std::max(0.0, -out_excess));
  } else if (out_excess > 0) {
    shift = -std::min(out_excess, -in_excess);
  }
  shift = std::clamp(shift, -options.max_shift_m, options.max_shift_m);
  return left ? shift : -shift;
}

}  // namespace ph::solver
