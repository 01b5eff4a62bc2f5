// The rig of one arm: rest pose, bone poses and bone segments from the arm model's kinematics.
#include "scene/skeleton.h"

#include "core/check.h"

namespace ph::scene {
namespace {

// Length of the distal phalanx of finger 1..5 (DIP or thumb IP to the tip), m.
double DistalLength(const solver::ArmModel& model, int finger) {
  const solver::ArmModelOptions& o = model.options();
  const double hl = o.hand_length_mm * 1e-3;
  return finger == 1 ? o.thumb.distal_ratio * hl : o.fingers[finger - 2].distal_ratio * hl;
}

// The last joint of each digit: thumb IP and the four DIPs.
int DigitEnd(int finger) {
  return solver::FingerFirstJoint(finger) + 3;
}

}  // namespace

solver::JointVector RestPose(const solver::ArmModel& model) {
  return model.q_b();
}

BonePoses ComputeBonePoses(const solver::ArmModel& model, const solver::JointVector& q) {
  solver::ArmData data;
  solver::ForwardKinematics(model, q, &data);
  BonePoses poses;
  for (int j = 0; j < solver::kNumJoints; ++j) {
    poses[j].linear() = data.R_KJ[j];
    poses[j].translation() = data.p_KJ[j];
    poses[j].makeAffine();
  }
  poses[kBaseBone].linear() = model.R_KB();
  poses[kBaseBone].translation() = model.p_KS();
  poses[kBaseBone].makeAffine();
  return poses;
}

Eigen::Vector3d FingertipEnd(const solver::ArmModel& model, const solver::ArmData& data,
                             int finger) {
  PH_CHECK(finger >= 1 && finger <= 5);
  const int j = DigitEnd(finger);
  // The left arm's local frames are mirrored through local Y only, so X stays distal.
  return data.p_KJ[j] + data.R_KJ[j] * Eigen::Vector3d(DistalLength(model, finger), 0, 0);
}

std::array<BoneSegment, kNumBones> ComputeBoneSegments(const solver::ArmModel& model,
                                                       const solver::JointVector& q) {
  solver::ArmData data;
  solver::ForwardKinematics(model, q, &data);
  std::array<BoneSegment, kNumBones> segments;
  // The next joint along the limb from joint j, or -1 at the end of a digit.
  auto next = [&](int j) {
    if (j == solver::kWristDeviation) return solver::FingerFirstJoint(3);
    for (int c = j + 1; c < solver::kNumJoints; ++c) {
      if (model.joint(c).parent == j) return c;
    }
    return -1;
  };
  // Walk from the end of each stack back: a joint whose next joint sits at its own origin
  // shares that joint's segment.
  for (int j = solver::kNumJoints - 1; j >= 0; --j) {
    BoneSegment& s = segments[j];
    s.head = data.p_KJ[j];
    s.carrier = j;
    const int c = next(j);
    if (c < 0) {
      int finger = 1;
      while (DigitEnd(finger) != j)
        ++finger;
      s.tail = FingertipEnd(model, data, finger);
    } else if (model.joint(c).p_PJ.isZero() && j != solver::kWristDeviation) {
      s.tail = segments[c].tail;
      s.carrier = segments[c].carrier;
    } else {
      s.tail = data.p_KJ[c];
    }
  }
  segments[kBaseBone].head = segments[kBaseBone].tail = model.p_KS();
  segments[kBaseBone].carrier = kBaseBone;
  return segments;
}

BonePoses ComputeSkinningTransforms(const BonePoses& rest, const BonePoses& posed) {
  BonePoses out;
  for (int b = 0; b < kNumBones; ++b)
    out[b] = posed[b] * rest[b].inverse(Eigen::Isometry);
  return out;
}

}  // namespace ph::scene
