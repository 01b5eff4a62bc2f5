// Tests of the arm-hand model: joint table, hand-computed forward kinematics, mirroring, scaling.
#include "solver/arm_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"
#include "solver/kinematics.h"

namespace ph::solver {
namespace {

constexpr double kPi = std::numbers::pi;

// The default options with a straight, unfanned, unarched hand, so positions are easy by hand.
ArmModelOptions FlatHandOptions() {
  ArmModelOptions options;
  for (FingerGeometry& f : options.fingers) {
    f.fan_deg = 0.0;
    f.rest_spread_deg = 0.0;
    f.arch_deg = 0.0;
  }
  return options;
}

struct Lengths {
  double upper_arm, forearm, finger, depth;  // m; finger: wrist -> middle pad along the hand
};

Lengths MiddleFingerLengths(const ArmModelOptions& o) {
  const double hl = o.hand_length_mm * 1e-3;
  const FingerGeometry& m = o.fingers[1];
  return {o.upper_arm_ratio * o.stature_m, o.forearm_ratio * o.stature_m,
          hl * (m.metacarpal_ratio + m.proximal_ratio + m.middle_ratio +
                m.distal_ratio * (1.0 - o.pad_back_ratio)),
          hl * o.pad_depth_ratio};
}

JointVector RandomPose(const ArmModel& model, std::mt19937* rng) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    q[j] = std::uniform_real_distribution<double>(model.lower()[j], model.upper()[j])(*rng);
  }
  return q;
}

TEST(ArmModel, JointTableHas27NamedJointsInDesignOrder) {
  EXPECT_EQ(JointIndex("shoulder_flexion"), 0);
  EXPECT_EQ(JointIndex("elbow_flexion"), kElbowFlexion);
  EXPECT_EQ(JointIndex("thumb_cmc_flexion"), FingerFirstJoint(1));
  EXPECT_EQ(JointIndex("index_mcp_abduction"), FingerFirstJoint(2));
  EXPECT_EQ(JointIndex("little_dip_flexion"), kNumJoints - 1);
  EXPECT_EQ(JointIndex("no_such_joint"), -1);
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(model.joint(j).name, kJointNames[j]);
    EXPECT_LT(model.joint(j).parent, j);  // parents first: FK is one pass
    EXPECT_NEAR(model.joint(j).axis_J.norm(), 1.0, 1e-15);
    EXPECT_LE(model.lower()[j], model.q_b()[j]);
    EXPECT_GE(model.upper()[j], model.q_b()[j]);
  }
  EXPECT_NEAR(model.upper()[kElbowFlexion], 145.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(model.sigma_squared()[kElbowFlexion], std::pow(6.0 * kPi / 180.0, 2), 1e-15);
}

TEST(ArmModel, ShouldersOfASeatedPianistAtMiddleC) {
  const ArmModelOptions o;
  const ArmModel right(o, Side::kRight);
  const ArmModel left(o, Side::kLeft);
  const double y = 0.51 + 0.343 * 1.75 - 0.74;  // seat + seated shoulder height − keyboard
  EXPECT_NEAR(right.p_KS().x(), 0.55225 + 0.115 * 1.75, 1e-12);
  EXPECT_NEAR(left.p_KS().x(), 0.55225 - 0.115 * 1.75, 1e-12);
  EXPECT_NEAR(right.p_KS().y(), y, 1e-12);
  EXPECT_NEAR(right.p_KS().z(), 0.40, 1e-12);
  EXPECT_EQ(left.p_KS().y(), right.p_KS().y());
}

TEST(ArmModel, ZeroPoseHangsTheArmStraightDown) {
  const ArmModelOptions o = FlatHandOptions();
  const Lengths l = MiddleFingerLengths(o);
  for (Side side : {Side::kRight, Side::kLeft}) {
    const ArmModel model(o, side);
    ArmData data;
    ForwardKinematics(model, JointVector::Zero(), &data);
    const Eigen::Vector3d s = model.p_KS();
    EXPECT_LT((data.p_KJ[kElbowFlexion] - (s + Eigen::Vector3d(0, -l.upper_arm, 0))).norm(), 1e-12);
    const Eigen::Vector3d wrist = s + Eigen::Vector3d(0, -l.upper_arm - l.forearm, 0);
    EXPECT_LT((data.p_KP[kWristPoint] - wrist).norm(), 1e-12);
    // Palm faces the body midline: the pad sits medially of the bone axis.
    const double medial = side == Side::kRight ? -l.depth : l.depth;
    const Eigen::Vector3d pad = wrist + Eigen::Vector3d(medial, -l.finger, 0);
    EXPECT_LT((data.p_KP[2] - pad).norm(), 1e-12) << data.p_KP[2].transpose();
  }
}

