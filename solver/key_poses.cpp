// Solves the key poses of one hand: targets from the key frames, free pads kept above the keys,
// and in-between frames where interpolation would drag a pad through a key.
#include "solver/key_poses.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/kinematics.h"
#include "solver/motion.h"

namespace ph::solver {

double KeyTopBelow(const Keyboard& keyboard, double x, double z, double slack_m) {
  const double w = keyboard.options().white_pitch_m;
  double top = -INFINITY;
  for (const Key& key : keyboard.keys()) {
    // Only keys near x can lie under x ± slack.
    if (std::abs(key.centre_x - x) > 1.5 * w || key.top_y <= top) continue;
    if (key.ContainsTop(x, z) || key.ContainsTop(x - slack_m, z) || key.ContainsTop(x + slack_m, z))
      top = key.top_y;
  }
  return top;
}

namespace {

KeyFrame Between(const KeyFrame& fa, const KeyFrame& fb, double s);

class PoseSolver {
 public:
  PoseSolver(const ArmModel& model, const Keyboard& keyboard, const KeyPoseOptions& options,
             std::vector<std::string>* warnings)
      : model_(model), keyboard_(keyboard), options_(options), warnings_(warnings) {}

  // The frame's pose; an unreachable one is retried without its waiting (pre-keying) fingers,
  // then without its held keys.
  KeyPose Solve(const KeyFrame& frame, const JointVector& q0);
  enum Drop { kKeepAll, kDropPreKeying, kDropHolds };
  KeyPose Solve(const KeyFrame& frame, const JointVector& q0, Drop drop);
  // SolveKeyPose from q0, and from q_b when q0 does not reach; guarded: a non-finite pose
  // (an IK defect, fixed, once seen with method B) is reported as unreachable at the start
  // pose instead of poisoning the following frames.
  IkResult Ik(const KeyPoseTargets& targets, const JointVector& q0);
  // The clearance active set from `result` (solved for `targets`): pin every free pad lower
  // than clearance_m over the keys within slack_m at its (x, z) at that height, or with
  // `height_only` bound its height alone (KeyPoseTargets::y_KF_min, x and z free), and
  // re-solve, max_clearance_passes times.
  IkResult Clear(KeyPoseTargets targets, IkResult result, double clearance_m, double slack_m,
                 bool height_only, KeyPose* pose);
  // Records a pose kept in the motion: an unreachable one becomes a warning.
  void Accept(const KeyPose& pose);
  // Appends the in-between frames and poses that (a, b) needs, in time order, bisecting where
  // a pad enters a key it should not, down to max_insertions levels.
  void Refine(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb, const KeyPose& b, int depth,
              std::vector<KeyFrame>* frames, std::vector<KeyPose>* poses);
  // The deepest entry (m) of a pad into a key its finger targets in neither frame, over the
  // interior check points of the linear interpolation from a to b, and where it is.
  double WorstEntry(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb, const KeyPose& b,
                    double* t_worst);

