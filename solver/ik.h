// Key-pose inverse kinematics, the paper's four ways (Eq. (3), (4), (7)–(9)), within joint limits.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>

#include "solver/arm_model.h"
#include "solver/kinematics.h"

namespace ph::solver {

// DESIGN.md's table: A..D.
enum class IkMethod {
  kSimple,         // A: k = 0, W = I, Eq. (3)
  kWeighted,       // B: k = 0, J_w⁺ with the model's diagonal W, Eq. (4)
  kPrior,          // C: W = I, k minimising the prior energy, Eq. (7)–(9)
  kWeightedPrior,  // D: both; equals C when W = I
};

// "simple", "weighted", "prior", "weighted-prior"; ParseIkMethod throws ph::Error otherwise.
std::string ToString(IkMethod method);
IkMethod ParseIkMethod(const std::string& name);

// The diagonal of the method's metric D (rad², per joint): the steps of the method are the
// least change of q measured by D⁻¹ (I for A, W⁻¹ for B, Σ² for C, Σ²W⁻¹ for D).
JointVector IkMethodMetric(const ArmModel& model, IkMethod method);

struct IkOptions {
  IkMethod method = IkMethod::kPrior;
  double tolerance_m = 0.05e-3;  // largest fingertip distance counted as reached
  int max_iterations = 200;
  // C and D: the null-space (prior) step must also fall below this, rad (largest joint).
  double step_tolerance_rad = 1e-5;
  // Damped least squares: lambda² = (damping · min(1, residual / damping_length_m))² · mean
  // diagonal of J D Jᵀ, so the step stays finite at singular poses and exact at the solution.
  double damping = 1e-2;
  double damping_length_m = 0.01;
  double max_step_rad = 0.3;  // largest joint change per Newton step
  // Stop as unreachable after this many iterations without a 0.1 % better residual.
  int stall_iterations = 12;
};

// A finger's three knuckles whose height the IK can bound: 0 the MCP joint centre (the head of
// its metacarpal; the thumb's CMC), 1 the PIP's, 2 the DIP's (the thumb's MCP and IP). The joint
// frame that carries knuckle k of finger f (1..5).
inline constexpr int kKnucklesPerFinger = 3;
constexpr int KnuckleJoint(int finger, int k) {
  return FingerFirstJoint(finger) + 1 + k;
}

// A linear inequality on a point p of K: n · p ≥ c (n dimensionless, c m). A height bound is
// n = (0, 1, 0); a floor that slopes (the keys' edges within the skin's radius) tilts n.
struct HalfSpace {
  Eigen::Vector3d n = Eigen::Vector3d::UnitY();
  double c = 0.0;
};

// Fingertip targets in K for any subset of fingers 1..5 (index 0..4), and optionally the wrist.
// y_KF_min bounds a pad's height only (y in K, m, pad above the key tops): an inequality, a
// one-row constraint active while the pad is below it, the pad's x and z left free. It is
// ignored for a finger that also has a point target. knuckle_floor bounds a knuckle the same
// way (the joint centre KnuckleJoint(f + 1, k), one row n · J active while n · p < c): the
// finger's shape, held above the keys beside the one its pad plays (key_poses.h,
// KeyPoseOptions::finger_shape).
struct KeyPoseTargets {
  std::array<std::optional<Eigen::Vector3d>, kNumFingers> p_KF;  // m
  std::optional<Eigen::Vector3d> p_KW;                           // m
  std::array<std::optional<double>, kNumFingers> y_KF_min;       // m
  std::array<std::array<std::optional<HalfSpace>, kKnucklesPerFinger>, kNumFingers> knuckle_floor;
};

enum class IkStatus {
  kConverged,    // every target within tolerance_m, q within limits
  kUnreachable,  // no pose within limits reaches; q is the best found, residual its error
};

struct IkResult {
  JointVector q;  // rad, always within the model's limits and finite
  IkStatus status = IkStatus::kUnreachable;
  int iterations = 0;
  // Largest distance of a constrained point from its target, or of a pad below its height bound.
  double residual_m = 0.0;
};

// The constrained points of one solve: the pads and the wrist (0..kNumPoints − 1), then the
// knuckles (kNumPoints + kKnucklesPerFinger f + k), three rows each.
inline constexpr int kIkMaxPoints = kNumPoints + kKnucklesPerFinger * kNumFingers;
inline constexpr int kIkMaxRows = 3 * kIkMaxPoints;
using IkJacobian = Eigen::Matrix<double, Eigen::Dynamic, kNumJoints, 0, kIkMaxRows, kNumJoints>;
using IkVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kIkMaxRows, 1>;

// The scratch space of one solve; allocate once and reuse (the solve allocates nothing).
struct IkWorkspace {
  ArmData data;
  IkJacobian J;
  IkVector e;
  // The constrained points of this iteration: the point targets, then the active height bounds
  // and knuckle floors (one row each: n · J in the y row, the x and z rows of J and e zeroed;
  // targets[i].y() holds c).
  std::array<int, kIkMaxPoints> points;
  std::array<Eigen::Vector3d, kIkMaxPoints> targets;
  std::array<bool, kIkMaxPoints> height_only;
  std::array<Eigen::Vector3d, kIkMaxPoints> normal;
};

// Solves for q from the start pose q0 (the previous key pose in a motion; clamped into the
// limits). Deterministic. Throws ph::Error for NaN or absurd targets (farther than twice the
// arm's reach from the shoulder) and for a non-finite q0.
IkResult SolveKeyPose(const ArmModel& model, const KeyPoseTargets& targets, const JointVector& q0,
                      const IkOptions& options, IkWorkspace* workspace);
IkResult SolveKeyPose(const ArmModel& model, const KeyPoseTargets& targets, const JointVector& q0,
                      const IkOptions& options);

}  // namespace ph::solver
