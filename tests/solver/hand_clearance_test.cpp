// Tests of the hand's clearance capsules: their depth in the keys against a brute-force sphere
// sampling, and the step that lifts them out while keeping the pad targets.
#include "solver/hand_clearance.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

namespace ph::solver {
namespace {

// The depth by brute force: the lowest point of each axis sphere of `c` (placed as
// HandClearance::Place has it; the axis points the implementation checks) over the top of any
// key not played, from 14 400 directions.
double BruteDepth(const PlacedCapsule& c, const Keyboard& keyboard, const PlayedKeys& played,
                  double margin_m, double spacing_m) {
  const int n = 1 + static_cast<int>(std::ceil((c.tail - c.head).norm() / spacing_m));
  double deepest = -INFINITY;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const Eigen::Vector3d p = c.head + s * (c.tail - c.head);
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

// The white key under `pad` (−1 when none is), and the middle finger's target pressing it by
// `fraction` of its dip.
int PressWhiteKeyUnder(const Keyboard& keyboard, const Eigen::Vector3d& pad, double fraction,
                       KeyPoseTargets* targets) {
  int pitch = -1;
  for (const Key& key : keyboard.keys())
    if (!key.black && key.ContainsTop(pad.x(), pad.z())) pitch = key.pitch;
  if (pitch >= 0)
    targets->p_KF[2] =
        keyboard.PressedPoint(pitch, keyboard.StrikePoint(pitch, {.finger = 3}), fraction);
  return pitch;
}

TEST(HandClearance, CapsulesCoverEveryDigitThePalmAndTheWrist) {
  const ArmModel model({}, Side::kRight);
  const std::vector<ClearanceCapsule> capsules = ClearanceCapsules(model);
  // 5 digits × 3, 2 thenar, 4 along the palm, 1 at the wrist, 2 beside each thumb phalanx.
  ASSERT_EQ(capsules.size(), 26u);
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
  int inside = 0;
  // The long fingers playing a key far away: their distal capsules' shorter playing tips.
  PlayedKeys far{};
  far[0] = 0x1e;
  for (const auto& [lower, played] :
       {std::pair{0.0, PlayedKeys{}}, std::pair{0.1, PlayedKeys{}}, std::pair{0.1, far}}) {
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
      const double brute = BruteDepth(clearance.Place(data, i, played), keyboard, played, 0.001,
                                      clearance.options().spacing_m);
      EXPECT_LE(brute, depth + 1e-9) << "capsule " << i;
      EXPECT_GT(brute, depth - 1.5e-3) << "capsule " << i;
    }
  }
  EXPECT_GE(inside, 3);
}

// A long finger that plays a key has its distal capsule end at the fingertip: the full capsule's
// tail sphere reaches 6-7 mm past it, into the key in front of a pressing pad, where no pose
// with the pad held clears it. The short one still holds the pad (and the rest skin:
// ClearanceCapsules.HoldTheRestSkin); a free finger and the thumb keep the full tip.
TEST(HandClearance, APlayingFingertipEndsAtTheTip) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel model({}, Side::kRight);
  const HandClearance clearance(model, keyboard);
  ArmData data;
  ForwardKinematics(model, model.q_b(), &data);
  for (int f = 0; f < kNumFingers; ++f) {
    const int tip = 3 * f + 2;
    const ClearanceCapsule& c = clearance.capsules()[tip];
    PlayedKeys by_it{}, by_the_others{};
    by_it[60 - kLowestPitch] = static_cast<std::uint8_t>(1u << f);
    by_the_others[60 - kLowestPitch] = static_cast<std::uint8_t>(0x1f & ~(1u << f));
    const PlacedCapsule full = clearance.Place(data, tip, PlayedKeys{});
    const PlacedCapsule free = clearance.Place(data, tip, by_the_others);
    const PlacedCapsule playing = clearance.Place(data, tip, by_it);
    // How far each reaches along the bone past the full axis's end (the fingertip), mm.
    const Eigen::Vector3d u = (full.tail - full.head).normalized();
    const auto past_tip = [&](const PlacedCapsule& p) {
      return 1e3 * ((p.tail - full.tail).dot(u) + p.tail_radius_m);
    };
    EXPECT_EQ(free.tail, full.tail) << "finger " << f + 1;
    EXPECT_EQ(free.tail_radius_m, full.tail_radius_m) << "finger " << f + 1;
    EXPECT_GT(past_tip(full), 5.5) << "finger " << f + 1;
    if (f == 0) {
      EXPECT_EQ(playing.tail, full.tail);
      EXPECT_EQ(playing.tail_radius_m, full.tail_radius_m);
    } else {
      EXPECT_GT(past_tip(playing), 1.0) << "finger " << f + 1;
      EXPECT_LT(past_tip(playing), 2.0) << "finger " << f + 1;
      EXPECT_LT(past_tip(playing), past_tip(full) - 4.0) << "finger " << f + 1;
    }
    // The pad lies inside it.
    const Eigen::Vector3d pad = data.p_KP[f];
    const Eigen::Vector3d axis = playing.tail - playing.head;
    const double s = std::clamp((pad - playing.head).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
    const double r = playing.head_radius_m + s * (playing.tail_radius_m - playing.head_radius_m);
    EXPECT_LT((pad - (playing.head + s * axis)).norm(), r) << "finger " << f + 1;
    EXPECT_EQ(c.joint, model.point(f).joint);
  }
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
  KeyPoseTargets targets;
  const int pitch = PressWhiteKeyUnder(keyboard, data.p_KP[2], 0.6, &targets);
  ASSERT_GE(pitch, 0);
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
      if (stuck >> i & 1) allowance.keys[i] = std::max(0.0, before[i]) + 1e-4;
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
  KeyPoseTargets targets;
  const int pitch = PressWhiteKeyUnder(keyboard, data.p_KP[2], 1.0, &targets);
  ASSERT_GE(pitch, 0);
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
      if (stuck >> i & 1)
        allowance.keys[i] = clearance.Depth(data, i, played, 0.001).depth_m + 1e-4;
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

// The overlap of two capsules by brute force: the least of distance less radii over a fine grid
// of their axes' points.
double BruteOverlap(const PlacedCapsule& a, const PlacedCapsule& b, double margin_m) {
  double least = INFINITY;
  constexpr int kSteps = 400;
  for (int i = 0; i <= kSteps; ++i) {
    const double s = static_cast<double>(i) / kSteps;
    const Eigen::Vector3d p = a.head + s * (a.tail - a.head);
    const double ra = a.head_radius_m + s * (a.tail_radius_m - a.head_radius_m);
    for (int k = 0; k <= kSteps; ++k) {
      const double u = static_cast<double>(k) / kSteps;
      const Eigen::Vector3d q = b.head + u * (b.tail - b.head);
      const double rb = b.head_radius_m + u * (b.tail_radius_m - b.head_radius_m);
      least = std::min(least, (p - q).norm() - ra - rb);
    }
  }
  return margin_m - least;
}

// Overlap against brute force, for the hand's own capsules and capsules of the other hand put
// across them, parallel, end to end and apart: within the tapers' effect (the closest axis
// points are not quite where distance less radii is least), 0.3 mm.
TEST(HandClearance, OverlapMatchesBruteForce) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel model({}, Side::kRight);
  const HandClearance clearance(model, keyboard);
  ArmData data;
  ForwardKinematics(model, model.q_b(), &data);
  std::vector<PlacedCapsule> placed;
  PlaceCapsules(clearance.capsules(), data, &placed);
  ASSERT_EQ(placed.size(), clearance.capsules().size());
  int overlapping = 0, apart = 0;
  for (int i = 0; i < static_cast<int>(placed.size()); ++i) {
    const PlacedCapsule& own = placed[i];
    const Eigen::Vector3d mid = 0.5 * (own.head + own.tail);
    const Eigen::Vector3d along = (own.tail - own.head).normalized();
    const Eigen::Vector3d across = along.cross(Eigen::Vector3d::UnitY()).normalized();
    for (int layout = 0; layout < 4; ++layout) {
      PlacedCapsule other;
      other.head_radius_m = 0.008;
      other.tail_radius_m = 0.012;
      switch (layout) {
        case 0:  // across it, 5 mm above its axis
          other.head = mid + 0.005 * Eigen::Vector3d::UnitY() - 0.03 * across;
          other.tail = mid + 0.005 * Eigen::Vector3d::UnitY() + 0.03 * across;
          break;
        case 1:  // parallel beside it
          other.head = own.head + 0.015 * across;
          other.tail = own.tail + 0.015 * across;
          break;
        case 2:  // end to end past its tail
          other.head = own.tail + 0.012 * along;
          other.tail = own.tail + 0.05 * along;
          break;
        default:  // well apart
          other.head = mid + 0.1 * Eigen::Vector3d::UnitY();
          other.tail = other.head + 0.03 * across;
          break;
      }
      const std::vector<PlacedCapsule> others = {other};
      const CapsuleOverlap overlap = clearance.Overlap(data, i, others, 0.001);
      const double brute = BruteOverlap(own, other, 0.001);
      if (layout == 3) {
        // Beyond the active band the pair is skipped: −inf, and truly apart.
        EXPECT_LT(brute, 0.0) << "capsule " << i;
        EXPECT_LT(overlap.depth_m, 0.0) << "capsule " << i;
        ++apart;
        continue;
      }
      EXPECT_NEAR(overlap.depth_m, brute, 3e-4) << "capsule " << i << " layout " << layout;
      overlapping += brute > 0;
      // The way out is a unit vector, and moving the capsule along it by d lessens the overlap
      // by about d.
      EXPECT_NEAR(overlap.n_K.norm(), 1.0, 1e-12);
      PlacedCapsule moved = own;
      moved.head += 0.001 * overlap.n_K;
      moved.tail += 0.001 * overlap.n_K;
      EXPECT_NEAR(BruteOverlap(moved, other, 0.001), brute - 0.001, 2e-4) << "capsule " << i;
    }
  }
  EXPECT_GT(overlapping, 40);
  EXPECT_EQ(apart, static_cast<int>(placed.size()));
}

// The other hand along its poses: linear in joint angles between them, held before the first
// and after the last.
TEST(HandClearance, OtherHandFollowsItsPoses) {
  const ArmModel model({}, Side::kLeft);
  JointVector q1 = model.q_b();
  q1[kElbowFlexion] += 0.3;
  q1[kWristFlexion] -= 0.2;
  const OtherHand other(model, {1.0, 2.0}, {model.q_b(), q1});
  const std::vector<ClearanceCapsule> capsules = ClearanceCapsules(model);
  const auto expected = [&](const JointVector& q) {
    ArmData data;
    ForwardKinematics(model, q, &data);
    std::vector<PlacedCapsule> placed;
    PlaceCapsules(capsules, data, &placed);
    return placed;
  };
  const auto same = [](const std::vector<PlacedCapsule>& a, const std::vector<PlacedCapsule>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if ((a[i].head - b[i].head).norm() > 1e-12 || (a[i].tail - b[i].tail).norm() > 1e-12 ||
          a[i].head_radius_m != b[i].head_radius_m || a[i].tail_radius_m != b[i].tail_radius_m)
        return false;
    return true;
  };
  std::vector<PlacedCapsule> at;
  other.At(0.0, &at);
  EXPECT_TRUE(same(at, expected(model.q_b())));
  other.At(1.25, &at);
  EXPECT_TRUE(same(at, expected(0.75 * model.q_b() + 0.25 * q1)));
  other.At(7.0, &at);
  EXPECT_TRUE(same(at, expected(q1)));
  EXPECT_FALSE(same(expected(model.q_b()), expected(q1)));
}

// With a finger of the other hand 12 mm into the index finger's side, the step moves the hand out
// of it by the margin while the pressing pad stays on its target.
TEST(HandClearance, ClearMovesTheHandOutOfTheOtherHand) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel model({}, Side::kRight);
  const HandClearance clearance(model, keyboard);
  ArmData data;
  JointVector q = model.q_b();
  ASSERT_TRUE(clearance.Clear({}, PlayedKeys{}, model.sigma_squared(), 1e-5, &q));
  ForwardKinematics(model, q, &data);
  KeyPoseTargets targets;
  const int pitch = PressWhiteKeyUnder(keyboard, data.p_KP[2], 1.0, &targets);
  ASSERT_GE(pitch, 0);
  // The keys played by every finger: only the other hand bounds this step.
  PlayedKeys played;
  played.fill(0x1f);
  const IkResult reached = SolveKeyPose(model, targets, q, IkOptions{});
  ASSERT_EQ(reached.status, IkStatus::kConverged);
  q = reached.q;
  ForwardKinematics(model, q, &data);
  // The other hand's finger lying across the index finger's proximal phalanx (capsule 3),
  // 12 mm into it.
  std::vector<PlacedCapsule> placed;
  PlaceCapsules(clearance.capsules(), data, &placed);
  const PlacedCapsule& index = placed[3];
  const Eigen::Vector3d mid = 0.5 * (index.head + index.tail);
  // On the side away from the middle finger, level with the index's axis.
  const Eigen::Vector3d middle = 0.5 * (placed[6].head + placed[6].tail);
  Eigen::Vector3d across = mid - middle;
  across.y() = 0;
  across.normalize();
  PlacedCapsule finger;
  finger.head_radius_m = finger.tail_radius_m = 0.009;
  const double r = 0.5 * (index.head_radius_m + index.tail_radius_m);
  const Eigen::Vector3d centre = mid + (r + finger.head_radius_m - 0.012) * across;
  finger.head = centre - 0.04 * Eigen::Vector3d::UnitZ();
  finger.tail = centre + 0.04 * Eigen::Vector3d::UnitZ();
  const std::vector<PlacedCapsule> others = {finger};
  const double before = clearance.DeepestOverlap(data, others, 0.0);
  ASSERT_GT(before, 0.008);
  ASSERT_TRUE(clearance.Clear(targets, played, model.sigma_squared(), 1e-5, &q, nullptr, nullptr,
                              nullptr, others));
  ForwardKinematics(model, q, &data);
  const double after = clearance.DeepestOverlap(data, others, 0.0);
  EXPECT_LE(after, clearance.options().tolerance_m - clearance.options().hands_margin_m);
  EXPECT_LT((data.p_KP[2] - *targets.p_KF[2]).norm(), 1e-5);
  std::printf("overlap with the other hand's finger %.2f mm -> %.2f mm\n", 1e3 * before,
              1e3 * after);
}

}  // namespace
}  // namespace ph::solver
