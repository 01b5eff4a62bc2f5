// Tests of the hand's clearance capsules: their depth in the keys against a brute-force sphere
// sampling, and the step that lifts them out while keeping the pad targets.
#include "solver/hand_clearance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace ph::solver {
namespace {

// The depth by brute force: the lowest point of each axis sphere (the same axis points the
// implementation checks) over the top of any key not played, from 14 400 directions.
double BruteDepth(const HandClearance& clearance, const Keyboard& keyboard, const ArmData& data,
                  int index, const PlayedKeys& played, double margin_m) {
  const ClearanceCapsule& c = clearance.capsules()[index];
  const Eigen::Vector3d head = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.head_J;
  const Eigen::Vector3d tail = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.tail_J;
  const int n =
      1 + static_cast<int>(std::ceil((tail - head).norm() / clearance.options().spacing_m));
  double deepest = -INFINITY;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const Eigen::Vector3d p = head + s * (tail - head);
    const double r = c.head_radius_m + s * (c.tail_radius_m - c.head_radius_m);
    // The lower hemisphere only: the upper one is never the lowest point over a key.
    for (int a = 0; a < 120; ++a) {
      const double polar = M_PI / 2 * (a + 0.5) / 120;  // from straight down
      for (int b = 0; b < 120; ++b) {
        const double azimuth = 2 * M_PI * b / 120;
        const Eigen::Vector3d q =
            p + r * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth), -std::cos(polar),
                                    std::sin(polar) * std::sin(azimuth));
        for (const Key& key : keyboard.keys()) {
          if (played[key.pitch - kLowestPitch] || std::abs(key.centre_x - q.x()) > 0.02) continue;
          if (key.ContainsTop(q.x(), q.z()))
            deepest = std::max(deepest, key.top_y + margin_m - q.y());
        }
      }
    }
  }
  return deepest;
}

TEST(HandClearance, CapsulesCoverEveryDigitThePalmAndTheWrist) {
  const ArmModel model({}, Side::kRight);
  const std::vector<ClearanceCapsule> capsules = ClearanceCapsules(model);
  ASSERT_EQ(capsules.size(), 22u);  // 5 digits × 3, 2 thenar, 4 along the palm, 1 at the wrist
  for (const ClearanceCapsule& c : capsules) {
    // The thenar's first capsule starts as a point at the CMC; the widest is the forearm.
    EXPECT_GT(c.head_radius_m, 0.0);
    EXPECT_LT(c.head_radius_m, 0.04);
    EXPECT_GT(c.tail_radius_m, 0.005);
    EXPECT_LT(c.tail_radius_m, 0.04);
    EXPECT_TRUE(c.chain & (1u << c.joint));
    EXPECT_GT((c.tail_J - c.head_J).norm(), 0.01);
  }
  // The distal capsule of each finger ends at the fingertip and holds its pad point.
  ArmData data;
  ForwardKinematics(model, model.q_b(), &data);
  for (int f = 0; f < kNumFingers; ++f) {
    const ClearanceCapsule& c = capsules[3 * f + 2];
    const BodyPoint& pad = model.point(f);
    EXPECT_EQ(c.joint, pad.joint);
    const Eigen::Vector3d axis = c.tail_J - c.head_J;
    const double s = (pad.p_JP - c.head_J).dot(axis) / axis.squaredNorm();
    EXPECT_GT(s, 0.5);
    EXPECT_LT(s, 1.0);
    // The pad is on the skin, so inside the capsule (which bounds the skin from outside).
    const double d = (pad.p_JP - (c.head_J + s * axis)).norm();
    const double r = c.head_radius_m + s * (c.tail_radius_m - c.head_radius_m);
    EXPECT_LT(d, r) << "finger " << f + 1;
  }
}

