// Key frames, key poses, Motion sampling, key depression and metrics (solver/key_frames.h …).
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "solver/hand_clearance.h"
#include "solver/key_frames.h"
#include "solver/key_poses.h"
#include "solver/kinematics.h"
#include "solver/motion.h"
#include "solver/motion_builder.h"
#include "solver/motion_metrics.h"

namespace ph::solver {
namespace {

using scores::Hand;

scores::Note MakeNote(int pitch, double onset_s, double release_s, int finger,
                      Hand hand = Hand::kRight) {
  scores::Note n;
  n.pitch = pitch;
  n.onset_s = onset_s;
  n.release_s = release_s;
  n.finger = finger;
  n.hand = hand;
  return n;
}

const FingerTarget& At(const std::vector<KeyFrame>& frames, double t, int finger) {
  for (const KeyFrame& f : frames)
    if (std::abs(f.time_s - t) < 1e-9) return f.fingers[finger - 1];
  ADD_FAILURE() << "no key frame at " << t;
  static const FingerTarget kNone;
  return kNone;
}

TEST(KeyFramesTest, OneNoteGroupB) {
  scores::Performance p;
  p.notes = {MakeNote(60, 1.0, 1.5, 2)};
  const Keyboard& kb = DefaultKeyboard();
  const KeyFrameOptions o;
  const std::vector<KeyFrame> frames = PlanKeyFrames(p, Hand::kRight, kb, o);
  ASSERT_EQ(frames.size(), 4u);  // pre-keying, keying, release (held), lifted
  const Eigen::Vector3d strike = StrikePoints(p, kb)[0];
  const FingerTarget& pre = At(frames, 0.9, 2);
  EXPECT_EQ(pre.role, FingerRole::kPreKeying);
  EXPECT_NEAR(pre.p_KF.y(), kb.key(60).top_y + o.over_m, 1e-12);  // y_over
  const FingerTarget& key = At(frames, 1.0, 2);
  EXPECT_EQ(key.role, FingerRole::kKeying);
  EXPECT_NEAR(key.p_KF.y(), kb.PressedHeight(60, {2, {}}), 1e-12);  // y_key
  EXPECT_NEAR((key.p_KF - kb.PressedPoint(60, strike)).norm(), 0, 1e-12);
  EXPECT_EQ(At(frames, 1.5, 2).role, FingerRole::kHolding);
  EXPECT_EQ(At(frames, 1.53, 2).role, FingerRole::kReleased);
  for (const KeyFrame& f : frames)
    for (int i : {0, 2, 3, 4})
      EXPECT_EQ(f.fingers[i].role, FingerRole::kFree);
  EXPECT_TRUE(PlanKeyFrames(p, Hand::kLeft, kb, o).empty());
}

TEST(KeyFramesTest, StrikePointsTellAnOctaveChordFromAnArpeggio) {
  // C4, G4 and C5 struck together (1, 3, 5) are an octave chord: the thumb at the front of C4,
  // the little finger 30 mm in. The same notes 50 ms apart are not a chord: 20 and 25 mm.
  const Keyboard& kb = DefaultKeyboard();
  scores::Performance chord, arpeggio;
  chord.notes = {MakeNote(60, 1.0, 1.5, 1), MakeNote(67, 1.0, 1.5, 3), MakeNote(72, 1.005, 1.5, 5)};
  arpeggio.notes = {MakeNote(60, 1.0, 1.5, 1), MakeNote(67, 1.05, 1.5, 3),
                    MakeNote(72, 1.1, 1.5, 5)};
  const std::vector<Eigen::Vector3d> together = StrikePoints(chord, kb);
  const std::vector<Eigen::Vector3d> apart = StrikePoints(arpeggio, kb);
  EXPECT_NEAR(together[0].z(), -0.005, 1e-12);
  EXPECT_NEAR(together[1].z(), -0.030, 1e-12);
  EXPECT_NEAR(together[2].z(), -0.030, 1e-12);
  EXPECT_NEAR(apart[0].z(), -0.020, 1e-12);
  EXPECT_NEAR(apart[2].z(), -0.025, 1e-12);
  // A chord is one hand's: with the left hand's C5 the right hand's C4-G4 is a fifth.
  chord.notes[2].hand = Hand::kLeft;
  EXPECT_NEAR(StrikePoints(chord, kb)[0].z(), -0.020, 1e-12);
}

TEST(KeyFramesTest, GroupAHasNoPreKeying) {
  scores::Performance p;
  p.notes = {MakeNote(60, 1.0, 1.5, 2)};
  KeyFrameOptions o;
  o.pre_keying = false;
  const std::vector<KeyFrame> frames = PlanKeyFrames(p, Hand::kRight, DefaultKeyboard(), o);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_DOUBLE_EQ(frames[0].time_s, 1.0);
}

TEST(KeyFramesTest, HeldFingerStaysAndDensePreKeyingMovesBetween) {
  scores::Performance p;
  // Thumb holds C4 while 2 plays D4 then E4; then 2 again 40 ms after its release.
  p.notes = {MakeNote(60, 0.0, 1.0, 1), MakeNote(62, 0.3, 0.5, 2), MakeNote(64, 0.54, 0.8, 2)};
  const std::vector<KeyFrame> frames =
      PlanKeyFrames(p, Hand::kRight, DefaultKeyboard(), KeyFrameOptions{});
  for (const KeyFrame& f : frames) {
    if (f.time_s > 0 && f.time_s <= 1.0) {
      EXPECT_EQ(f.fingers[0].role, FingerRole::kHolding) << f.time_s;
      EXPECT_EQ(f.fingers[0].pitch, 60);
    }
  }
  EXPECT_EQ(At(frames, 0.2, 2).role, FingerRole::kPreKeying);
  // Finger 2 goes on to E4 40 ms after its release: it lets D4 go finger_transfer_s = 50 ms
  // before that onset, at 0.49.
  EXPECT_NEAR(PlayedReleases(p, KeyFrameOptions{})[1], 0.49, 1e-12);
  EXPECT_EQ(At(frames, 0.49, 2).role, FingerRole::kHolding);
  EXPECT_EQ(At(frames, 0.49, 2).pitch, 62);
  // 0.54 − 0.1 = 0.44 is before that release: the middle of 0.49 and 0.54.
  EXPECT_EQ(At(frames, 0.515, 2).role, FingerRole::kPreKeying);
  EXPECT_EQ(At(frames, 0.515, 2).pitch, 64);
}

TEST(KeyFramesTest, PreKeyingNeverInTheFirstHalfOfADenseInterval) {
  scores::Performance p;
  // 2 then 3, 120 ms apart: onset − 0.1 = 0.12 would leave the hand 20 ms to get there.
  p.notes = {MakeNote(60, 0.0, 0.12, 2), MakeNote(62, 0.12, 0.3, 3)};
  const std::vector<KeyFrame> frames =
      PlanKeyFrames(p, Hand::kRight, DefaultKeyboard(), KeyFrameOptions{});
  EXPECT_EQ(At(frames, 0.06, 3).role, FingerRole::kPreKeying);
  EXPECT_EQ(At(frames, 0.06, 2).role, FingerRole::kHolding);
  for (const KeyFrame& f : frames)
    EXPECT_FALSE(f.time_s > 0.0 && f.time_s < 0.06 - 1e-9) << f.time_s;
}

TEST(KeyDepressionTest, InvertsPressedPoint) {
  const Keyboard& kb = DefaultKeyboard();
  for (int pitch : {21, 60, 61, 66, 108}) {
    const Key& key = kb.key(pitch);
    const Eigen::Vector3d strike = kb.StrikePoint(pitch, {3, {}});
    for (double fraction : {0.1, 0.5, 0.9, 1.0})
      EXPECT_NEAR(KeyDepression(key, kb.PressedPoint(pitch, strike, fraction)), fraction, 1e-9);
    EXPECT_EQ(KeyDepression(key, strike + Eigen::Vector3d(0, 1e-4, 0)), 0.0);
    EXPECT_EQ(KeyDepression(key, kb.PressedPoint(pitch, strike, 1) - Eigen::Vector3d(0, 0.01, 0)),
              1.0);
    // The neighbours see nothing of it.
    std::array<Eigen::Vector3d, 1> pads = {kb.PressedPoint(pitch, strike, 0.5)};
    const std::array<double, kNumKeys> all = KeyDepressions(kb, pads);
    for (int k = 0; k < kNumKeys; ++k)
      EXPECT_NEAR(all[k], k + kLowestPitch == pitch ? 0.5 : 0.0, 1e-9);
  }
}

ArmTrack TestTrack() {
  ArmTrack t;
  t.time_s = {0.0, 0.1, 0.4, 0.5};
  for (int i = 0; i < 4; ++i) {
    t.q.push_back(JointVector::Constant(0.1 * i * i - 0.2 * (i == 3)));
    t.residual_m.push_back(0);
    t.status.push_back(IkStatus::kConverged);
  }
  return t;
}

TEST(MotionTest, KeyPosesAreExactAndSmoothStaysBetween) {
  for (Interpolation mode : {Interpolation::kLinear, Interpolation::kSmooth}) {
    const Motion m(TestTrack(), TestTrack(), mode);
    const ArmTrack& t = m.track(Side::kRight);
    for (std::size_t i = 0; i < t.time_s.size(); ++i)
      EXPECT_NEAR((m.Sample(Side::kRight, t.time_s[i]) - t.q[i]).norm(), 0, 1e-12);
    EXPECT_EQ(m.Sample(Side::kLeft, -1.0), t.q.front());
    EXPECT_EQ(m.Sample(Side::kLeft, 9.0), t.q.back());
    for (std::size_t i = 0; i + 1 < t.time_s.size(); ++i) {
      for (double s = 0.05; s < 1; s += 0.1) {
        const double v =
            m.Sample(Side::kRight, t.time_s[i] + s * (t.time_s[i + 1] - t.time_s[i]))(5);
        EXPECT_GE(v, std::min(t.q[i](5), t.q[i + 1](5)) - 1e-12);
        EXPECT_LE(v, std::max(t.q[i](5), t.q[i + 1](5)) + 1e-12);
      }
    }
  }
  const Motion linear(TestTrack(), TestTrack(), Interpolation::kLinear);
  EXPECT_NEAR(linear.Sample(Side::kLeft, 0.25)(0), 0.5 * (0.1 + 0.4), 1e-12);
  // The smooth curve is C¹ at an interior key pose: one-sided slopes agree.
  const Motion smooth(TestTrack(), TestTrack(), Interpolation::kSmooth);
  const double h = 1e-6;
  const double left =
      (smooth.Sample(Side::kLeft, 0.1)(0) - smooth.Sample(Side::kLeft, 0.1 - h)(0)) / h;
  const double right =
      (smooth.Sample(Side::kLeft, 0.1 + h)(0) - smooth.Sample(Side::kLeft, 0.1)(0)) / h;
  EXPECT_NEAR(left, right, 1e-3 * std::max(1.0, std::abs(left)));
}

TEST(KeyPosesTest, FreePadsAreKeptAboveTheKeys) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  const Keyboard& kb = DefaultKeyboard();
  scores::Performance p;
  p.notes = {MakeNote(64, 0.2, 0.6, 3)};
  std::vector<KeyFrame> frames(1);
  const std::vector<KeyFrame> planned = PlanKeyFrames(p, Hand::kRight, kb, KeyFrameOptions{});
  frames.insert(frames.end(), planned.begin(), planned.end());
  const KeyPoseOptions o;
  const std::vector<KeyPose> poses = SolveKeyPoses(model, kb, &frames, model.q_b(), o);
  ASSERT_EQ(poses.size(), frames.size());
  ArmData data;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].status, IkStatus::kConverged) << frames[i].time_s;
    ForwardKinematics(model, poses[i].q, &data);
    for (int f = 0; f < kNumFingers; ++f) {
      const Eigen::Vector3d& pad = data.p_KP[f];
      if (frames[i].fingers[f].role == FingerRole::kFree) {
        EXPECT_GE(pad.y(),
                  KeyTopBelow(kb, pad.x(), pad.z(), o.clearance_slack_m) + o.clearance_m - 1e-5);
      } else {
        EXPECT_LT((pad - frames[i].fingers[f].p_KF).norm(), o.ik.tolerance_m);
      }
    }
  }
}

