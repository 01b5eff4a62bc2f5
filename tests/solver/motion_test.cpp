// Key frames, key poses, Motion sampling, key depression and metrics (solver/key_frames.h …).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
  EXPECT_NEAR(pre.p_KF.y(), kb.key(60).top_y + 0.003, 1e-12);  // y_over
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
  // 0.54 − 0.1 = 0.44 is before finger 2's release at 0.5: the middle of 0.5 and 0.54.
  EXPECT_EQ(At(frames, 0.52, 2).role, FingerRole::kPreKeying);
  EXPECT_EQ(At(frames, 0.52, 2).pitch, 64);
  EXPECT_EQ(At(frames, 0.5, 2).role, FingerRole::kHolding);
  EXPECT_EQ(At(frames, 0.5, 2).pitch, 62);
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

TEST(MotionMetricsTest, ArmsAtRestPlayNothing) {
  const ArmModel left(ArmModelOptions{}, Side::kLeft), right(ArmModelOptions{}, Side::kRight);
  auto still = [](const ArmModel& model) {
    ArmTrack t;
    t.time_s = {0.0, 2.0};
    t.q = {model.q_b(), model.q_b()};
    t.residual_m = {0, 0};
    t.status = {IkStatus::kConverged, IkStatus::kConverged};
    return t;
  };
  const Motion motion(still(left), still(right), Interpolation::kLinear);
  const std::vector<scores::Note> notes = {MakeNote(60, 0.5, 1.0, 1)};
  const MotionMetrics m = ComputeMotionMetrics(motion, notes, left, right, DefaultKeyboard());
  EXPECT_EQ(m.frames, 121);
  EXPECT_EQ(m.true_positives, 0);
  EXPECT_EQ(m.recall, 0.0);
  EXPECT_EQ(m.missed_notes, 1);
  EXPECT_NEAR(m.peak_fingertip_speed_mps, 0.0, 1e-9);
  EXPECT_NEAR(m.mean_squared_jerk, 0.0, 1e-9);
  EXPECT_NEAR(m.mean_prior_energy, 0.0, 1e-12);  // E(q_b) = 0, Eq. (7)
}

}  // namespace
}  // namespace ph::solver