TEST(HandClearance, DepthMatchesBruteForceSpheres) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel model({}, Side::kRight);
  const HandClearance clearance(model, keyboard);
  // The rest pose rests the fingers on the keys: several capsules are inside them.
  ArmData data;
  PlayedKeys played{};
  int inside = 0;
  for (double lower : {0.0, 0.1}) {
    JointVector q = model.q_b();
    q[kShoulderFlexion] -= lower;
    ForwardKinematics(model, q, &data);
    for (int i = 0; i < static_cast<int>(clearance.capsules().size()); ++i) {
      const double depth = clearance.Depth(data, i, played, 0.001).depth_m;
      if (depth < -0.002) continue;
      ++inside;
      // The exact lowest point over each key (√(r² − h²)) bounds the sampled ones, which come
      // within a millimetre of it: the floor takes a black key's base outline (the collision
      // one, 0.4 mm wider each side than the top face ContainsTop tests), where the sphere is
      // steep.
      const double brute = BruteDepth(clearance, keyboard, data, i, played, 0.001);
      EXPECT_LE(brute, depth + 1e-9) << "capsule " << i;
      EXPECT_GT(brute, depth - 1.5e-3) << "capsule " << i;
    }
  }
  EXPECT_GE(inside, 3);
}

TEST(HandClearance, ClearLiftsTheHandAndKeepsThePressingPad) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel model({}, Side::kRight);
  const HandClearance clearance(model, keyboard);
  ArmData data;
  const JointVector q0 = model.q_b();
  ForwardKinematics(model, q0, &data);
  PlayedKeys none{};
  ASSERT_GT(clearance.Deepest(data, none, 0.001), 0.002);

  // No targets: the whole hand comes out of the keys.
  JointVector q = q0;
  ASSERT_TRUE(clearance.Clear({}, none, model.sigma_squared(), 1e-5, &q));
  ForwardKinematics(model, q, &data);
  EXPECT_LE(clearance.Deepest(data, none, 0.001), clearance.options().tolerance_m);
  EXPECT_TRUE((q.array() >= model.lower().array() && q.array() <= model.upper().array()).all());
  const JointVector lifted = q;

  // From there the middle finger presses the white key under its rest pad 60 % down; the rest
  // of the hand stays out of every key.
  ForwardKinematics(model, q0, &data);
  const Eigen::Vector3d pad = data.p_KP[2];
  int pitch = -1;
  for (const Key& key : keyboard.keys())
    if (!key.black && key.ContainsTop(pad.x(), pad.z())) pitch = key.pitch;
  ASSERT_GE(pitch, 0);
  KeyPoseTargets targets;
  targets.p_KF[2] = keyboard.PressedPoint(pitch, keyboard.StrikePoint(pitch, {.finger = 3}), 0.6);
  PlayedKeys played{};
  played[pitch - kLowestPitch] = 1u << 2;  // the middle finger's
  // As the key-pose solver does: the IK reaches the target first, the step then keeps it.
  const IkResult reached = SolveKeyPose(model, targets, lifted, IkOptions{});
  ASSERT_EQ(reached.status, IkStatus::kConverged);
  q = reached.q;
  ForwardKinematics(model, q, &data);
  std::vector<double> before;
  for (int i = 0; i < static_cast<int>(clearance.capsules().size()); ++i)
    before.push_back(clearance.Depth(data, i, played, 0.001).depth_m);
  // As ClearHand does: only the free fingers move, by their own joints; a capsule that cannot
  // come out may stay as deep as it is, and the others come out.
  JointVector D = model.sigma_squared();
  D.head<kWristDeviation + 1>().setZero();
  D.segment<4>(FingerFirstJoint(3)).setZero();
  std::uint32_t stuck = 0;
  HandClearance::Allowance allowance{};
  bool cleared = clearance.Clear(targets, played, D, 1e-5, &q, nullptr, &allowance, &stuck);
  // The free fingers beside the black keys come out at the first try: the rows carry the
  // floor's slope, so extending a finger (which also moves it back over the black keys) is
  // not mistaken for lifting it.
  EXPECT_TRUE(cleared);
  EXPECT_EQ(stuck, 0u);
  if (!cleared) {
    for (int i = 0; i < 22; ++i)
      if (stuck >> i & 1) allowance[i] = std::max(0.0, before[i]) + 1e-4;
    cleared = clearance.Clear(targets, played, D, 1e-5, &q, nullptr, &allowance);
  }
  ASSERT_TRUE(cleared);
  ForwardKinematics(model, q, &data);
  EXPECT_LT((data.p_KP[2] - *targets.p_KF[2]).norm(), 1e-5);
  int lifted_out = 0;
  for (int i = 0; i < static_cast<int>(clearance.capsules().size()); ++i) {
    const double depth = clearance.Depth(data, i, played, 0.001).depth_m;
    const int part = static_cast<int>(clearance.capsules()[i].part);
    if (part >= kNumFingers || part == 2) {
      // The palm, the wrist and the pressing finger do not move.
      EXPECT_EQ(depth, before[i]) << "capsule " << i;
      continue;
    }
    EXPECT_LE(depth, std::max(before[i], 0.0) + 2e-4) << "capsule " << i;
    if (!(stuck >> i & 1)) {
      EXPECT_LE(depth, clearance.options().tolerance_m) << "capsule " << i;
    }
    lifted_out +=
        before[i] > clearance.options().tolerance_m && depth <= clearance.options().tolerance_m;
  }
  EXPECT_GE(lifted_out, 1);
}

