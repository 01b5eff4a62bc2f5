// Forward kinematics and analytic Jacobians of an ArmModel, into a workspace allocated once.
#pragma once

#include <Eigen/Core>

#include <array>

#include "solver/arm_model.h"

namespace ph::solver {

// Up to the five fingertip pads and the wrist, three rows each: 18 × 27 at most, on the stack.
inline constexpr int kMaxRows = 3 * kNumPoints;
using PointJacobian = Eigen::Matrix<double, 3, kNumJoints>;
using StackedJacobian = Eigen::Matrix<double, Eigen::Dynamic, kNumJoints, 0, kMaxRows, kNumJoints>;
using StackedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

// The Data of the Model/Data split: everything ForwardKinematics computes for one q.
struct ArmData {
  // Pose of each joint frame in K after its rotation (R_KJ, p_KJ, m), and its axis in K.
  std::array<Eigen::Matrix3d, kNumJoints> R_KJ;
  std::array<Eigen::Vector3d, kNumJoints> p_KJ;
  std::array<Eigen::Vector3d, kNumJoints> axis_K;
  // p_KF1..p_KF5 (fingertip pads) and p_KW (wrist centre), m.
  std::array<Eigen::Vector3d, kNumPoints> p_KP;
};

// Fills `data` for joint angles q (rad). Allocates nothing.
void ForwardKinematics(const ArmModel& model, const JointVector& q, ArmData* data);

// J_KP = ∂p_KP/∂q (m/rad) of body point `point` (0..4 fingertip pads, kWristPoint), from the
// data of the last ForwardKinematics.
void ComputePointJacobian(const ArmModel& model, const ArmData& data, int point,
                          Eigen::Ref<Eigen::Matrix<double, 3, kNumJoints>> J_KP);

// The stacked Jacobian of `count` points (rows 3i..3i+2 for points[i]).
void ComputeStackedJacobian(const ArmModel& model, const ArmData& data, const int* points,
                            int count, StackedJacobian* J);

// Convenience: J_KW, the wrist-centre Jacobian (the later wrist constraints use it).
PointJacobian WristJacobian(const ArmModel& model, const ArmData& data);

}  // namespace ph::solver
