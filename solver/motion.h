// Motion: both arms' key poses in time, sampled by interpolation, and the keys the pads press.
#pragma once

#include <Eigen/Core>

#include <array>
#include <span>
#include <string>
#include <vector>

#include "solver/arm_model.h"
#include "solver/ik.h"
#include "solver/keyboard.h"

namespace ph::solver {

enum class Interpolation {
  kLinear,  // the paper (§IV): joint angles linear between key poses
  kSmooth,  // monotone cubic Hermite per joint (Fritsch–Carlson): C¹, exact at every key
            // pose, and never beyond its neighbours, so joint limits hold between poses
};

// "linear", "smooth"; ParseInterpolation throws ph::Error otherwise.
std::string ToString(Interpolation interpolation);
Interpolation ParseInterpolation(const std::string& name);

// One arm's key poses, sorted by strictly increasing time (s); q in rad; the IK outcome of each.
struct ArmTrack {
  std::vector<double> time_s;
  std::vector<JointVector> q;
  std::vector<double> residual_m;
  std::vector<IkStatus> status;
};

class Motion {
 public:
  // PH_CHECKs that each track is non-empty, sorted and of consistent sizes.
  Motion(ArmTrack left, ArmTrack right, Interpolation interpolation);

  // q(t) of one arm, rad; constant before the first and after the last key pose.
  JointVector Sample(Side side, double t) const;
  const ArmTrack& track(Side side) const { return side == Side::kLeft ? left_ : right_; }
  Interpolation interpolation() const { return interpolation_; }
  // The span covered by key poses of either arm, s.
  double start_s() const;
  double end_s() const;

  // Unplayable passages and unreachable poses: the motion is still complete (DESIGN.md's
  // value channel).
  std::vector<std::string> warnings;

 private:
  void ComputeTangents(ArmTrack& track, std::vector<JointVector>* tangents) const;

  ArmTrack left_, right_;
  std::vector<JointVector> left_tangents_, right_tangents_;  // dq/dt at each key pose, rad/s
  Interpolation interpolation_;
};

// The depression of `key` caused by one pad at p_K (m, in K): the hinge angle at which the
// key's top surface passes through the pad, as a fraction 0..1 of the key's full travel (the
// inverse of Keyboard::PressedPoint); 0 when the pad is above the top or off the key.
double KeyDepression(const Key& key, const Eigen::Vector3d& p_K);

// Every key's depression 0..1 (index pitch − 21) from all pads (both hands' fingertips): a key
// goes down as far as the deepest pad inside its outline pushes it.
std::array<double, kNumKeys> KeyDepressions(const Keyboard& keyboard,
                                            std::span<const Eigen::Vector3d> pads);

}  // namespace ph::solver