// With the whole hand kept clear, a finger that has let its key go lifts its pad
// release_extra_m higher than over_m, and its skin must leave that key: the key is no longer its
// own (a thumb lies on its side, lower than its pad).
TEST(KeyPosesTest, AReleasedFingerLeavesItsKey) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  const Keyboard& kb = DefaultKeyboard();
  const HandClearance clearance(model, kb);
  scores::Performance p;
  p.notes = {MakeNote(60, 0.2, 0.6, 1), MakeNote(72, 0.2, 0.6, 5)};
  const KeyFrameOptions frame_options;
  for (double extra : {0.0, 0.005}) {
    std::vector<KeyFrame> frames = PlanKeyFrames(p, Hand::kRight, kb, frame_options);
    KeyPoseOptions o;
    o.hand_clearance = true;
    o.finger_shape = true;
    o.release_extra_m = extra;
    const std::vector<KeyPose> poses = SolveKeyPoses(model, kb, &frames, model.q_b(), o);
    ASSERT_EQ(poses.size(), frames.size());
    int released = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const FingerTarget& thumb = frames[i].fingers[0];
      if (thumb.role != FingerRole::kReleased) continue;
      ++released;
      ASSERT_EQ(poses[i].status, IkStatus::kConverged);
      ArmData data;
      ForwardKinematics(model, poses[i].q, &data);
      const Eigen::Vector3d top = kb.StrikePoint(60, StrikeContext{.finger = 1});
      EXPECT_NEAR(thumb.p_KF.y(), top.y() + frame_options.over_m + extra, 1e-12);
      EXPECT_LT((data.p_KP[0] - thumb.p_KF).norm(), o.ik.tolerance_m);
      // The little finger lets C5 go at the same frame, so no key is the hand's own there:
      // every capsule must be out of every key.
      int index = -1;
      const double deepest = clearance.Deepest(data, PlayedKeys{}, 0.0, &index);
      std::printf("release extra %.1f mm: the hand's deepest capsule %.2f mm (part %d)\n",
                  1e3 * extra, 1e3 * deepest,
                  index < 0 ? -1 : static_cast<int>(clearance.capsules()[index].part));
      if (extra > 0) {
        EXPECT_LE(deepest, o.clearance.tolerance_m) << "at " << frames[i].time_s;
      }
    }
    EXPECT_EQ(released, 1);
  }
}

