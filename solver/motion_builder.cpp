// Runs the key-frame planner and the key-pose IK for each hand and assembles the Motion.
#include "solver/motion_builder.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ph::solver {
namespace {

// Seconds before its first key frame at which an arm is in its settled rest pose.
constexpr double kLeadInS = 0.5;

ArmTrack Track(const std::vector<KeyPose>& poses) {
  ArmTrack track;
  for (const KeyPose& p : poses) {
    track.time_s.push_back(p.time_s);
    track.q.push_back(p.q);
    track.residual_m.push_back(p.residual_m);
    track.status.push_back(p.status);
  }
  return track;
}

}  // namespace

ArmModelOptions PlacedArmOptions(const ArmModelOptions& arm, Side side,
                                 const std::vector<scores::Note>& notes, const Keyboard& keyboard,
                                 const ShoulderShiftOptions& shift) {
  const scores::Hand hand = side == Side::kLeft ? scores::Hand::kLeft : scores::Hand::kRight;
  double lowest = INFINITY, highest = -INFINITY;
  for (const scores::Note& n : notes) {
    if (n.hand != hand || !Keyboard::HasKey(n.pitch)) continue;
    lowest = std::min(lowest, keyboard.key(n.pitch).centre_x);
    highest = std::max(highest, keyboard.key(n.pitch).centre_x);
  }
  ArmModelOptions placed = arm;
  if (lowest > highest) return placed;
  const double x = ShoulderPosition(arm.placement, arm.stature_m, side).x();
  // The left arm is mirrored through centre_x_m: moving that plane moves this shoulder alike.
  placed.placement.centre_x_m += ShoulderShiftX(x, lowest, highest, side, shift);
  return placed;
}

BuiltMotion BuildMotion(const scores::Performance& performance, const ArmModel& left,
                        const ArmModel& right, const Keyboard& keyboard,
                        const MotionOptions& options) {
  PH_CHECK(left.side() == Side::kLeft && right.side() == Side::kRight);
  std::array<std::vector<std::string>, 2> side_warnings;  // the left's first, as before
  std::array<std::vector<KeyFrame>, 2> frames;
  std::array<std::vector<KeyPose>, 2> poses;
  const auto solve = [&](int s, const OtherHand* other) {
    const scores::Hand hand = s == 0 ? scores::Hand::kLeft : scores::Hand::kRight;
    std::vector<std::string>& warnings = side_warnings[s];
    warnings.clear();
    frames[s] = PlanKeyFrames(performance, hand, keyboard, options.key_frames, &warnings);
    const double first_s = frames[s].empty() ? 0.0 : frames[s].front().time_s;
    const ArmModel& model = s == 0 ? left : right;
    // The rest pose with every pad lifted clear of the keys: a frame with no targets.
    std::vector<KeyFrame> all;
    all.reserve(frames[s].size() + 1);
    KeyFrame rest;
    rest.time_s = first_s - kLeadInS;
    all.push_back(rest);
    all.insert(all.end(), frames[s].begin(), frames[s].end());
    poses[s] =
        SolveKeyPoses(model, keyboard, &all, model.q_b(), options.key_poses, &warnings, other);
    frames[s] = std::move(all);
  };
  const auto hand_of = [&](int s) {
    std::vector<double> time_s;
    std::vector<JointVector> q;
    for (const KeyPose& p : poses[s]) {
      time_s.push_back(p.time_s);
      q.push_back(p.q);
    }
    return OtherHand(s == 0 ? left : right, std::move(time_s), std::move(q));
  };
  // Each hand alone; or, keeping the hands apart (ClearanceOptions::hands_apart), the right
  // first, the left around it, and the right again around that left, so that both give way.
  solve(1, nullptr);
  if (options.key_poses.hand_clearance && options.key_poses.clearance.hands_apart) {
    const OtherHand first_right = hand_of(1);
    solve(0, &first_right);
    const OtherHand settled_left = hand_of(0);
    solve(1, &settled_left);
  } else {
    solve(0, nullptr);
  }
  Motion motion(Track(poses[0]), Track(poses[1]), options.interpolation);
  motion.warnings = std::move(side_warnings[0]);
  motion.warnings.insert(motion.warnings.end(), side_warnings[1].begin(), side_warnings[1].end());
  return {std::move(motion), std::move(frames), std::move(poses)};
}

}  // namespace ph::solver
