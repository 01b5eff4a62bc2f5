// A motion sampled at frame times: both arms' joint angles and fingertip pads and the keys'
// depressions, and the flat CSV table of them that `motion --csv` and `export --csv` write.
#pragma once

#include <Eigen/Core>

#include <array>
#include <ostream>
#include <vector>

#include "solver/arm_model.h"
#include "solver/keyboard.h"
#include "solver/kinematics.h"
#include "solver/motion.h"

namespace ph::apps {

// One sampled frame: q (rad) and the fingertip pads (K, m) per arm (left, right), and the 88
// depressions (0..1 of the full dip, index pitch − 21).
struct MotionFrame {
  double t_s = 0;
  std::array<solver::JointVector, 2> q;
  std::array<std::array<Eigen::Vector3d, solver::kNumFingers>, 2> pads;
  std::array<double, solver::kNumKeys> keys{};
};

// The frame at t (s); `data` is scratch space for the forward kinematics.
MotionFrame SampleMotionFrame(const solver::Motion& motion, const solver::ArmModel& left,
                              const solver::ArmModel& right, const solver::Keyboard& keyboard,
                              double t_s, solver::ArmData* data);

enum class AngleUnit { kRadians, kDegrees };

// One row a frame: t_s, per arm the 27 joints (in `unit`, named `_rad` or `_deg`) and the five
// pads (m), then the 88 keys; %.7g.
void WriteMotionFramesCsv(std::ostream& out, const std::vector<MotionFrame>& frames,
                          AngleUnit unit);

}  // namespace ph::apps