TEST(MotionMetricsTest, OneNotePlayedExactly) {
  scores::Performance p;
  p.notes = {MakeNote(64, 0.5, 1.0, 3), MakeNote(48, 0.7, 1.2, 2, Hand::kLeft)};
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  const BuiltMotion built = BuildMotion(p, left, right, DefaultKeyboard(), MotionOptions{});
  EXPECT_TRUE(built.motion.warnings.empty());
  const MotionMetrics m =
      ComputeMotionMetrics(built.motion, p.notes, left, right, DefaultKeyboard());
  EXPECT_EQ(m.false_positives, 0);
  EXPECT_EQ(m.false_negatives, 0);
  EXPECT_EQ(m.f1, 1.0);
  // (0.5 − 0.02, 1.0 − 0.02) and (0.7 + 0.02, 1.2 − 0.02) at 60 fps from start_s.
  EXPECT_GT(m.true_positives, 50);
  EXPECT_EQ(m.false_presses, 0);
  EXPECT_EQ(m.limit_violations, 0);
  EXPECT_EQ(m.missed_notes, 0);
  ASSERT_EQ(m.onset_errors.size(), 2u);
  EXPECT_LT(m.max_abs_onset_error_s, 1e-3);
  EXPECT_EQ(m.unreachable_poses, 0);
  EXPECT_LT(m.max_ik_residual_m, IkOptions{}.tolerance_m);
}