TEST(ArmModel, HandComputedPoses) {
  const ArmModelOptions o = FlatHandOptions();
  const Lengths l = MiddleFingerLengths(o);
  const ArmModel model(o, Side::kRight);
  const Eigen::Vector3d s = model.p_KS();
  ArmData data;

  // Shoulder flexed 90°: the straight arm points forward, away from the player (−z).
  JointVector q = JointVector::Zero();
  q[kShoulderFlexion] = kPi / 2;
  ForwardKinematics(model, q, &data);
  EXPECT_LT((data.p_KJ[kElbowFlexion] - (s + Eigen::Vector3d(0, 0, -l.upper_arm))).norm(), 1e-12);

  // Elbow 90° and pronation 90°: forearm forward, palm down, pad below the bone axis.
  q.setZero();
  q[kElbowFlexion] = kPi / 2;
  q[kForearmPronation] = kPi / 2;
  ForwardKinematics(model, q, &data);
  const Eigen::Vector3d wrist = s + Eigen::Vector3d(0, -l.upper_arm, -l.forearm);
  EXPECT_LT((data.p_KP[kWristPoint] - wrist).norm(), 1e-12);
  EXPECT_LT((data.p_KP[2] - (wrist + Eigen::Vector3d(0, -l.depth, -l.finger))).norm(), 1e-12);

  // And the wrist flexed 90°: the hand hangs down, the pad faces the player's side (+z).
  q[kWristFlexion] = kPi / 2;
  ForwardKinematics(model, q, &data);
  EXPECT_LT((data.p_KP[2] - (wrist + Eigen::Vector3d(0, -l.finger, l.depth))).norm(), 1e-12);

  // Thumb side: with the forearm neutral (no pronation) the radial side is up, so the index
  // MCP, 0.251 hand breadths radial of the middle one, is above it.
  q.setZero();
  q[kElbowFlexion] = kPi / 2;
  ForwardKinematics(model, q, &data);
  const double hb = o.hand_breadth_ratio * o.hand_length_mm * 1e-3;
  const Eigen::Vector3d index_mcp = data.p_KJ[FingerFirstJoint(2)];
  const Eigen::Vector3d middle_mcp = data.p_KJ[FingerFirstJoint(3)];
  EXPECT_NEAR(index_mcp.y() - middle_mcp.y(), 0.251 * hb, 1e-12);
}

TEST(ArmModel, LeftArmMirrorsTheRight) {
  const ArmModelOptions o;
  const ArmModel right(o, Side::kRight);
  const ArmModel left(o, Side::kLeft);
  const double centre = o.placement.centre_x_m;
  std::mt19937 rng(7);
  ArmData dr, dl;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = RandomPose(right, &rng);
    ForwardKinematics(right, q, &dr);
    ForwardKinematics(left, q, &dl);
    for (int k = 0; k < kNumPoints; ++k) {
      const Eigen::Vector3d mirrored(2 * centre - dr.p_KP[k].x(), dr.p_KP[k].y(), dr.p_KP[k].z());
      EXPECT_LT((dl.p_KP[k] - mirrored).norm(), 1e-12) << "point " << k;
    }
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_EQ(dl.p_KJ[j].y(), dr.p_KJ[j].y());
      EXPECT_EQ(dl.p_KJ[j].z(), dr.p_KJ[j].z());
    }
  }
}

TEST(ArmModel, HandLengthScalesTheHandAndStatureTheArm) {
  ArmModelOptions small;
  small.hand_length_mm = 160.0;
  ArmModelOptions large;
  large.hand_length_mm = 200.0;
  large.stature_m = 2.0;
  const ArmModel a(small, Side::kRight);
  const ArmModel b(large, Side::kRight);
  for (int j = kThumbFirstJoint; j < kNumJoints; ++j) {
    EXPECT_NEAR(b.joint(j).p_PJ.norm(), a.joint(j).p_PJ.norm() * 200.0 / 160.0, 1e-12);
  }
  EXPECT_NEAR(b.joint(kElbowFlexion).p_PJ.norm(), 0.186 * 2.0, 1e-12);
  EXPECT_NEAR(a.joint(kElbowFlexion).p_PJ.norm(), 0.186 * 1.75, 1e-12);
  for (int k = 0; k < kNumFingers; ++k) {
    EXPECT_NEAR(b.point(k).p_JP.norm(), a.point(k).p_JP.norm() * 200.0 / 160.0, 1e-12);
  }
}

TEST(ArmModel, IdentityCovarianceIsThePapersExperiment) {
  ArmModelOptions o;
  o.prior_covariance = PriorCovariance::kIdentity;
  const ArmModel model(o, Side::kRight);
  EXPECT_EQ(model.sigma_squared(), JointVector::Ones());
  JointVector q = model.q_b();
  q[0] += 0.5;
  q[20] -= 0.25;
  EXPECT_NEAR(model.PriorEnergy(q), 0.25 + 0.0625, 1e-15);  // Eq. (7) with Sigma = I
}

TEST(ArmModel, RejectsInconsistentJointParameters) {
  ArmModelOptions o;
  o.joints[kElbowFlexion].lower_deg = 150.0;
  EXPECT_THROW(ArmModel(o, Side::kRight), Error);
  o = ArmModelOptions{};
  o.joints[3].sigma_deg = 0.0;
  EXPECT_THROW(ArmModel(o, Side::kRight), Error);
  o = ArmModelOptions{};
  o.hand_length_mm = -1.0;
  EXPECT_THROW(ArmModel(o, Side::kLeft), Error);
}

}  // namespace
}  // namespace ph::solver
