// Tests of the rig: bone poses, segments and skinning transforms against the kinematics.
#include "scene/skeleton.h"

#include <gtest/gtest.h>

namespace ph::scene {
namespace {

TEST(Skeleton, SkinningTransformsAreIdentityAtRest) {
  const solver::ArmModel model(solver::ArmModelOptions{}, solver::Side::kRight);
  const BonePoses rest = ComputeBonePoses(model, RestPose(model));
  const BonePoses t = ComputeSkinningTransforms(rest, rest);
  for (const Eigen::Isometry3d& x : t)
    EXPECT_LT((x.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST(Skeleton, SkinningTransformsCarryBodyPointsWithTheirJoint) {
  for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
    const solver::ArmModel model(solver::ArmModelOptions{}, side);
    const solver::JointVector q_rest = RestPose(model);
    solver::JointVector q = q_rest;
    for (int j = 0; j < solver::kNumJoints; ++j)
      q[j] = 0.5 * (model.lower()[j] + model.upper()[j]);
    solver::ArmData rest_data, posed_data;
    solver::ForwardKinematics(model, q_rest, &rest_data);
    solver::ForwardKinematics(model, q, &posed_data);
    const BonePoses t =
        ComputeSkinningTransforms(ComputeBonePoses(model, q_rest), ComputeBonePoses(model, q));
    for (int p = 0; p < solver::kNumPoints; ++p) {
      const int joint = model.point(p).joint;
      EXPECT_LT((t[joint] * rest_data.p_KP[p] - posed_data.p_KP[p]).norm(), 1e-12) << p;
    }
    EXPECT_LT((t[kBaseBone].matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  }
}

TEST(Skeleton, SegmentsFollowTheLimb) {
  const solver::ArmModelOptions o;
  const solver::ArmModel model(o, solver::Side::kRight);
  const solver::JointVector q = RestPose(model);
  const auto s = ComputeBoneSegments(model, q);
  const double hl = o.hand_length_mm * 1e-3;
  // Upper arm: all three shoulder DOF carry the shoulder → elbow segment.
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR((s[j].tail - s[j].head).norm(), o.upper_arm_ratio * o.stature_m, 1e-12);
    EXPECT_EQ(s[j].carrier, 2);
  }
  // Forearm: elbow flexion and pronation share elbow → wrist.
  EXPECT_NEAR((s[3].tail - s[3].head).norm(), o.forearm_ratio * o.stature_m, 1e-12);
  EXPECT_EQ(s[3].carrier, 4);
  // Distal phalanges end at the fingertip; the middle finger's pad lies behind its end.
  EXPECT_NEAR((s[18].tail - s[18].head).norm(), o.fingers[1].distal_ratio * hl, 1e-12);
  EXPECT_NEAR((s[10].tail - s[10].head).norm(), o.thumb.distal_ratio * hl, 1e-12);
  solver::ArmData data;
  solver::ForwardKinematics(model, q, &data);
  EXPECT_LT((FingertipEnd(model, data, 3) - s[18].tail).norm(), 1e-12);
  // The wrist's segment runs to the middle finger's MCP.
  EXPECT_LT((s[6].tail - data.p_KJ[15]).norm(), 1e-12);
  EXPECT_EQ(s[5].carrier, 6);
  EXPECT_EQ(s[11].carrier, 12);
}

}  // namespace
}  // namespace ph::scene