// The left index holds E4 while the right index plays F4 beside it, the hands not kept apart
// (no hand clearance): the hands are inside each other, and the motion says when. Two octaves
// apart they never meet.
TEST(HandsOverlapTest, NamesTheStretchWhereTheHandsMeet) {
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  const Keyboard& kb = DefaultKeyboard();
  scores::Performance shared;
  shared.notes = {MakeNote(64, 0.5, 1.9, 2, Hand::kLeft), MakeNote(65, 1.0, 1.4, 2)};
  const BuiltMotion built = BuildMotion(shared, left, right, kb, MotionOptions{});
  const HandsOverlapOptions o;
  const std::vector<HandsOverlap> found = FindHandsOverlaps(built.motion, left, right, kb, o);
  ASSERT_EQ(found.size(), 1u);
  const HandsOverlap& h = found[0];
  EXPECT_GT(h.deepest_m, 0.01);
  EXPECT_LE(h.first_s, h.deepest_s);
  EXPECT_LE(h.deepest_s, h.last_s);
  // The right hand presses F4 at 1.0–1.4 s beside the left's held E4. (With the left letting E4
  // go and striking it again after the right, the left makes way: KeyFrameOptions::
  // other_hand_s.)
  EXPECT_LT(h.first_s, 1.0);
  EXPECT_GT(h.last_s, 1.4);
  EXPECT_GE(h.first_s, built.motion.start_s());
  EXPECT_LE(h.last_s, built.motion.end_s());
  const auto named = std::count_if(
      built.motion.warnings.begin(), built.motion.warnings.end(), [](const std::string& w) {
        return w.find("hands are inside each other") != std::string::npos;
      });
  EXPECT_EQ(named, 1);
  // The depth is one of the two hands' capsule pairs, the same seen from either hand.
  const HandClearance left_hand(left, kb), right_hand(right, kb);
  const JointVector q_left = built.motion.Sample(Side::kLeft, h.deepest_s);
  const JointVector q_right = built.motion.Sample(Side::kRight, h.deepest_s);
  EXPECT_NEAR(left_hand.HandsDepth(q_left, right_hand, q_right), h.deepest_m, 1e-12);
  EXPECT_NEAR(right_hand.HandsDepth(q_right, left_hand, q_left), h.deepest_m, 1e-9);
  // A threshold deeper than the deepest finds nothing.
  HandsOverlapOptions deeper = o;
  deeper.threshold_m = h.deepest_m + 1e-4;
  EXPECT_TRUE(FindHandsOverlaps(built.motion, left, right, kb, deeper).empty());

  scores::Performance apart;
  apart.notes = {MakeNote(48, 0.5, 0.9, 2, Hand::kLeft), MakeNote(72, 1.0, 1.4, 2),
                 MakeNote(48, 1.5, 1.9, 2, Hand::kLeft)};
  const BuiltMotion far = BuildMotion(apart, left, right, kb, MotionOptions{});
  EXPECT_TRUE(FindHandsOverlaps(far.motion, left, right, kb, o).empty());
  EXPECT_TRUE(far.motion.warnings.empty());
}

