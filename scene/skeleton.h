// The rig of one arm for skinning: the bones (the model's joint frames plus the fixed shoulder
// base), the rest pose the meshes are modelled in, and the bone poses skinning applies.
#pragma once

#include <Eigen/Geometry>

#include <array>

#include "solver/arm_model.h"
#include "solver/kinematics.h"

namespace ph::scene {

// Bones 0..26 are the joint frames of solver::ArmModel (after each joint's rotation, as
// ForwardKinematics reports them); bone 27 is the shoulder base frame B, which never moves
// (the sleeve's top and anything fixed to the torso hang on it).
inline constexpr int kNumBones = solver::kNumJoints + 1;
inline constexpr int kBaseBone = solver::kNumJoints;

// The pose the meshes are modelled and bound in: the model's prior rest pose q_b (a relaxed
// hand above the keys with slightly flexed fingers, the elbow bent), rad.
solver::JointVector RestPose(const solver::ArmModel& model);

// X_KJ of every bone at q, in K (m): the joint frames, then B.
using BonePoses = std::array<Eigen::Isometry3d, kNumBones>;
BonePoses ComputeBonePoses(const solver::ArmModel& model, const solver::JointVector& q);

// The segment a bone's frame carries at q, in K (m): from its origin to the origin of the next
// joint along the limb (its first child with a non-zero offset; the middle finger's MCP for the
// wrist, whose children fan out), or to the fingertip (the end of the distal phalanx) for the
// last joint of a digit. Joints that share their origin with the next one (the first two
// shoulder DOF, wrist flexion, MCP abduction) have the same segment as that next joint, so the
// skin of a segment can blend between all the frames stacked at its origin (the forearm's
// twist blends elbow flexion, bone 3, into pronation, bone 4). `carrier` is the last joint of
// such a stack: the frame that moves the segment rigidly. The base bone has a zero segment at
// the shoulder.
struct BoneSegment {
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
  Eigen::Vector3d tail = Eigen::Vector3d::Zero();
  int carrier = 0;
};
std::array<BoneSegment, kNumBones> ComputeBoneSegments(const solver::ArmModel& model,
                                                       const solver::JointVector& q);

// The fingertip (the distal phalanx's end on its bone axis) of finger 1..5 at q, in K (m).
Eigen::Vector3d FingertipEnd(const solver::ArmModel& model, const solver::ArmData& data,
                             int finger);

// The skinning transform of every bone: X_KJ(q) · X_KJ(q_rest)⁻¹, mapping rest-pose points in K
// to posed points in K.
BonePoses ComputeSkinningTransforms(const BonePoses& rest, const BonePoses& posed);

}  // namespace ph::scene