// The whole arm moved in the null space of a pressing pad (KeyPoseOptions::hand_clearance at a
// key frame, ClearanceOptions::whole_arm), after the free fingers have been lifted by their own
// joints: the pad stays on its target and the capsules left inside (the pressing finger's own
// knuckles, beside its key, among them) come out, none going deeper.
TEST(HandClearance, TheWholeArmClearsAroundAPressingPad) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel model({}, Side::kRight);
  const HandClearance clearance(model, keyboard);
  ArmData data;
  JointVector q = model.q_b();
  ASSERT_TRUE(clearance.Clear({}, PlayedKeys{}, model.sigma_squared(), 1e-5, &q));
  ForwardKinematics(model, model.q_b(), &data);
  const Eigen::Vector3d pad = data.p_KP[2];
  int pitch = -1;
  for (const Key& key : keyboard.keys())
    if (!key.black && key.ContainsTop(pad.x(), pad.z())) pitch = key.pitch;
  ASSERT_GE(pitch, 0);
  KeyPoseTargets targets;
  targets.p_KF[2] = keyboard.PressedPoint(pitch, keyboard.StrikePoint(pitch, {.finger = 3}), 1.0);
  PlayedKeys played{};
  played[pitch - kLowestPitch] = 1u << 2;
  const IkResult reached = SolveKeyPose(model, targets, q, IkOptions{});
  ASSERT_EQ(reached.status, IkStatus::kConverged);
  // The free fingers first, by their own joints (ClearHand), as far as they come out.
  JointVector D = model.sigma_squared();
  D.head<kWristDeviation + 1>().setZero();
  D.segment<4>(FingerFirstJoint(3)).setZero();
  q = reached.q;
  std::uint32_t stuck = 0;
  HandClearance::Allowance allowance{};
  ForwardKinematics(model, q, &data);
  const int n = static_cast<int>(clearance.capsules().size());
  if (!clearance.Clear(targets, played, D, 1e-5, &q, nullptr, &allowance, &stuck)) {
    for (int i = 0; i < n; ++i)
      if (stuck >> i & 1) allowance[i] = clearance.Depth(data, i, played, 0.001).depth_m + 1e-4;
    ASSERT_TRUE(clearance.Clear(targets, played, D, 1e-5, &q, nullptr, &allowance));
  }
  ForwardKinematics(model, q, &data);
  std::vector<double> before(n);
  for (int i = 0; i < n; ++i)
    before[i] = clearance.Depth(data, i, played, 0.001).depth_m;
  const double deepest_before = clearance.Deepest(data, played, 0.001);
  ASSERT_GT(deepest_before, 0.001);
  // Then the whole arm, the pad held.
  ASSERT_TRUE(clearance.Clear(targets, played, model.sigma_squared(), 1e-5, &q));
  ForwardKinematics(model, q, &data);
  EXPECT_LT((data.p_KP[2] - *targets.p_KF[2]).norm(), 1e-5);
  EXPECT_LE(clearance.Deepest(data, played, 0.001), clearance.options().tolerance_m);
  EXPECT_TRUE((q.array() >= model.lower().array() && q.array() <= model.upper().array()).all());
  std::printf("deepest capsule %.2f mm after the free fingers, %.2f mm after the whole arm\n",
              1e3 * deepest_before, 1e3 * clearance.Deepest(data, played, 0.001));
}

}  // namespace
}  // namespace ph::solver