TEST(ShoulderPlacementTest, ShiftsTowardKeysOutOfReach) {
  const ShoulderShiftOptions o;  // cross 0.36 m, outward 0.50 m, at most 0.10 m
  // A left shoulder at 0.35 m playing up to 0.76 m (E5): 0.05 m toward the treble.
  EXPECT_NEAR(ShoulderShiftX(0.35, 0.27, 0.76, Side::kLeft, o), 0.05, 1e-12);
  // The right arm mirrored: keys down to 0.40 m from a shoulder at 0.80 m.
  EXPECT_NEAR(ShoulderShiftX(0.80, 0.40, 0.90, Side::kRight, o), -0.04, 1e-12);
  EXPECT_EQ(ShoulderShiftX(0.35, 0.20, 0.70, Side::kLeft, o), 0.0);            // all within reach
  EXPECT_NEAR(ShoulderShiftX(0.35, 0.30, 1.00, Side::kLeft, o), 0.10, 1e-12);  // capped
  // The low keys limit it: 0.35 − 0.50 = −0.15 m must stay within 0.50 m of the shoulder.
  EXPECT_NEAR(ShoulderShiftX(0.35, -0.12, 0.76, Side::kLeft, o), 0.03, 1e-12);
  // Keys beyond the outward reach alone: away from the midline.
  EXPECT_NEAR(ShoulderShiftX(0.80, 0.60, 1.32, Side::kRight, o), 0.02, 1e-12);
}

