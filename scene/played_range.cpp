// The keys an arm plays, from forward kinematics of its key poses.
#include "scene/played_range.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

// The white key nearest to x (m, in K), as a pitch.
int NearestWhitePitch(const solver::Keyboard& keyboard, double x) {
  int best = solver::kLowestPitch;
  double best_d = 1e30;
  for (const solver::Key& k : keyboard.keys()) {
    if (k.black) continue;
    const double d = std::abs(k.centre_x - x);
    if (d < best_d) best_d = d, best = k.pitch;
  }
  return best;
}

}  // namespace

std::array<int, 2> PlayedPitchRange(const solver::Motion& motion, const solver::ArmModel& model,
                                    const solver::Keyboard& keyboard) {
  double x_min = 1e30, x_max = -1e30;
  solver::ArmData data;
  for (const solver::JointVector& q : motion.track(model.side()).q) {
    solver::ForwardKinematics(model, q, &data);
    for (int f = 0; f < solver::kNumFingers; ++f) {
      x_min = std::min(x_min, data.p_KP[f].x());
      x_max = std::max(x_max, data.p_KP[f].x());
    }
  }
  PH_CHECK(x_min <= x_max);  // a Motion's tracks are never empty
  return {NearestWhitePitch(keyboard, x_min), NearestWhitePitch(keyboard, x_max)};
}

}  // namespace ph::scene
