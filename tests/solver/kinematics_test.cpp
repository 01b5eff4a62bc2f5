// Analytic Jacobians of fingertip pads and the wrist against central finite differences.
#include "solver/kinematics.h"

#include <gtest/gtest.h>

#include <random>

namespace ph::solver {
namespace {

JointVector RandomPose(const ArmModel& model, std::mt19937* rng) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    q[j] = std::uniform_real_distribution<double>(model.lower()[j], model.upper()[j])(*rng);
  }
  return q;
}

PointJacobian FiniteDifferenceJacobian(const ArmModel& model, const JointVector& q, int point) {
  constexpr double kStep = 1e-6;
  PointJacobian J;
  ArmData plus, minus;
  for (int j = 0; j < kNumJoints; ++j) {
    JointVector qp = q, qm = q;
    qp[j] += kStep;
    qm[j] -= kStep;
    ForwardKinematics(model, qp, &plus);
    ForwardKinematics(model, qm, &minus);
    J.col(j) = (plus.p_KP[point] - minus.p_KP[point]) / (2 * kStep);
  }
  return J;
}

TEST(Kinematics, JacobianMatchesCentralFiniteDifferences) {
  std::mt19937 rng(42);
  for (Side side : {Side::kRight, Side::kLeft}) {
    const ArmModel model(ArmModelOptions{}, side);
    ArmData data;
    for (int trial = 0; trial < 20; ++trial) {
      const JointVector q = RandomPose(model, &rng);
      ForwardKinematics(model, q, &data);
      for (int k = 0; k < kNumPoints; ++k) {
        PointJacobian J;
        ComputePointJacobian(model, data, k, J);
        const PointJacobian fd = FiniteDifferenceJacobian(model, q, k);
        const double relative = (J - fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff();
        EXPECT_LT(relative, 1e-6) << "point " << k << " trial " << trial;
        // Joints off the point's chain do not move it, exactly.
        for (int j = 0; j < kNumJoints; ++j) {
          if (!(model.point(k).chain & (1u << j))) {
            EXPECT_TRUE(J.col(j).isZero(0.0));
          }
        }
      }
    }
  }
}

TEST(Kinematics, WristJacobianDependsOnTheArmOnly) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  std::mt19937 rng(3);
  ArmData data;
  const JointVector q = RandomPose(model, &rng);
  ForwardKinematics(model, q, &data);
  const PointJacobian J_KW = WristJacobian(model, data);
  EXPECT_LT((J_KW - FiniteDifferenceJacobian(model, q, kWristPoint)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_TRUE(J_KW.rightCols(kNumJoints - kWristFlexion).isZero(0.0));
  EXPECT_GT(J_KW.col(kElbowFlexion).norm(), 0.1);
}

TEST(Kinematics, StackedJacobianStacksPointJacobians) {
  const ArmModel model(ArmModelOptions{}, Side::kLeft);
  std::mt19937 rng(5);
  ArmData data;
  ForwardKinematics(model, RandomPose(model, &rng), &data);
  const int points[] = {4, 0, kWristPoint};
  StackedJacobian J;
  ComputeStackedJacobian(model, data, points, 3, &J);
  ASSERT_EQ(J.rows(), 9);
  for (int i = 0; i < 3; ++i) {
    PointJacobian single;
    ComputePointJacobian(model, data, points[i], single);
    EXPECT_EQ(J.middleRows<3>(3 * i), single);
  }
}

}  // namespace
}  // namespace ph::solver
