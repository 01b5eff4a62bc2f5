// The hand's shape and its way out of the keys it does not play, for the key poses'
// solver (solver/key_poses_solver.h): knuckle floors and the arch, the free pads pinned above
// the keys, and the clearance capsules stepped out of them.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/key_poses_solver.h"
#include "solver/kinematics.h"

namespace ph::solver::key_poses_internal {

IkResult PoseSolver::Shape(KeyPoseTargets* targets_io, const PlayedKeys& played, IkResult result,
                           KeyPose* pose) {
  if (!options_.finger_shape ||
      (in_between_ && !(options_.finger_shape_in_between && shape_in_between_)) ||
      result.status != IkStatus::kConverged)
    return result;
  for (int pass = 0; pass < options_.finger_shape_passes; ++pass) {
    ForwardKinematics(model_, result.q, &data_);
    KeyPoseTargets bounded = *targets_io;
    // The lift each new floor asks for (m along its normal), for the half-way retry.
    std::array<std::array<double, kKnucklesPerFinger>, kNumFingers> lift{};
    bool added = false;
    bool any_target = false;
    for (int f = 0; f < kNumFingers; ++f)
      any_target |= bounded.p_KF[f].has_value();
    if (!any_target) break;
    for (int f = 0; f < kNumFingers; ++f) {
      const bool playing = bounded.p_KF[f].has_value();
      for (int k = 0; k < kKnucklesPerFinger; ++k) {
        // No floor for the thumb's CMC; none for the MCP heads in an in-between frame (an arm
        // row: it bends the striking pads' paths, Für Elise C a pressed a key falsely).
        if (k == 0 && (f == 0 || in_between_)) continue;
        // A free finger only at key frames: floors on the free fingers of the in-between frames
        // took the chords' left ring finger deeper (66 → 127 frames with it in a key).
        if (!playing && in_between_) continue;
        const Eigen::Vector3d& p = data_.p_KJ[KnuckleJoint(f + 1, k)];
        const double r = clearance_.KnuckleRadius(f + 1, k);
        // Above the keys this finger does not play (every key for a free finger).
        double floor = k == 0 ? -INFINITY
                              : clearance_.Floor(p.x(), p.z(), r, played, 1u << f) +
                                    options_.finger_shape_margin_m;
        // The arch's floor, flat: where it is the higher, it is the bound.
        double arch = -INFINITY;
        if (k == 0 && options_.arch_mcp_height_m > 0) arch = options_.arch_mcp_height_m;
        if (f > 0 && k == 1 && playing && options_.arch_pip_rise_m > 0)
          arch = bounded.p_KF[f]->y() + options_.arch_pip_rise_m;
        if (f > 0 && k == 2 && playing && options_.arch_dip_rise_m > 0)
          arch = bounded.p_KF[f]->y() + options_.arch_dip_rise_m;
        if (!std::isfinite(std::max(floor, arch)) || p.y() >= std::max(floor, arch) - 1e-6)
          continue;
        Eigen::Vector3d n = Eigen::Vector3d::UnitY();
        if (floor > arch) {
          // The floor's tangent plane there (HandClearance::FloorSlope): beside a key's edge the
          // knuckle may also move away from it, in front of a black key forward.
          const Eigen::Vector2d slope =
              clearance_.FloorSlope(p.x(), p.z(), r, played, static_cast<ClearancePart>(f));
          n = Eigen::Vector3d(-slope.x(), 1.0, -slope.y());
        } else {
          floor = arch;
        }
        lift[f][k] = floor - p.y();
        bounded.knuckle_floor[f][k] = HalfSpace{n, n.dot(p) + lift[f][k]};
        added = true;
      }
    }
    if (!added) break;
    IkResult shaped = Ik(bounded, result.q, /*restart=*/false);
    pose->iterations += shaped.iterations;
    if (shaped.status != IkStatus::kConverged) {
      // Out of reach with its pad held (a finger between two black keys cannot lift its DIP
      // over them): half way up, and the next pass tries again from there.
      for (int f = 0; f < kNumFingers; ++f)
        for (int k = 0; k < kKnucklesPerFinger; ++k)
          if (lift[f][k] > 0) bounded.knuckle_floor[f][k]->c -= 0.5 * lift[f][k];
      shaped = Ik(bounded, result.q, /*restart=*/false);
      pose->iterations += shaped.iterations;
      if (shaped.status != IkStatus::kConverged) break;
    }
    *targets_io = bounded;
    result = shaped;
  }
  return result;
}

void PoseSolver::ClearHand(const KeyPoseTargets& targets, const PlayedKeys& played,
                           IkResult* result, KeyPose* pose) {
  // Only a pose that reached its targets: the step keeps them, it does not find them. Where
  // the whole hand cannot be cleared together with its targets (a pressing finger wider than
  // the gap between two black keys, a stretch), the capsules left inside when the step stalls
  // go no deeper than they are in the pads' solution and the rest is cleared, twice at most.
  // The free pads keep clear of the keys as in Clear (their floor + clearance_m, or as high as
  // they are when lower).
  if (result->status == IkStatus::kConverged) {
    ForwardKinematics(model_, result->q, &data_);
    KeyPoseTargets bounded = targets;
    for (int f = 0; f < kNumFingers; ++f) {
      if (bounded.p_KF[f] || bounded.y_KF_min[f]) continue;
      const Eigen::Vector3d& p = data_.p_KP[f];
      const double floor =
          FloorBelow(keyboard_, p.x(), p.z(), options_.clearance_slack_m, options_.front_margin_m);
      if (std::isfinite(floor)) bounded.y_KF_min[f] = std::min(p.y(), floor + options_.clearance_m);
    }
    // Only the fingers without a target move (their own joints): moving the arm or a finger
    // that plays bends the interpolated paths of the striking pads between the poses, and the
    // keys went down early (seen in Für Elise and K. 545 with the whole hand free). The palm
    // and the playing fingers stay where the pads' solution has them.
    JointVector D = metric_;
    D.head<kWristDeviation + 1>().setZero();
    for (int f = 0; f < kNumFingers; ++f)
      if (targets.p_KF[f] || !(movable_ >> f & 1)) D.segment<4>(FingerFirstJoint(f + 1)).setZero();
    const std::vector<ClearanceCapsule>& capsules = clearance_.capsules();
    // The capsules the step moves (a free finger's), and the deepest of them at a pose.
    std::uint32_t moved = 0;
    for (int i = 0; i < static_cast<int>(capsules.size()); ++i)
      for (std::uint32_t bits = capsules[i].chain; bits != 0; bits &= bits - 1)
        if (D[std::countr_zero(bits)] > 0) moved |= std::uint32_t{1} << i;
    const auto deepest_moved = [&](const JointVector& q_at) {
      ForwardKinematics(model_, q_at, &data_);
      double deepest = 0;
      for (int i = 0; i < static_cast<int>(capsules.size()); ++i)
        if (moved >> i & 1) deepest = std::max(deepest, CapsuleDepth(i, played));
      return deepest;
    };
    // The step from `seed`: true and *q_out when it keeps the pads' bounds.
    const auto attempt_from = [&](const JointVector& seed, const KeyPoseTargets& bounds,
                                  JointVector* q_out) {
      JointVector q = seed;
      if (!StepOut(bounds, played, D, &q, pose)) return false;
      *q_out = q;
      return true;
    };
    JointVector q = result->q;
    double best = INFINITY;
    if (attempt_from(result->q, bounded, &q)) best = deepest_moved(q);
    // A free finger caught in a hook (curled down between the keys, its pad above them but its
    // knuckles inside: the step is local and stalls there; Für Elise's left hand stretching from
    // E2 to E3, 35 mm deep) clears from another shape of its own: its rest shape, one lifted
    // straight (MCP level, PIP and DIP slightly bent), and one raised at its knuckle (MCP
    // extended to 80% of its limit, PIP bent 10°, DIP straight: in that stretch the palm is
    // rolled and pitched toward the keys, and a level finger still points into them; Für
    // Elise's left middle finger at 27.7 s was 26.6 mm inside G4). Its pose is the null
    // space's, so any shape that clears is as good; the one that leaves the least depth is
    // kept. At key frames, and in an in-between frame only for a finger with no key to go to
    // before the interval's end (`reseedable`, KeyPoseOptions::reseed_in_between_min_s): a new
    // shape in an in-between frame bent a finger's way to its next key (a C5 in Für Elise C b
    // came down 1.002 ms early).
    if (best > options_.clearance.reseed_depth_m) {
      for (int shape = 0; shape < 3; ++shape) {
        JointVector seed = result->q;
        unsigned moved_fingers = 0;
        for (int f = 1; f < kNumFingers; ++f) {
          const int a = FingerFirstJoint(f + 1);
          if (D[a + 1] == 0 || !(reseedable >> f & 1)) continue;
          moved_fingers |= 1u << f;
          for (int k = 1; k < 4; ++k) {
            const double lifted = k == 1 ? 0.0 : k == 2 ? 0.35 : 0.17;
            const double raised = k == 1 ? 0.8 * model_.lower()[a + k] : k == 2 ? 0.17 : 0.0;
            const double angle = shape == 0 ? model_.q_b()[a + k] : shape == 1 ? lifted : raised;
            seed[a + k] = std::clamp(angle, model_.lower()[a + k], model_.upper()[a + k]);
          }
        }
        if (moved_fingers == 0) break;
        // Its free pads are bounded above the keys where the seed puts them, and must be
        // above the keys where the step leaves them.
        KeyPoseTargets seed_bounds = targets;
        ForwardKinematics(model_, seed, &data_);
        for (int f = 0; f < kNumFingers; ++f) {
          if (seed_bounds.p_KF[f] || !(moved_fingers >> f & 1)) continue;
          const Eigen::Vector3d& p = data_.p_KP[f];
          const double floor = FloorBelow(keyboard_, p.x(), p.z(), options_.clearance_slack_m,
                                          options_.front_margin_m);
          if (std::isfinite(floor))
            seed_bounds.y_KF_min[f] =
                std::max(seed_bounds.y_KF_min[f].value_or(-INFINITY), floor + options_.clearance_m);
        }
        JointVector candidate;
        if (!attempt_from(seed, seed_bounds, &candidate)) continue;
        const double depth = deepest_moved(candidate);
        bool pads_clear = true;
        for (int f = 0; f < kNumFingers; ++f) {
          if (targets.p_KF[f] || !(moved_fingers >> f & 1)) continue;
          const Eigen::Vector3d& p = data_.p_KP[f];
          pads_clear &= !(p.y() < FloorBelow(keyboard_, p.x(), p.z(), options_.clearance_slack_m,
                                             options_.front_margin_m) +
                                      0.5 * options_.clearance_m);
        }
        if (!pads_clear) continue;
        if (depth < best - 1e-4) {
          best = depth;
          q = candidate;
        }
      }
    }
    const bool cleared = std::isfinite(best);
    ForwardKinematics(model_, result->q, &data_);
    if (cleared) result->q = q;
    if (!in_between_) ClearPlayingFingers(bounded, played, result, pose);
  }
  ForwardKinematics(model_, result->q, &data_);
  pose->clearance_depth_m = std::max(0.0, clearance_.Deepest(data_, played, 0.0));
  pose->hand_overlap_m = std::max(0.0, clearance_.DeepestOverlap(data_, others_, 0.0));
}

double PoseSolver::CapsuleDepth(int i, const PlayedKeys& played) const {
  const double keys = clearance_.Depth(data_, i, played, 0.0).depth_m;
  if (others_.empty()) return keys;
  return std::max(keys, clearance_.Overlap(data_, i, others_, 0.0).depth_m);
}

void PoseSolver::StepApart(const KeyPoseTargets& targets, const PlayedKeys& played,
                           IkResult* result, KeyPose* pose) {
  if (others_.empty() || result->status != IkStatus::kConverged) return;
  ForwardKinematics(model_, result->q, &data_);
  const double before = clearance_.DeepestOverlap(data_, others_, 0.0);
  if (before <= options_.clearance.tolerance_m) return;
  JointVector q = result->q;
  if (!StepOut(targets, played, metric_, &q, pose)) return;
  ForwardKinematics(model_, q, &data_);
  if (clearance_.DeepestOverlap(data_, others_, 0.0) < before - 1e-4) result->q = q;
}

bool PoseSolver::StepOut(const KeyPoseTargets& targets, const PlayedKeys& played,
                         const JointVector& D, JointVector* q_io, KeyPose* pose) {
  const std::vector<ClearanceCapsule>& capsules = clearance_.capsules();
  HandClearance::Allowance allowance{};
  ForwardKinematics(model_, *q_io, &data_);
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::uint32_t stuck = 0;
    JointVector q = *q_io;
    if (clearance_.Clear(targets, played, D, options_.ik.tolerance_m, &q, &pose->iterations,
                         &allowance, &stuck, others_)) {
      *q_io = q;
      return true;
    }
    if (stuck == 0) return false;
    const double tolerance = options_.clearance.tolerance_m;
    for (int i = 0; i < static_cast<int>(capsules.size()); ++i) {
      if (!(stuck >> i & 1)) continue;
      allowance.keys[i] = std::max(
          allowance.keys[i],
          clearance_.Depth(data_, i, played, options_.clearance.margin_m).depth_m + tolerance);
      if (!others_.empty())
        allowance.hand[i] = std::max(
            allowance.hand[i],
            clearance_.Overlap(data_, i, others_, options_.clearance.hands_margin_m).depth_m +
                tolerance);
    }
  }
  return false;
}

