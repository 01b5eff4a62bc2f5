// Solves the key poses of one hand: targets from the key frames, free pads kept above the keys,
// and in-between frames where interpolation would drag a pad through a key.
#include "solver/key_poses.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>

#include "core/check.h"
#include "solver/key_poses_solver.h"
#include "solver/kinematics.h"
#include "solver/motion.h"

namespace ph::solver {

double KeyTopBelow(const Keyboard& keyboard, double x, double z, double slack_m) {
  const double w = keyboard.options().white_pitch_m;
  double top = -INFINITY;
  for (const Key& key : keyboard.keys()) {
    // Only keys near x can lie under x ± slack.
    if (std::abs(key.centre_x - x) > 1.5 * w || key.top_y <= top) continue;
    // And behind the point: a pad just in front of a black key's front end, below its top,
    // clips the key's corner on its way back (a little finger held there pressed D#5 on its way
    // to E5, Für Elise corpus, method B, group a).
    if (key.ContainsTop(x, z) || key.ContainsTop(x - slack_m, z) ||
        key.ContainsTop(x + slack_m, z) || key.ContainsTop(x, z - slack_m))
      top = key.top_y;
  }
  return top;
}

double FloorBelow(const Keyboard& keyboard, double x, double z, double slack_m,
                  double front_margin_m) {
  const double top = KeyTopBelow(keyboard, x, z, slack_m);
  const double w = keyboard.options().white_pitch_m;
  // In front of the keys: the key slip and the keybed's front rail, at the white tops' height.
  if (z > 0 && z <= front_margin_m && x >= 0 && x <= kNumWhiteKeys * w) return std::max(top, 0.0);
  return top;
}

namespace {

// WorstEntry follows each pad between its check points at this step, m.
constexpr double kSweepStepM = 0.0005;

// The key a finger's target presses (its pad below that key's top), or -1: a pad may enter
// only such a key between two key poses.
int PressedKey(const Keyboard& keyboard, const FingerTarget& target) {
  if (target.role == FingerRole::kFree || !Keyboard::HasKey(target.pitch)) return -1;
  return target.p_KF.y() < keyboard.key(target.pitch).top_y ? target.pitch : -1;
}

// Marks the keys of the frame's fingers that have a target (and are not left out by `dropped`):
// each finger may enter its own.
template <typename Dropped>
void MarkPlayed(const KeyFrame& frame, Dropped dropped, PlayedKeys* played) {
  for (int f = 0; f < kNumFingers; ++f) {
    const FingerTarget& target = frame.fingers[f];
    if (target.role == FingerRole::kFree || dropped(target.role) || !Keyboard::HasKey(target.pitch))
      continue;
    (*played)[target.pitch - kLowestPitch] |= static_cast<std::uint8_t>(1u << f);
  }
}

// The in-between frame at fraction s from fa to fb. A finger that stays put keeps its role; a
// moving one travels the straight line between its two targets in x and z, lifted clear of
// every key under it and of the keys at either end (clearance_m above the highest top within
// slack_m sideways): the straight line from one pressed key to the next runs through the keys
// between them, and a finger changing keys travels above them (it comes out of one key and down
// into the next).
KeyFrame Between(const Keyboard& keyboard, const KeyFrame& fa, const KeyFrame& fb, double s,
                 double clearance_m, double slack_m, double front_margin_m, double strike_s) {
  KeyFrame f;
  f.time_s = (1 - s) * fa.time_s + s * fb.time_s;
  for (int i = 0; i < kNumFingers; ++i) {
    const FingerTarget& a = fa.fingers[i];
    const FingerTarget& b = fb.fingers[i];
    if (a.role == FingerRole::kFree || b.role == FingerRole::kFree) continue;
    const bool same = a.note == b.note && a.p_KF == b.p_KF;
    // Down onto its key (pre-keying to keying) or up from it (releasing): a line over its key.
    // (An in-between target carries the note it travels to, wherever it is.)
    const bool own = a.note == b.note && Keyboard::HasKey(b.pitch) &&
                     keyboard.key(b.pitch).ContainsTop(a.p_KF.x(), a.p_KF.z());
    // Exactly b's target when staying: (1 − s) a + s a is not a in floating point.
    Eigen::Vector3d p = same ? b.p_KF : Eigen::Vector3d((1 - s) * a.p_KF + s * b.p_KF);
    // A strike without pre-keying stays above the keys until strike_s before its onset.
    const bool early_strike = b.role == FingerRole::kKeying &&
                              !(a.role == FingerRole::kPreKeying && a.note == b.note) &&
                              fb.time_s - f.time_s > strike_s;
    if (!own || early_strike) {
      // Over the higher of the two keys too, so that it comes down onto a black key from above.
      double floor = FloorBelow(keyboard, p.x(), p.z(), slack_m, front_margin_m);
      for (int pitch : {a.pitch, b.pitch})
        if (Keyboard::HasKey(pitch)) floor = std::max(floor, keyboard.key(pitch).top_y);
      p.y() = std::max(p.y(), floor + clearance_m);
    }
    // On the way down from a pre-keying frame it is still the paper's approach.
    const FingerRole role = same                                      ? b.role
                            : own && a.role == FingerRole::kPreKeying ? FingerRole::kPreKeying
                                                                      : FingerRole::kTransit;
    f.fingers[i] = {role, b.pitch, b.note, p};
  }
  return f;
}

}  // namespace

namespace key_poses_internal {

std::array<int, kNumFingers> PoseSolver::FreeDropped(KeyFrame* frame) const {
  std::array<int, kNumFingers> let_go;
  let_go.fill(-1);
  for (int f = 0; f < kNumFingers; ++f) {
    FingerTarget& target = frame->fingers[f];
    if (target.role == FingerRole::kFree || !Dropped(drop_, target.role)) continue;
    if (target.role == FingerRole::kHolding) let_go[f] = target.note;
    target = FingerTarget{};
  }
  return let_go;
}

KeyPose PoseSolver::Solve(const KeyFrame& frame, const JointVector& q0) {
  drop_ = kKeepAll;
  KeyPose pose = Solve(frame, q0, kKeepAll);
  bool holds = false, pre = false, released = false, strikes = false;
  for (const FingerTarget& f : frame.fingers) {
    holds |= f.role == FingerRole::kHolding;
    pre |= f.role == FingerRole::kPreKeying;
    released |= f.role == FingerRole::kReleased;
    strikes |= f.role == FingerRole::kKeying || f.role == FingerRole::kPreKeying;
  }
  // A hand only lifting a finger keeps its arm where it can (KeyPoseOptions::
  // lift_max_arm_change_rad).
  if (pose.status == IkStatus::kConverged && released && !strikes && !in_between_ &&
      (options_.hand_clearance || options_.finger_shape) && options_.lift_max_arm_change_rad > 0 &&
      ArmChange(pose.q, q0) > options_.lift_max_arm_change_rad) {
    least_change_ = true;
    KeyPose kept = Solve(frame, q0, kKeepAll);
    least_change_ = false;
    kept.iterations += pose.iterations;
    if (kept.status == IkStatus::kConverged && ArmChange(kept.q, q0) < ArmChange(pose.q, q0) &&
        kept.clearance_depth_m <= pose.clearance_depth_m + options_.clearance.margin_m)
      return kept;
  }
  if (pose.status == IkStatus::kConverged) return pose;
  // A finger that has let its key go need not wait over it: free (and kept clear of the keys),
  // it does not stop the hand from moving on.
  if (released) {
    KeyPose moved = Solve(frame, q0, kDropReleased);
    moved.iterations += pose.iterations;
    if (moved.status == IkStatus::kConverged || moved.residual_m < pose.residual_m) {
      pose = moved;
      drop_ = kDropReleased;
    }
    if (pose.status == IkStatus::kConverged) return pose;
  }
  if (!holds) return pose;
  // A stretch the hand cannot make: let the held keys go (the pedal's job) and approach or
  // strike the next; only when even that fails, let the waiting fingers approach later too.
  // (Delaying the approach instead makes the hand jump at the strike.)
  KeyPose let_go = Solve(frame, q0, kDropHolds);
  Drop drop = kDropHolds;
  if (pre && let_go.status != IkStatus::kConverged) {
    KeyPose later = Solve(frame, q0, kDropAll);
    if (later.status == IkStatus::kConverged || later.residual_m < let_go.residual_m) {
      let_go = later;
      drop = kDropAll;
    }
  }
  let_go.iterations += pose.iterations;
  let_go.released_holds = true;
  if (let_go.status != IkStatus::kConverged && let_go.residual_m >= pose.residual_m) return pose;
  drop_ = drop;
  return let_go;
}

double PoseSolver::ArmChange(const JointVector& q, const JointVector& q0) {
  return (q - q0).head<kWristDeviation + 1>().cwiseAbs().maxCoeff();
}

bool PoseSolver::Dropped(Drop drop, FingerRole role) {
  return (drop >= kDropReleased && role == FingerRole::kReleased) ||
         (drop >= kDropHolds && role == FingerRole::kHolding) ||
         (drop >= kDropAll && role == FingerRole::kPreKeying);
}

KeyPose PoseSolver::Solve(const KeyFrame& frame, const JointVector& q0, Drop drop) {
  KeyPoseTargets targets;
  for (int f = 0; f < kNumFingers; ++f) {
    const FingerRole role = frame.fingers[f].role;
    const bool dropped = Dropped(drop, role);
    if (role != FingerRole::kFree && !dropped) targets.p_KF[f] = frame.fingers[f].p_KF;
  }
  KeyPose pose;
  pose.time_s = frame.time_s;
  // Not at a frame that strikes or approaches a key: its pose sets the pads' way down, and the
  // other hand moved it off the interpolated line (the corpus Für Elise's E5, struck by the left
  // thumb between the right hand's, bottomed 1.6 ms early).
  others_.clear();
  bool strikes = false;
  for (const FingerTarget& t : frame.fingers)
    strikes |= t.role == FingerRole::kKeying || t.role == FingerRole::kPreKeying;
  if (Apart() && !strikes && apart_in_between_) other_hand->At(frame.time_s, &others_);
  PlayedKeys played{};
  // With the whole hand kept clear, a finger's key is no longer its own once let go
  // (KeyPoseOptions::release_extra_m).
  MarkPlayed(
      frame,
      [&](FingerRole role) {
        return Dropped(drop, role) || (options_.hand_clearance && role == FingerRole::kReleased);
      },
      &played);
  IkResult free = Ik(targets, q0);
  pose.iterations = free.iterations;
  // The clearance active set. Pinning a pad at a point keeps it where it was, and usually
  // reaches; in a stretch that point is often out of reach, so only its height is bounded
  // next (x and z free), and when even that fails, lower (only above the key right under the
  // pad, 1 mm).
  KeyPoseTargets pinned;
  const auto pin = [&]() {
    pose.pinned = 0;
    pinned = targets;
    IkResult cleared = Clear(&pinned, free, options_.clearance_m, options_.clearance_slack_m,
                             /*height_only=*/false, &pose);
    for (int lower = 0; lower < 2; ++lower) {
      if (cleared.status != IkStatus::kUnreachable || free.status != IkStatus::kConverged) break;
      pose.pinned = 0;
      pinned = targets;
      cleared =
          Clear(&pinned, free, lower ? std::min(options_.clearance_m, 0.001) : options_.clearance_m,
                lower ? 0.0 : options_.clearance_slack_m, /*height_only=*/true, &pose);
    }
    return cleared;
  };
  // The playing fingers' shape first, so that the free pads are pinned around it; where the
  // pins are then out of reach, the pose goes without it (the notes come first).
  const KeyPoseTargets plain = targets;
  const IkResult unshaped = free;
  free = Shape(&targets, played, free, &pose);
  IkResult result = pin();
  if (result.status == IkStatus::kUnreachable && free.q != unshaped.q) {
    targets = plain;
    free = unshaped;
    result = pin();
  }
  if (options_.hand_clearance && (!in_between_ || movable_ != 0 || !others_.empty())) {
    // The pads pinned above the keys only need to stay that high: the step may move them
    // sideways (a curled finger rolls about its pad to lift its tip and knuckles).
    KeyPoseTargets kept = targets;
    for (int f = 0; f < kNumFingers; ++f) {
      if (targets.p_KF[f]) continue;
      if (pinned.p_KF[f]) kept.y_KF_min[f] = pinned.p_KF[f]->y();
      if (pinned.y_KF_min[f]) kept.y_KF_min[f] = pinned.y_KF_min[f];
    }
    const JointVector unmoved = result.q;
    ClearHand(kept, played, &result, &pose);
    // A finger on its way to or from a key moves out of the keys only as far as the time to
    // that end allows: no jump beside the pose it leaves or reaches.
    for (int f = 0; f < kNumFingers; ++f) {
      if (!(ramped_ >> f & 1)) continue;
      const int j = FingerFirstJoint(f + 1);
      result.q.segment<4>(j) =
          unmoved.segment<4>(j) + ramp_weight_ * (result.q.segment<4>(j) - unmoved.segment<4>(j));
    }
    if (in_between_) StepApart(kept, played, &result, &pose);
  }
  pose.q = result.q;
  pose.status = result.status;
  pose.residual_m = result.residual_m;
  return pose;
}

IkResult PoseSolver::Ik(const KeyPoseTargets& targets, const JointVector& q0, bool restart) {
  IkOptions ik = options_.ik;
  if (in_between_ || least_change_) {
    // An in-between frame corrects the interpolated pose it starts from as little as it can
    // (the least-norm steps of A, or of B's weighted norm for B and D): the prior's pull toward
    // q_b would snap it to whichever arm configuration the prior favours, a jump in time. So
    // does a key frame that only lifts fingers, solved again from the pose before it.
    if (ik.method == IkMethod::kPrior) ik.method = IkMethod::kSimple;
    if (ik.method == IkMethod::kWeightedPrior) ik.method = IkMethod::kWeighted;
  }
  if (in_between_)
    ik.step_tolerance_rad = std::max(ik.step_tolerance_rad, options_.in_between_step_tolerance_rad);
  IkResult result = SolveKeyPose(model_, targets, q0, ik, &ws_);
  // Newton from the previous pose can stall in a corner of the joint box (a joint on its limit
  // holding the arm in a worse configuration) short of a pose that is in reach; the rest pose
  // q_b is a second start before a frame is called out of reach.
  // Not for an in-between frame, which must stay continuous with the poses around it.
  if (result.status == IkStatus::kUnreachable && q0 != model_.q_b() && !in_between_ && restart) {
    const IkResult rest = SolveKeyPose(model_, targets, model_.q_b(), ik, &ws_);
    if (rest.status == IkStatus::kConverged && rest.q.allFinite()) {
      const int iterations = result.iterations;
      result = rest;
      result.iterations += iterations;
    }
  }
  if (result.q.allFinite() && std::isfinite(result.residual_m)) return result;
  result.q = q0.cwiseMax(model_.lower()).cwiseMin(model_.upper());
  result.status = IkStatus::kUnreachable;
  ForwardKinematics(model_, result.q, &data_);
  result.residual_m = 0;
  for (int f = 0; f < kNumFingers; ++f) {
    if (targets.p_KF[f])
      result.residual_m = std::max(result.residual_m, (*targets.p_KF[f] - data_.p_KP[f]).norm());
    else if (targets.y_KF_min[f])
      result.residual_m = std::max(result.residual_m, *targets.y_KF_min[f] - data_.p_KP[f].y());
  }
  return result;
}

void PoseSolver::Accept(const KeyPose& pose) {
  if (!warnings_) return;
  char text[160];
  if (pose.released_holds && pose.status == IkStatus::kConverged) {
    std::snprintf(text, sizeof text, "%s arm: held keys released early at %.3f s (out of reach)",
                  model_.side() == Side::kLeft ? "left" : "right", pose.time_s);
    warnings_->push_back(text);
  }
  if (pose.status != IkStatus::kUnreachable) return;
  std::snprintf(text, sizeof text, "%s arm: key pose at %.3f s unreachable (residual %.1f mm)",
                model_.side() == Side::kLeft ? "left" : "right", pose.time_s,
                1e3 * pose.residual_m);
  warnings_->push_back(text);
}

double PoseSolver::WorstEntry(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb,
                              const KeyPose& b, double* t_worst) {
  double worst = 0;
  auto record = [&](double depth, double s) {
    if (depth <= worst) return;
    worst = depth;
    *t_worst = s;
  };
  // At least interval_checks points, and one every check_spacing_s: a pad can dip into a key
  // and out again between two points far apart.
  int n = std::max(options_.interval_checks,
                   static_cast<int>((fb.time_s - fa.time_s) / options_.check_spacing_s));
  {
    ForwardKinematics(model_, b.q, &data_);
    const std::array<Eigen::Vector3d, kNumPoints> pads_b = data_.p_KP;
    ForwardKinematics(model_, a.q, &data_);
    double travel = 0;
    for (int f = 0; f < kNumFingers; ++f)
      travel = std::max(travel, (data_.p_KP[f] - pads_b[f]).norm());
    n = std::max(n, std::min(64, static_cast<int>(travel / options_.check_travel_m)));
  }
  // Each finger may enter the keys it plays in either frame (not one it has let go). The
  // capsules clear at both ends must stay clear in between (interval_slack_m); one left inside
  // at either end (a playing finger, the palm: ClearHand does not move those) may be in between
  // as deep as at the deeper end, no deeper. Frames with skin in an unplayed key
  // (scene_frame_test), with the capsules inside at an end unchecked → held: Für Elise 119 → 114,
  // K. 545 99 → 92, the chords 481 → 481, the scale 7 → 3, the thumb-under study 26 → 21.
  PlayedKeys played{};
  const int capsules = static_cast<int>(clearance_.capsules().size());
  PH_CHECK(capsules <= 32);
  std::array<double, 32> allowed{};
  if (options_.hand_clearance) {
    const auto let_go = [](FingerRole role) { return role == FingerRole::kReleased; };
    MarkPlayed(fa, let_go, &played);
    MarkPlayed(fb, let_go, &played);
    for (const JointVector* q : {&a.q, &b.q}) {
      ForwardKinematics(model_, *q, &data_);
      for (int c = 0; c < capsules; ++c)
        allowed[c] = std::max(allowed[c], clearance_.Depth(data_, c, played, 0.0).depth_m);
    }
  }
  // Likewise apart from the other hand: the capsules apart from it at both ends (at the times of
  // a and b) stay apart in between.
  std::uint32_t guarded_apart = 0;
  std::vector<PlacedCapsule> others;
  if (Apart()) {
    guarded_apart = (capsules >= 32 ? 0u : 1u << capsules) - 1u;
    for (const KeyPose* p : {&a, &b}) {
      other_hand->At(p->time_s, &others);
      ForwardKinematics(model_, p->q, &data_);
      for (int c = 0; c < capsules; ++c)
        if ((guarded_apart >> c & 1) && clearance_.Overlap(data_, c, others, 0.0).depth_m > 0)
          guarded_apart &= ~(1u << c);
    }
  }
  // The deepest capsule entry and where; the pads' entries come first (they press keys).
  double hand_worst = 0, s_hand = 0.5;
  // The pads at the previous check point (a's pose first), for side entries.
  ForwardKinematics(model_, a.q, &data_);
  std::array<Eigen::Vector3d, kNumFingers> previous;
  std::array<bool, kNumFingers> strike;  // fb strikes the finger's key without a pre-keying fa
  for (int f = 0; f < kNumFingers; ++f) {
    previous[f] = data_.p_KP[f];
    const FingerTarget& ta = fa.fingers[f];
    const FingerTarget& tb = fb.fingers[f];
    strike[f] = tb.role == FingerRole::kKeying &&
                !(ta.role == FingerRole::kPreKeying && ta.note == tb.note);
  }
  // The keys fb strikes must not be at their bottom yet at the pose data_ holds (fraction s): a
  // joint-space path slows into its end pose, and the pad crept down the key's last 0.05 mm
  // over 2 ms (Für Elise, C5 at 20.45 s, method A, group b): the key sounded early.
  const double span = fb.time_s - fa.time_s;
  bool strikes = false;
  auto early_bottom = [&](double s) {
    for (int f = 0; f < kNumFingers; ++f) {
      const FingerTarget& tb = fb.fingers[f];
      if (tb.role != FingerRole::kKeying || !Keyboard::HasKey(tb.pitch)) continue;
      const Key& key = keyboard_.key(tb.pitch);
      const double dip = key.top_y - tb.p_KF.y();
      const double excess = KeyDepression(key, data_.p_KP[f]) - options_.bottom_fraction;
      strikes = true;
      // As a depth (m), so that it competes with the entries.
      if (dip > 0 && excess >= 0) record((excess + 1e-3) * dip, s);
    }
  };
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / (n + 1);
    ForwardKinematics(model_, (1 - s) * a.q + s * b.q, &data_);
    if ((1 - s) * span > options_.onset_tolerance_s) early_bottom(s);
    for (int c = 0; c < capsules && options_.hand_clearance; ++c) {
      const double depth = clearance_.Depth(data_, c, played, 0.0).depth_m -
                           options_.clearance.interval_slack_m - allowed[c];
      if (depth > hand_worst) {
        hand_worst = depth;
        s_hand = s;
      }
    }
    if (guarded_apart != 0) {
      other_hand->At((1 - s) * fa.time_s + s * fb.time_s, &others);
      for (int c = 0; c < capsules; ++c) {
        if (!(guarded_apart >> c & 1)) continue;
        const double depth =
            clearance_.Overlap(data_, c, others, 0.0).depth_m - options_.clearance.interval_slack_m;
        if (depth > hand_worst) {
          hand_worst = depth;
          s_hand = s;
        }
      }
    }
    for (int f = 0; f < kNumFingers; ++f) {
      const Eigen::Vector3d p_end = data_.p_KP[f];
      const Eigen::Vector3d p_start = previous[f];
      previous[f] = p_end;
      const double black_top = keyboard_.options().black_height_m;
      if (p_end.y() >= black_top && p_start.y() >= black_top) continue;
      // A pad held on its key in both frames must stay on it in between.
      const FingerTarget& ta = fa.fingers[f];
      if (ta.role != FingerRole::kFree && ta.note == fb.fingers[f].note &&
          ta.p_KF == fb.fingers[f].p_KF) {
        record((p_end - ta.p_KF).norm() - options_.hold_tolerance_m, s);
        continue;
      }
      // Entering the key it releases or the one it strikes is the finger's job; a released or
      // waiting pad is above its key, and must not go back into it.
      const int pa = PressedKey(keyboard_, fa.fingers[f]);
      const int pb = PressedKey(keyboard_, fb.fingers[f]);
      // The pad's way from the previous check point, every kSweepStepM, not only the check
      // point: a pad passing a black key's front corner is inside it for a millimetre or so,
      // between two check points (a little finger struck E5 through D#5's corner, pressing
      // D#5 for 2 ms: Für Elise corpus, method B, group a).
      const int steps =
          std::max(1, static_cast<int>(std::ceil((p_end - p_start).norm() / kSweepStepM)));
      for (int u = 1; u <= steps; ++u) {
        const double w = static_cast<double>(u) / steps;
        const Eigen::Vector3d p = p_start + w * (p_end - p_start);
        const Eigen::Vector3d before =
            p_start + (static_cast<double>(u - 1) / steps) * (p_end - p_start);
        const double s_p = s - (1 - w) / (n + 1);
        if (p.y() >= black_top) continue;
        for (const Key& key : keyboard_.keys()) {
          if (std::abs(key.centre_x - p.x()) > keyboard_.options().white_pitch_m) continue;
          if (p.y() >= key.top_y || !key.ContainsTop(p.x(), p.z())) continue;
          // The keys it releases and strikes go no deeper than their pressed targets: the pad
          // does not sink into the key bed on the way (a curved path in Cartesian space).
          if (key.pitch == pa || key.pitch == pb) {
            const double bottom = std::min(key.pitch == pa ? fa.fingers[f].p_KF.y() : INFINITY,
                                           key.pitch == pb ? fb.fingers[f].p_KF.y() : INFINITY);
            record(bottom - options_.ik.tolerance_m - p.y(), s_p);
          }
          if (key.pitch == pa) continue;
          // The struck key is entered from above: a pad that was beside it and below its top
          // came in through its side (the front face of a black key), pressing it at once. And,
          // unless the paper's pre-keying frame sets the approach, within the last strike_s
          // before its onset: a key pressed earlier sounds early.
          if (key.pitch == pb &&
              (before.y() >= key.top_y || key.ContainsTop(before.x(), before.z())) &&
              (!strike[f] || (1 - s_p) * (fb.time_s - fa.time_s) <= options_.strike_s))
            continue;
          record(key.top_y - p.y(), s_p);
        }
      }
    }
  }
  // And onset_tolerance_s before the onset, between the check points.
  if (strikes && span > options_.onset_tolerance_s) {
    const double s = 1 - options_.onset_tolerance_s / span;
    ForwardKinematics(model_, (1 - s) * a.q + s * b.q, &data_);
    early_bottom(s);
  }
  if (worst > 0 || hand_worst <= 0) return worst;
  *t_worst = s_hand;
  return hand_worst;
}

void PoseSolver::Refine(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb, const KeyPose& b,
                        int depth, std::vector<KeyFrame>* frames, std::vector<KeyPose>* poses) {
  double s = 0.5;
  if (depth >= options_.max_insertions || fb.time_s - fa.time_s < options_.min_interval_s ||
      WorstEntry(fa, a, fb, b, &s) <= 0)
    return;
  // Solve the in-between frame from the interpolated pose there (not too near either end, so
  // that the intervals shrink geometrically).
  s = std::clamp(s, 0.25, 0.75);
  KeyFrame mid = Between(keyboard_, fa, fb, s, options_.clearance_m, options_.clearance_slack_m,
                         options_.front_margin_m, options_.strike_s);
  in_between_ = true;
  movable_ = 0;
  ramped_ = 0;
  if (options_.hand_clearance) {
    for (int f = 0; f < kNumFingers; ++f) {
      if (fa.fingers[f].role == FingerRole::kFree && fb.fingers[f].role == FingerRole::kFree) {
        movable_ |= 1u << f;
      } else if (options_.free_finger_ramp_s > 0 && mid.fingers[f].role == FingerRole::kFree) {
        movable_ |= 1u << f;
        ramped_ |= 1u << f;
      }
    }
    const double near_end_s = std::min(mid.time_s - fa.time_s, fb.time_s - mid.time_s);
    ramp_weight_ = ramped_ ? std::clamp(near_end_s / options_.free_finger_ramp_s, 0.0, 1.0) : 1.0;
  }
  // A finger free here and at fb has no key to go to before fb: over a long enough interval it
  // may take another shape to come out of a hook (ClearHand), as at a key frame
  // (KeyPoseOptions::reseed_in_between_min_s).
  const unsigned key_frame_reseedable = reseedable;
  reseedable = 0;
  if (fb.time_s - fa.time_s >= options_.reseed_in_between_min_s)
    for (int f = 0; f < kNumFingers; ++f)
      if (mid.fingers[f].role == FingerRole::kFree && fb.fingers[f].role == FingerRole::kFree)
        reseedable |= 1u << f;
  const JointVector q_mid = (1 - s) * a.q + s * b.q;
  KeyPose pose = Solve(mid, q_mid);
  // The shape's floors may swing the arm about the held pads into another configuration, and
  // the next in-between frame back (KeyPoseOptions::finger_shape_in_between_arm_rad): such a
  // frame is solved again without the shape and the smaller swing kept.
  const auto swing = [&](const JointVector& q) { return ArmChange(q, q_mid); };
  // Solved again with `*with` off, the smaller swing kept.
  const auto without = [&](bool* with) {
    *with = false;
    KeyPose other = Solve(mid, q_mid);
    *with = true;
    other.iterations += pose.iterations;
    if (swing(other.q) < swing(pose.q)) pose = other;
  };
  if (options_.finger_shape && options_.finger_shape_in_between &&
      swing(pose.q) > options_.finger_shape_in_between_arm_rad)
    without(&shape_in_between_);
  // Likewise the other hand's capsules, where the hands cannot both keep out
  // (KeyPoseOptions::apart_in_between_arm_rad).
  if (Apart() && swing(pose.q) > options_.apart_in_between_arm_rad) without(&apart_in_between_);
  in_between_ = false;
  movable_ = (1u << kNumFingers) - 1;
  ramped_ = 0;
  reseedable = key_frame_reseedable;
  FreeDropped(&mid);
  Refine(fa, a, mid, pose, depth + 1, frames, poses);
  Accept(pose);
  frames->push_back(mid);
  poses->push_back(pose);
  Refine(mid, pose, fb, b, depth + 1, frames, poses);
}

}  // namespace key_poses_internal

