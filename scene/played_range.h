// The range of keys an arm's motion plays, which the camera presets frame.
#pragma once

#include <array>

#include "solver/arm_model.h"
#include "solver/keyboard.h"
#include "solver/motion.h"

namespace ph::scene {

// The lowest and highest white-key pitch nearest to any fingertip pad of `model`'s key poses in
// `motion` (the arm's track of its side).
std::array<int, 2> PlayedPitchRange(const solver::Motion& motion, const solver::ArmModel& model,
                                    const solver::Keyboard& keyboard);

// The union of two ranges.
inline std::array<int, 2> Union(const std::array<int, 2>& a, const std::array<int, 2>& b) {
  return {a[0] < b[0] ? a[0] : b[0], a[1] > b[1] ? a[1] : b[1]};
}

}  // namespace ph::scene
