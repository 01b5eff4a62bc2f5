// Forward kinematics down the joint tree and the geometric Jacobian of body points.
#include "solver/kinematics.h"

#include <Eigen/Geometry>

#include <bit>
#include <cmath>

#include "core/check.h"

namespace ph::solver {

void ForwardKinematics(const ArmModel& model, const JointVector& q, ArmData* data) {
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint& joint = model.joint(i);
    // Parents precede children in the table, so one pass suffices.
    const Eigen::Matrix3d& R_KP = joint.parent < 0 ? model.R_KB() : data->R_KJ[joint.parent];
    const Eigen::Vector3d& p_KP = joint.parent < 0 ? model.p_KS() : data->p_KJ[joint.parent];
    Eigen::Matrix3d& R_KJ = data->R_KJ[i];
    if (joint.R_PJ_is_identity) {
      R_KJ = R_KP;
    } else {
      R_KJ.noalias() = R_KP * joint.R_PJ;
    }
    data->p_KJ[i] = p_KP + R_KP * joint.p_PJ;
    // The axis is ±e_k of the joint frame, and the rotation about it mixes the other two
    // columns: e_a -> c e_a + s e_b, e_b -> −s e_a + c e_b with (k, a, b) cyclic.
    const int k = joint.axis_index;
    const int a = (k + 1) % 3;
    const int b = (k + 2) % 3;
    data->axis_K[i] = joint.axis_sign * R_KJ.col(k);
    const double s = joint.axis_sign * std::sin(q[i]);
    const double c = std::cos(q[i]);
    const Eigen::Vector3d col_a = R_KJ.col(a);
    const Eigen::Vector3d col_b = R_KJ.col(b);
    R_KJ.col(a) = c * col_a + s * col_b;
    R_KJ.col(b) = c * col_b - s * col_a;
  }
  for (int k = 0; k < kNumPoints; ++k) {
    const BodyPoint& point = model.point(k);
    data->p_KP[k] = data->p_KJ[point.joint] + data->R_KJ[point.joint] * point.p_JP;
  }
}

void ComputePointJacobian(const ArmModel& model, const ArmData& data, int point,
                          Eigen::Ref<Eigen::Matrix<double, 3, kNumJoints>> J_KP) {
  PH_CHECK(point >= 0 && point < kNumPoints);
  const std::uint32_t chain = model.point(point).chain;
  const Eigen::Vector3d& p = data.p_KP[point];
  // A revolute joint moves the point at a × (p − o); joints off its chain do not move it.
  J_KP.setZero();
  for (std::uint32_t bits = chain; bits != 0; bits &= bits - 1) {
    const int j = std::countr_zero(bits);
    J_KP.col(j) = data.axis_K[j].cross(p - data.p_KJ[j]);
  }
}

void ComputeStackedJacobian(const ArmModel& model, const ArmData& data, const int* points,
                            int count, StackedJacobian* J) {
  PH_CHECK(count >= 0 && count <= kNumPoints);
  J->setZero(3 * count, kNumJoints);
  for (int i = 0; i < count; ++i) {
    PH_CHECK(points[i] >= 0 && points[i] < kNumPoints);
    const Eigen::Vector3d& p = data.p_KP[points[i]];
    for (std::uint32_t bits = model.point(points[i]).chain; bits != 0; bits &= bits - 1) {
      const int j = std::countr_zero(bits);
      J->block<3, 1>(3 * i, j) = data.axis_K[j].cross(p - data.p_KJ[j]);
    }
  }
}

PointJacobian WristJacobian(const ArmModel& model, const ArmData& data) {
  PointJacobian J_KW;
  ComputePointJacobian(model, data, kWristPoint, J_KW);
  return J_KW;
}

}  // namespace ph::solver