TEST(ShoulderPlacementTest, PlacedArmMovesOnlyItsShoulder) {
  scores::Performance p;
  p.notes = {MakeNote(40, 0.0, 0.5, 5, Hand::kLeft), MakeNote(76, 0.5, 1.0, 1, Hand::kLeft),
             MakeNote(72, 0.0, 1.0, 1)};
  const Keyboard& kb = DefaultKeyboard();
  const ArmModel base_left(ArmModelOptions{}, Side::kLeft);
  const ArmModel left(PlacedArmOptions({}, Side::kLeft, p.notes, kb), Side::kLeft);
  const ArmModel right(PlacedArmOptions({}, Side::kRight, p.notes, kb), Side::kRight);
  const double shift =
      ShoulderShiftX(base_left.p_KS().x(), kb.key(40).centre_x, kb.key(76).centre_x, Side::kLeft);
  EXPECT_GT(shift, 0.0);
  EXPECT_NEAR((left.p_KS() - base_left.p_KS() - Eigen::Vector3d(shift, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((right.p_KS() - ArmModel(ArmModelOptions{}, Side::kRight).p_KS()).norm(), 0, 1e-12);
}

TEST(KeyPosesTest, FloorReachesInFrontOfTheKeys) {
  const Keyboard& kb = DefaultKeyboard();
  EXPECT_EQ(FloorBelow(kb, 0.55, -0.02, 0.0, 0.03), 0.0);       // on C4
  EXPECT_EQ(FloorBelow(kb, 0.55, 0.01, 0.0, 0.03), 0.0);        // over the key slip
  EXPECT_EQ(FloorBelow(kb, 0.55, 0.05, 0.0, 0.03), -INFINITY);  // in front of it
  EXPECT_EQ(FloorBelow(kb, kb.key(61).centre_x, -0.08, 0.0, 0.03), kb.key(61).top_y);  // C#4
}

// Just in front of a black key's front end the floor is that key's top: a pad held there at
// the white tops' height clips the key's corner as it moves back (the corpus Für Elise, method
// B group a: the little finger pressed D#5 for 2 ms on its way to E5, a 144 ms early onset).
TEST(KeyPosesTest, FloorInFrontOfABlackKeyIsItsTop) {
  const Keyboard& kb = DefaultKeyboard();
  const Key& ds5 = kb.key(75);
  const double front = ds5.front_z;  // its front end, −55 mm
  EXPECT_EQ(KeyTopBelow(kb, ds5.centre_x, front + 0.002, 0.008), ds5.top_y);
  EXPECT_EQ(KeyTopBelow(kb, ds5.centre_x, front - 0.01, 0.008), ds5.top_y);  // on it
  // Farther in front than the slack: the white key's top.
  EXPECT_EQ(KeyTopBelow(kb, ds5.centre_x, front + 0.009, 0.008), 0.0);
  // With no slack, only the key under the point (the white key's front part, past the gap).
  EXPECT_EQ(KeyTopBelow(kb, ds5.centre_x, front + 0.002, 0.0), 0.0);
}

// A key struck again by another finger (2 then 1 on A4): the finger that let it go does not
// wait over it while the other comes down on it (two pads at one point made the IK jump).
TEST(KeyFramesTest, AFingerThatLetAKeyGoMakesWayForTheNextOnIt) {
  scores::Performance p;
  p.notes = {MakeNote(69, 0.0, 0.2, 2), MakeNote(69, 0.25, 0.5, 1)};
  const std::vector<KeyFrame> frames =
      PlanKeyFrames(p, Hand::kRight, DefaultKeyboard(), KeyFrameOptions{});
  // Finger 2 lets go at 0.2 and would wait over A4 at 0.23, when 1 is on its way down (pre-keying
  // from 0.225, half way between the release and the onset).
  EXPECT_EQ(At(frames, 0.225, 1).role, FingerRole::kPreKeying);
  EXPECT_EQ(At(frames, 0.23, 1).role, FingerRole::kPreKeying);
  EXPECT_EQ(At(frames, 0.23, 2).role, FingerRole::kFree);
  for (const KeyFrame& f : frames)
    for (const FingerTarget& a : f.fingers)
      for (const FingerTarget& b : f.fingers)
        if (&a != &b && a.role == FingerRole::kReleased) {
          EXPECT_FALSE(b.role != FingerRole::kFree && b.pitch == a.pitch) << f.time_s;
        }
  // A release with nothing else on the key still lifts the finger over it.
  EXPECT_EQ(At(frames, 0.53, 1).role, FingerRole::kReleased);
}

// The hands in turn on one key (Für Elise's bars 13–15): the right hand's 5 lets E5 go at 0.5
// and the left thumb strikes it at 0.8 (pre-keying from 0.7). The right finger is free at its
// lift (0.53), not waiting over E5 where the left hand comes; a left onset later than
// other_hand_s past that leaves it waiting, and so does one on another key.
TEST(KeyFramesTest, AFingerThatLetAKeyGoMakesWayForTheOtherHand) {
  const KeyFrameOptions o;
  ASSERT_NEAR(o.other_hand_s, 0.3, 1e-12);
  const auto lifted = [&](double left_onset_s, int left_pitch) {
    scores::Performance p;
    p.notes = {MakeNote(76, 0.2, 0.5, 5),
               MakeNote(left_pitch, left_onset_s, left_onset_s + 0.2, 1, Hand::kLeft)};
    return At(PlanKeyFrames(p, Hand::kRight, DefaultKeyboard(), o), 0.53, 5).role;
  };
  EXPECT_EQ(lifted(0.8, 76), FingerRole::kFree);
  // Its window opens pre_keying_s + other_hand_s = 0.4 s before its onset: 0.53 + 0.4 = 0.93.
  EXPECT_EQ(lifted(0.92, 76), FingerRole::kFree);
  EXPECT_EQ(lifted(0.94, 76), FingerRole::kReleased);
  EXPECT_EQ(lifted(0.8, 75), FingerRole::kReleased);
  // The left thumb striking E5 just after the lift (0.54): free too.
  EXPECT_EQ(lifted(0.54, 76), FingerRole::kFree);
  // The left hand's own frames are the left hand's: its thumb lifts over E5 as before.
  scores::Performance p;
  p.notes = {MakeNote(76, 0.2, 0.5, 5), MakeNote(76, 0.8, 1.0, 1, Hand::kLeft)};
  EXPECT_EQ(At(PlanKeyFrames(p, Hand::kLeft, DefaultKeyboard(), o), 1.03, 1).role,
            FingerRole::kReleased);
}

// One finger plays C4, E4, G4 legato (group a: no pre-keying): it travels over D4 and F4, and
// every key goes down within a millisecond of its onset.
TEST(MotionMetricsTest, OneFingerLegatoLineTravelsAboveTheKeys) {
  scores::Performance p;
  p.notes = {MakeNote(60, 0.5, 1.0, 2), MakeNote(64, 1.0, 1.5, 2), MakeNote(67, 1.5, 2.0, 2)};
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  for (IkMethod method : {IkMethod::kSimple, IkMethod::kWeightedPrior}) {
    MotionOptions o;
    o.key_frames.pre_keying = false;
    o.key_poses.ik.method = method;
    const BuiltMotion built = BuildMotion(p, left, right, DefaultKeyboard(), o);
    const MotionMetrics m =
        ComputeMotionMetrics(built.motion, p.notes, left, right, DefaultKeyboard());
    EXPECT_EQ(m.false_presses, 0) << ToString(method);
    EXPECT_EQ(m.missed_notes, 0) << ToString(method);
    EXPECT_LT(m.max_abs_onset_error_s, 1e-3) << ToString(method);
    // Each key rises 50 ms early, 30 ms of it scored: 2 × 30 ms of 1.5 s pressed, F1 ≈ 0.98.
    EXPECT_GE(m.f1, 0.98) << ToString(method);
    // The finger lets each key go finger_transfer_s before the next onset.
    EXPECT_NEAR(PlayedReleases(p, o.key_frames)[0], 1.0 - o.key_frames.finger_transfer_s, 1e-12);
  }
}

// A key at its bottom only for a moment at its onset (the pad comes up 2.5 % of the dip 1.5 ms
// later and down again 20 ms after): it reached the bottom at the onset, between two points of
// the 2 ms search grid, which once timed it at the next pose, 17 ms late.
TEST(MotionMetricsTest, OnsetAtAKeyPoseBetweenTheGridPoints) {
  const Keyboard& keyboard = DefaultKeyboard();
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  const Eigen::Vector3d strike = keyboard.StrikePoint(64, {3, {}});
  IkOptions ik;
  ik.method = IkMethod::kSimple;
  ik.tolerance_m = 1e-7;
  JointVector q = right.q_b();
  ArmTrack track;
  const std::vector<std::pair<double, Eigen::Vector3d>> pads = {
      {0.49, strike + Eigen::Vector3d(0, 0.003, 0)},
      {0.50, keyboard.PressedPoint(64, strike, 1.0)},
      {0.5015, keyboard.PressedPoint(64, strike, 0.975)},
      {0.52, keyboard.PressedPoint(64, strike, 1.0)}};
  for (const auto& [t, p] : pads) {
    KeyPoseTargets targets;
    targets.p_KF[2] = p;
    const IkResult r = SolveKeyPose(right, targets, q, ik);
    ASSERT_EQ(r.status, IkStatus::kConverged);
    q = r.q;
    track.time_s.push_back(t);
    track.q.push_back(q);
    track.residual_m.push_back(r.residual_m);
    track.status.push_back(r.status);
  }
  ArmTrack rest;
  rest.time_s = {0.0, 1.0};
  rest.q = {left.q_b(), left.q_b()};
  rest.residual_m = {0, 0};
  rest.status = {IkStatus::kConverged, IkStatus::kConverged};
  const Motion motion(rest, track, Interpolation::kLinear);
  // The key's earlier note starts the search at 0.3791 s: grid points at 0.4991 and 0.5011 s.
  const std::vector<scores::Note> notes = {MakeNote(64, 0.1, 0.3791, 3), MakeNote(64, 0.5, 0.9, 3)};
  const MotionMetrics m = ComputeMotionMetrics(motion, notes, left, right, keyboard);
  const auto second =
      std::find_if(m.onset_errors.begin(), m.onset_errors.end(),
                   [](const MotionMetrics::NoteTiming& n) { return n.onset_s > 0.4; });
  ASSERT_NE(second, m.onset_errors.end());
  EXPECT_LE(second->error_s, 0.0);
  EXPECT_GT(second->error_s, -1e-3);
}

// `model`'s arm at q_b from 0 to 2 s.
ArmTrack StillTrack(const ArmModel& model) {
  ArmTrack t;
  t.time_s = {0.0, 2.0};
  t.q = {model.q_b(), model.q_b()};
  t.residual_m = {0, 0};
  t.status = {IkStatus::kConverged, IkStatus::kConverged};
  return t;
}

TEST(MotionMetricsTest, ArmsAtRestPlayNothing) {
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  const Motion motion(StillTrack(left), StillTrack(right), Interpolation::kLinear);
  const std::vector<scores::Note> notes = {MakeNote(60, 0.5, 1.0, 1)};
  const MotionMetrics m = ComputeMotionMetrics(motion, notes, left, right, DefaultKeyboard());
  EXPECT_EQ(m.frames, 121);
  EXPECT_EQ(m.true_positives, 0);
  EXPECT_EQ(m.recall, 0.0);
  EXPECT_EQ(m.missed_notes, 1);
  EXPECT_NEAR(m.peak_fingertip_speed_mps, 0.0, 1e-9);
  EXPECT_NEAR(m.mean_squared_jerk, 0.0, 1e-9);
  EXPECT_NEAR(m.mean_prior_energy, 0.0, 1e-12);  // E(q_b) = 0, Eq. (7)
  EXPECT_NEAR(m.peak_arm_speed_rad_s, 0.0, 1e-9);
  EXPECT_EQ(m.arm_snaps, 0);
}

// The right elbow turns 0.3 rad over 1 s, then 0.4 rad within 2 ms: at 60 fps the slow turn is
// 0.3 rad/s, the jump 0.4 rad in the one frame step that holds it (24 rad/s), a snap; the wrist's
// 0.5 rad over the first second is 0.5 rad/s. Only the arm joints count: the fingers' 2 rad in
// the same 2 ms are not a snap.
TEST(MotionMetricsTest, ArmSpeedIsTheFastestArmJointAndCountsSnaps) {
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  ArmTrack moving;
  const JointVector q0 = right.q_b();
  JointVector q1 = q0;
  q1[kElbowFlexion] += 0.3;
  q1[kWristFlexion] -= 0.5;
  JointVector q2 = q1;
  q2[kElbowFlexion] += 0.4;
  q2[FingerFirstJoint(3) + 2] += 2.0;  // the middle finger's PIP
  moving.time_s = {0.0, 1.0, 1.002, 2.0};
  moving.q = {q0, q1, q2, q2};
  moving.residual_m = {0, 0, 0, 0};
  moving.status = std::vector<IkStatus>(4, IkStatus::kConverged);
  const Motion motion(StillTrack(left), moving, Interpolation::kLinear);
  const MotionMetrics m = ComputeMotionMetrics(motion, {}, left, right, DefaultKeyboard());
  EXPECT_NEAR(m.peak_arm_speed_rad_s, 0.4 * 60, 1e-6);
  EXPECT_EQ(m.arm_snaps, 1);
  // The step that holds the jump: from the frame at 1.0 s to the next (61 · 1/60 s).
  EXPECT_EQ(m.peak_arm_side, Side::kRight);
  EXPECT_EQ(m.peak_arm_joint, kElbowFlexion);
  EXPECT_NEAR(m.peak_arm_time_s, 61.0 / 60, 1e-9);
  MetricsOptions slow;
  slow.arm_snap_rad_s = 0.4;  // the wrist's 60 steps at 0.5 rad/s count too, not the elbow's 0.3
  EXPECT_EQ(ComputeMotionMetrics(motion, {}, left, right, DefaultKeyboard(), slow).arm_snaps, 61);
}

// The right index finger takes another shape for the same pad within 2 ms (its DIP 0.8 rad
// further bent, its MCP and PIP solved to keep the pad where it was): a flip, one step at 60 fps
// (48 rad/s for the DIP).
// The same jump of the DIP alone moves the pad, and is no flip.
TEST(MotionMetricsTest, AFingerTurningFastWithItsPadStillIsAFlip) {
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  const int index = FingerFirstJoint(2);
  const JointVector q0 = right.q_b();
  ArmData data;
  ForwardKinematics(right, q0, &data);
  const Eigen::Vector3d pad = data.p_KP[1];
  // The MCP and PIP that put the pad back with the DIP bent further (Gauss-Newton, the
  // Jacobian by central differences; the three axes are parallel, so the pad has one shape
  // for each DIP angle near this one).
  JointVector q1 = q0;
  q1[index + 3] += 0.8;
  const auto pad_at = [&](const JointVector& q) {
    ForwardKinematics(right, q, &data);
    return Eigen::Vector3d(data.p_KP[1]);
  };
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Matrix<double, 3, 2> jacobian;
    for (int c = 0; c < 2; ++c) {
      JointVector plus = q1, minus = q1;
      plus[index + 1 + c] += 1e-6;
      minus[index + 1 + c] -= 1e-6;
      jacobian.col(c) = (pad_at(plus) - pad_at(minus)) / 2e-6;
    }
    const Eigen::Vector2d step =
        jacobian.colPivHouseholderQr().solve(Eigen::Vector3d(pad - pad_at(q1)));
    q1[index + 1] += step[0];
    q1[index + 2] += step[1];
  }
  ASSERT_LT((pad_at(q1) - pad).norm(), 1e-7);
  ASSERT_GT((q1 - q0).cwiseAbs().maxCoeff(), 0.7);
  const auto flips = [&](const JointVector& q_after) {
    ArmTrack track;
    track.time_s = {0.0, 1.0, 1.002, 2.0};
    track.q = {q0, q0, q_after, q_after};
    track.residual_m = {0, 0, 0, 0};
    track.status = std::vector<IkStatus>(4, IkStatus::kConverged);
    const Motion motion(StillTrack(left), track, Interpolation::kLinear);
    return ComputeMotionMetrics(motion, {}, left, right, DefaultKeyboard()).finger_flips;
  };
  EXPECT_EQ(flips(q1), 1);
  JointVector bent = q0;
  bent[index + 3] += 0.8;
  EXPECT_GT((pad_at(bent) - pad).norm(), 0.005);
  EXPECT_EQ(flips(bent), 0);
  EXPECT_EQ(flips(q0), 0);
}

// q_b has the forearm's pronation on its upper limit (80°, palm down): every frame of both arms.
// The right wrist goes onto its ulnar limit at 1 s and stays there to 2 s: 61 of the 121 frames
// at 60 fps (1.0 … 2.0 s); 0.4° off the limit is on it, 0.6° is not (on_limit_rad 0.5°).
TEST(MotionMetricsTest, CountsTheFramesWithAJointOnALimit) {
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  const double degree = std::numbers::pi / 180;
  const auto on_limit = [&](double off_rad) {
    JointVector ulnar = right.q_b();
    ulnar[kWristDeviation] = right.lower()[kWristDeviation] + off_rad;
    ArmTrack track;
    track.time_s = {0.0, 0.999, 1.0, 2.0};
    track.q = {right.q_b(), right.q_b(), ulnar, ulnar};
    track.residual_m = {0, 0, 0, 0};
    track.status = std::vector<IkStatus>(4, IkStatus::kConverged);
    const Motion motion(StillTrack(left), track, Interpolation::kLinear);
    return ComputeMotionMetrics(motion, {}, left, right, DefaultKeyboard());
  };
  const MotionMetrics m = on_limit(0.4 * degree);
  ASSERT_EQ(m.frames, 121);
  EXPECT_EQ(m.on_limit[1][kWristDeviation].lower, 61);
  EXPECT_EQ(m.on_limit[1][kWristDeviation].upper, 0);
  EXPECT_EQ(m.on_limit[0][kWristDeviation].lower, 0);
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(m.on_limit[s][kForearmPronation].upper, 121);
    EXPECT_EQ(m.on_limit[s][kElbowFlexion].lower + m.on_limit[s][kElbowFlexion].upper, 0);
  }
  EXPECT_EQ(m.limit_violations, 0);
  EXPECT_EQ(on_limit(0.6 * degree).on_limit[1][kWristDeviation].lower, 0);
}

}  // namespace
}  // namespace ph::solver