 private:
  const ArmModel& model_;
  const Keyboard& keyboard_;
  const KeyPoseOptions& options_;
  std::vector<std::string>* warnings_;
  IkWorkspace ws_;
  ArmData data_;
  bool in_between_ = false;  // solving an in-between frame
};

KeyPose PoseSolver::Solve(const KeyFrame& frame, const JointVector& q0) {
  KeyPose pose = Solve(frame, q0, kKeepAll);
  if (pose.status == IkStatus::kConverged) return pose;
  bool holds = false, pre = false;
  for (const FingerTarget& f : frame.fingers) {
    holds |= f.role == FingerRole::kHolding;
    pre |= f.role == FingerRole::kPreKeying;
  }
  if (!holds) return pose;
  // A stretch the hand cannot make: first let the waiting fingers approach later, then let
  // the held keys go (the pedal's job) and strike.
  if (pre) {
    KeyPose later = Solve(frame, q0, kDropPreKeying);
    if (later.status == IkStatus::kConverged) return later;
  }
  KeyPose released = Solve(frame, q0, kDropHolds);
  released.iterations += pose.iterations;
  released.released_holds = true;
  return released.status == IkStatus::kConverged || released.residual_m < pose.residual_m ? released
                                                                                          : pose;
}

KeyPose PoseSolver::Solve(const KeyFrame& frame, const JointVector& q0, Drop drop) {
  KeyPoseTargets targets;
  for (int f = 0; f < kNumFingers; ++f) {
    const FingerRole role = frame.fingers[f].role;
    if (role != FingerRole::kFree && !(drop == kDropHolds && role == FingerRole::kHolding) &&
        !(drop == kDropPreKeying && role == FingerRole::kPreKeying))
      targets.p_KF[f] = frame.fingers[f].p_KF;
  }
  KeyPose pose;
  pose.time_s = frame.time_s;
  const IkResult free = Ik(targets, q0);
  pose.iterations = free.iterations;
  // The clearance active set. Pinning a pad at a point keeps it where it was, and usually
  // reaches; in a stretch that point is often out of reach, so only its height is bounded
  // next (x and z free), and when even that fails, lower (only above the key right under the
  // pad, 1 mm).
  IkResult result = Clear(targets, free, options_.clearance_m, options_.clearance_slack_m,
                          /*height_only=*/false, &pose);
  for (int lower = 0; lower < 2; ++lower) {
    if (result.status != IkStatus::kUnreachable || free.status != IkStatus::kConverged) break;
    pose.pinned = 0;
    result =
        Clear(targets, free, lower ? std::min(options_.clearance_m, 0.001) : options_.clearance_m,
              lower ? 0.0 : options_.clearance_slack_m, /*height_only=*/true, &pose);
  }
  pose.q = result.q;
  pose.status = result.status;
  pose.residual_m = result.residual_m;
  return pose;
}

IkResult PoseSolver::Clear(KeyPoseTargets targets, IkResult result, double clearance_m,
                           double slack_m, bool height_only, KeyPose* pose) {
  for (int pass = 0; pass < options_.max_clearance_passes; ++pass) {
    ForwardKinematics(model_, result.q, &data_);
    bool added = false;
    for (int f = 0; f < kNumFingers; ++f) {
      if (targets.p_KF[f]) continue;
      const Eigen::Vector3d& p = data_.p_KP[f];
      const double floor = KeyTopBelow(keyboard_, p.x(), p.z(), slack_m) + clearance_m;
      if (p.y() >= floor - 1e-6) continue;
      // A bounded pad that slid over a higher key gets that key's floor.
      if (targets.y_KF_min[f] && *targets.y_KF_min[f] >= floor - 1e-6) continue;
      if (!targets.y_KF_min[f]) ++pose->pinned;
      if (height_only) {
        targets.y_KF_min[f] = floor;
      } else {
        targets.p_KF[f] = Eigen::Vector3d(p.x(), floor, p.z());
      }
      added = true;
    }
    if (!added) break;
    result = Ik(targets, result.q);
    pose->iterations += result.iterations;
  }
  return result;
}

IkResult PoseSolver::Ik(const KeyPoseTargets& targets, const JointVector& q0) {
  IkOptions ik = options_.ik;
  if (in_between_)
    ik.step_tolerance_rad = std::max(ik.step_tolerance_rad, options_.in_between_step_tolerance_rad);
  IkResult result = SolveKeyPose(model_, targets, q0, ik, &ws_);
  // Newton from the previous pose can stall in a corner of the joint box (a joint on its limit
  // holding the arm in a worse configuration) short of a pose that is in reach; the rest pose
  // q_b is a second start before a frame is called out of reach.
  if (result.status == IkStatus::kUnreachable && q0 != model_.q_b()) {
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
  const int n = options_.interval_checks;
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / (n + 1);
    ForwardKinematics(model_, (1 - s) * a.q + s * b.q, &data_);
    for (int f = 0; f < kNumFingers; ++f) {
      const Eigen::Vector3d& p = data_.p_KP[f];
      if (p.y() >= keyboard_.options().black_height_m) continue;
      // A pad held on its key in both frames must stay on it in between.
      const FingerTarget& ta = fa.fingers[f];
      if (ta.role != FingerRole::kFree && ta.note == fb.fingers[f].note &&
          ta.p_KF == fb.fingers[f].p_KF) {
        const double drift = (p - ta.p_KF).norm() - options_.hold_tolerance_m;
        if (drift > worst) {
          worst = drift;
          *t_worst = s;
        }
        continue;
      }
      const int pa = fa.fingers[f].role == FingerRole::kFree ? -1 : fa.fingers[f].pitch;
      const int pb = fb.fingers[f].role == FingerRole::kFree ? -1 : fb.fingers[f].pitch;
      for (const Key& key : keyboard_.keys()) {
        if (key.pitch == pa || key.pitch == pb) continue;
        if (std::abs(key.centre_x - p.x()) > keyboard_.options().white_pitch_m) continue;
        if (p.y() >= key.top_y || !key.ContainsTop(p.x(), p.z())) continue;
        const double depth = key.top_y - p.y();
        if (depth > worst) {
          worst = depth;
          *t_worst = s;
        }
      }
    }
  }
  return worst;
}

// The in-between frame at fraction s from fa to fb.
KeyFrame Between(const KeyFrame& fa, const KeyFrame& fb, double s) {
  KeyFrame f;
  f.time_s = (1 - s) * fa.time_s + s * fb.time_s;
  for (int i = 0; i < kNumFingers; ++i) {
    const FingerTarget& a = fa.fingers[i];
    const FingerTarget& b = fb.fingers[i];
    if (a.role == FingerRole::kFree || b.role == FingerRole::kFree) continue;
    // A finger that stays put keeps its role; a moving one travels the straight line.
    const bool same = a.note == b.note && a.p_KF == b.p_KF;
    f.fingers[i] = {same ? b.role : FingerRole::kTransit, b.pitch, b.note,
                    (1 - s) * a.p_KF + s * b.p_KF};
  }
  return f;
}

void PoseSolver::Refine(const KeyFrame& fa, const KeyPose& a, const KeyFrame& fb, const KeyPose& b,
                        int depth, std::vector<KeyFrame>* frames, std::vector<KeyPose>* poses) {
  double s = 0.5;
  if (depth >= options_.max_insertions || fb.time_s - fa.time_s < 4e-3 ||
      WorstEntry(fa, a, fb, b, &s) <= 0)
    return;
  // Solve the in-between frame from the interpolated pose there (not too near either end, so
  // that the intervals shrink geometrically).
  s = std::clamp(s, 0.25, 0.75);
  const KeyFrame mid = Between(fa, fb, s);
  in_between_ = true;
  KeyPose pose = Solve(mid, JointVector((1 - s) * a.q + s * b.q));
  in_between_ = false;
  Refine(fa, a, mid, pose, depth + 1, frames, poses);
  Accept(pose);
  frames->push_back(mid);
  poses->push_back(pose);
  Refine(mid, pose, fb, b, depth + 1, frames, poses);
}

}  // namespace

std::vector<KeyPose> SolveKeyPoses(const ArmModel& model, const Keyboard& keyboard,
                                   std::vector<KeyFrame>* frames, const JointVector& q_start,
                                   const KeyPoseOptions& options,
                                   std::vector<std::string>* warnings) {
  PoseSolver solver(model, keyboard, options, warnings);
  std::vector<KeyPose> poses;
  std::vector<KeyFrame> out;
  poses.reserve(frames->size());
  out.reserve(frames->size());
  for (const KeyFrame& frame : *frames) {
    const KeyPose pose = solver.Solve(frame, poses.empty() ? q_start : poses.back().q);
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
