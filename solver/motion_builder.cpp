// Runs the key-frame planner and the key-pose IK for each hand and assembles the Motion.
#include "solver/motion_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/check.h"
#include "solver/hand_clearance.h"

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
  std::array<std::vector<KeyFrame>, 2> planned, frames;
  std::array<std::vector<KeyPose>, 2> poses;
  for (int s = 0; s < 2; ++s) {
    const scores::Hand hand = s == 0 ? scores::Hand::kLeft : scores::Hand::kRight;
    planned[s] = PlanKeyFrames(performance, hand, keyboard, options.key_frames, &side_warnings[s]);
    // The rest pose with every pad lifted clear of the keys first: a frame with no targets.
    KeyFrame rest;
    rest.time_s = (planned[s].empty() ? 0.0 : planned[s].front().time_s) - kLeadInS;
    planned[s].insert(planned[s].begin(), rest);
  }
  // SolveKeyPoses inserts the in-between frames into its copy; a second solve of a hand starts
  // again from the planned ones, and its warnings replace the first's.
  const std::array<size_t, 2> planning_warnings = {side_warnings[0].size(),
                                                   side_warnings[1].size()};
  const auto solve = [&](int s, const OtherHand* other) {
    const ArmModel& model = s == 0 ? left : right;
    side_warnings[s].resize(planning_warnings[s]);
    frames[s] = planned[s];
    poses[s] = SolveKeyPoses(model, keyboard, &frames[s], model.q_b(), options.key_poses,
                             &side_warnings[s], other);
  };
  const auto hand_of = [&](int s) {
    ArmTrack track = Track(poses[s]);
    return OtherHand(s == 0 ? left : right, std::move(track.time_s), std::move(track.q));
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
  for (const HandsOverlap& o : FindHandsOverlaps(motion, left, right, keyboard)) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the hands are inside each other from %.3f s to %.3f s (by up to %.0f mm at "
                  "%.3f s)",
                  o.first_s, o.last_s, 1e3 * o.deepest_m, o.deepest_s);
    motion.warnings.push_back(text);
  }
  return {std::move(motion), std::move(frames), std::move(poses)};
}

std::vector<HandsOverlap> FindHandsOverlaps(const Motion& motion, const ArmModel& left,
                                            const ArmModel& right, const Keyboard& keyboard,
                                            const HandsOverlapOptions& options) {
  PH_CHECK(left.side() == Side::kLeft && right.side() == Side::kRight);
  PH_CHECK(options.step_s > 0 && options.merge_s >= 0);
  const HandClearance left_hand(left, keyboard), right_hand(right, keyboard);
  std::vector<HandsOverlap> found;
  const double start = motion.start_s(), end = motion.end_s();
  const long samples = std::lround(std::floor((end - start) / options.step_s));
  for (long i = 0; i <= samples; ++i) {
    const double t = start + static_cast<double>(i) * options.step_s;
    const double depth = left_hand.HandsDepth(motion.Sample(Side::kLeft, t), right_hand,
                                              motion.Sample(Side::kRight, t));
    if (!(depth > options.threshold_m)) continue;
    if (found.empty() || t - found.back().last_s > options.merge_s) found.push_back({t, t, t, 0});
    HandsOverlap& o = found.back();
    o.last_s = t;
    if (depth > o.deepest_m) {
      o.deepest_m = depth;
      o.deepest_s = t;
    }
  }
  return found;
}

}  // namespace ph::solver