void PoseSolver::ClearPlayingFingers(const KeyPoseTargets& targets, const PlayedKeys& played,
                                     IkResult* result, KeyPose* pose) {
  const std::vector<ClearanceCapsule>& capsules = clearance_.capsules();
  // The deepest capsule of digit `part` (or of the whole hand, −1) at q, m.
  const auto deepest = [&](const JointVector& q, int part) {
    ForwardKinematics(model_, q, &data_);
    double d = 0;
    for (int i = 0; i < static_cast<int>(capsules.size()); ++i)
      if (part < 0 || static_cast<int>(capsules[i].part) == part)
        d = std::max(d, CapsuleDepth(i, played));
    return d;
  };
  for (int f = 0; f < kNumFingers && options_.clearance.playing_fingers; ++f) {
    if (!targets.p_KF[f]) continue;
    const double before = deepest(result->q, f);
    if (before <= options_.clearance.tolerance_m) continue;
    JointVector D = JointVector::Zero();
    const int a = FingerFirstJoint(f + 1);
    D.segment<4>(a) = metric_.segment<4>(a);
    JointVector q = result->q;
    if (StepOut(targets, played, D, &q, pose) && deepest(q, f) < before - 1e-4) result->q = q;
  }
  // Then the whole arm in the null space of every pad target and bound: the palm lowered onto
  // the keys or turned across them (a chord's middle finger abducted over its neighbour, the
  // hand collapsed to 10 mm above the keys) cannot be undone by a finger's own joints.
  if (!options_.clearance.whole_arm) return;
  const double before = deepest(result->q, -1);
  if (before <= options_.clearance.tolerance_m) return;
  JointVector q = result->q;
  if (StepOut(targets, played, metric_, &q, pose) && deepest(q, -1) < before - 1e-4) result->q = q;
}

IkResult PoseSolver::Clear(KeyPoseTargets* targets_io, IkResult result, double clearance_m,
                           double slack_m, bool height_only, KeyPose* pose) {
  KeyPoseTargets& targets = *targets_io;
  for (int pass = 0; pass < options_.max_clearance_passes; ++pass) {
    ForwardKinematics(model_, result.q, &data_);
    bool added = false;
    for (int f = 0; f < kNumFingers; ++f) {
      if (targets.p_KF[f]) continue;
      const Eigen::Vector3d& p = data_.p_KP[f];
      const double floor =
          FloorBelow(keyboard_, p.x(), p.z(), slack_m, options_.front_margin_m) + clearance_m;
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
    // From here only: a pin out of reach from the free solution falls back to the height-only
    // bound (Solve), not to a solve from q_b, which reaches it in another arm configuration
    // (1.8 rad away for an 11 mm descent; the interpolation to it pressed F4 60 ms early:
    // Mozart's sonata facile at 128.64 s, method A, group b).
    result = Ik(targets, result.q, /*restart=*/false);
    pose->iterations += result.iterations;
  }
  return result;
}

}  // namespace ph::solver::key_poses_internal
