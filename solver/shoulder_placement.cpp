// Shoulder joint centres of a seated pianist in the keyboard frame K.
#include "solver/shoulder_placement.h"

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

}  // namespace ph::solver