std::vector<KeyPose> SolveKeyPoses(const ArmModel& model, const Keyboard& keyboard,
                                   std::vector<KeyFrame>* frames, const JointVector& q_start,
                                   const KeyPoseOptions& options,
                                   std::vector<std::string>* warnings,
                                   const OtherHand* other_hand) {
  key_poses_internal::PoseSolver solver(model, keyboard, options, warnings);
  solver.other_hand = other_hand;
  std::vector<KeyPose> poses;
  std::vector<KeyFrame> out;
  poses.reserve(frames->size());
  out.reserve(frames->size());
  // Per finger, the note whose held key it let go: it does not take that key again.
  std::array<int, kNumFingers> let_go;
  let_go.fill(-1);
  for (size_t i = 0; i < frames->size(); ++i) {
    KeyFrame frame = (*frames)[i];
    if (options.hand_clearance)
      for (FingerTarget& target : frame.fingers)
        if (target.role == FingerRole::kReleased) target.p_KF.y() += options.release_extra_m;
    solver.reseedable = 0;
    for (int f = 0; f < kNumFingers; ++f) {
      const auto free_in = [&](size_t k) {
        return k >= frames->size() || (*frames)[k].fingers[f].role == FingerRole::kFree;
      };
      if (free_in(i) && free_in(i + 1) && (i == 0 || free_in(i - 1))) solver.reseedable |= 1u << f;
    }
    for (int f = 0; f < kNumFingers; ++f) {
      FingerTarget& target = frame.fingers[f];
      if (target.note >= 0 && target.note == let_go[f] &&
          (target.role == FingerRole::kHolding || target.role == FingerRole::kReleased))
        target = FingerTarget{};
    }
    const KeyPose pose = solver.Solve(frame, poses.empty() ? q_start : poses.back().q);
    const std::array<int, kNumFingers> dropped = solver.FreeDropped(&frame);
    for (int f = 0; f < kNumFingers; ++f)
      if (dropped[f] >= 0) let_go[f] = dropped[f];
    if (!poses.empty()) {
      const KeyFrame a_frame = out.back();
      const KeyPose a_pose = poses.back();
      solver.Refine(a_frame, a_pose, frame, pose, 0, &out, &poses);
    }
    solver.Accept(pose);
    poses.push_back(pose);
    out.push_back(frame);
  }
  *frames = std::move(out);
  return poses;
}

}  // namespace ph::solver
