// Newton iterations for key poses: the paper's four steps in one form, with a joint-limit active
// set.
//
// All four methods take the step that minimises a diagonal quadratic over the linearised
// constraint J dq = e (Eq. (2)) restricted to the free joints:
//   dq = d + D Jᵀ (J D Jᵀ + λ² I)⁻¹ (e − J d)
//   A: D = I,          d = 0            → dq = J⁺ e, Eq. (3) with k = 0
//   B: D = W⁻¹,        d = 0            → dq = J_w⁺ e, Eq. (4)
//   C: D = Sigma,      d = q_b − q      → Eq. (7)–(9) in the closed form of anatomy.md §2.5:
//      q = q0 + J_Sigma⁺ ṗ + (I − J_Sigma⁺ J)(q_b − q0), J_Sigma⁺ = Sigma Jᵀ (J Sigma Jᵀ)⁻¹,
//      which is Eq. (3) with the k that solves Aᵀ Sigma⁻¹ A k = Aᵀ Sigma⁻¹ b (Eq. (9)).
//   D: D = W^-½ Sigma W^-½ (= Sigma W⁻¹ for diagonal W), d = q_b − q: the prior energy with
//      each joint's deviation from rest costing W_jj times more (with Sigma = I this is
//      Komura's weighted norm measured from the rest pose); W = I gives C exactly.
// The null-space pull toward q_b in C/D has to be measured from q_b, not from the previous
// pose: on the affine set of Eq. (3) any particular solution (J⁺ṗ or J_w⁺ṗ) spans the same
// set, so the prior minimiser would not depend on W otherwise.
//
// The paper solves Eq. (9) by SVD; the closed form above with damped (J D Jᵀ + λ² I) is the same
// minimiser and needs one 3m × 3m Cholesky factorisation per step. Each iteration: forward
// kinematics, residual, step, trust radius. A step that made the residual worse is undone and
// retried with half the radius and half the prior pull. A and B stop once every target is within
// tolerance_m; C and D also wait for their null-space motion to fall below step_tolerance_rad.
// No 0.1 % improvement in stall_iterations iterations means unreachable.
//
// A height bound (y_KF_min) is an inequality with an active set: each iteration its pad joins
// the constrained points while it is below the bound (or within tolerance_m above it), with the
// x and z rows of its Jacobian and residual zeroed, so only the y row, target y = bound, acts.
// An inactive bound adds no row and leaves the step exactly as without it. A knuckle's height
// floor (knuckle_floor, n · p ≥ c) is the same inequality on a joint centre of a finger, its row
// n · J: its rows share the arm's columns and the finger's own four with the finger's pad.
#include "solver/ik.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace ph::solver {
namespace {

using GramMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kIkMaxRows, kIkMaxRows>;

// Where constrained point `point` (IkWorkspace::points) is, m in K: a pad or the wrist, or a
// knuckle's joint centre.
const Eigen::Vector3d& PointK(const ArmData& data, int point) {
  if (point < kNumPoints) return data.p_KP[point];
  const int knuckle = point - kNumPoints;
  return data.p_KJ[KnuckleJoint(knuckle / kKnucklesPerFinger + 1, knuckle % kKnucklesPerFinger)];
}

// The joints that move constrained point `point`: a knuckle's joint centre moves with the
// joints before it on its finger's chain (its own joint turns about it).
std::uint32_t PointChain(const ArmModel& model, int point) {
  if (point < kNumPoints) return model.point(point).chain;
  const int knuckle = point - kNumPoints;
  const int finger = knuckle / kKnucklesPerFinger;
  const int joint = KnuckleJoint(finger + 1, knuckle % kKnucklesPerFinger);
  return model.point(finger).chain & ((std::uint32_t{1} << joint) - 1);
}

// The stacked Jacobian of the constrained points (rows 3i..3i+2 for points[i]), m/rad.
void StackJacobian(const ArmModel& model, int count, IkWorkspace* ws) {
  ws->J.setZero(3 * count, kNumJoints);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = PointK(ws->data, ws->points[i]);
    for (std::uint32_t bits = PointChain(model, ws->points[i]); bits != 0; bits &= bits - 1) {
      const int j = std::countr_zero(bits);
      ws->J.block<3, 1>(3 * i, j) = ws->data.axis_K[j].cross(p - ws->data.p_KJ[j]);
    }
  }
}

// D's diagonal and whether the step pulls toward q_b.
JointVector MethodDiagonal(const ArmModel& model, IkMethod method, bool* prior) {
  *prior = method == IkMethod::kPrior || method == IkMethod::kWeightedPrior;
  return IkMethodMetric(model, method);
}

// e = targets − points (zero x, z for height-only points), and the largest point distance.
double Residual(int count, IkWorkspace* ws) {
  ws->e.resize(3 * count);
  double worst = 0.0;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = PointK(ws->data, ws->points[i]);
    Eigen::Vector3d d = ws->targets[i] - p;
    if (ws->height_only[i])
      d = Eigen::Vector3d(0.0, ws->targets[i].y() - ws->normal[i].dot(p), 0.0);
    ws->e.segment<3>(3 * i) = d;
    worst = std::max(worst, d.norm());
  }
  return worst;
}

// The stacked Jacobian is sparse in a known way: the seven arm columns are shared by every
// point, and each finger's four columns belong to its pad and knuckles alone (zero elsewhere).
// The products below use that; they equal the dense ones.
constexpr int kArmJoints = kWristDeviation + 1;

int OwnColumn(int point) {
  if (point < kNumFingers) return FingerFirstJoint(point + 1);
  if (point < kNumPoints) return -1;
  return FingerFirstJoint((point - kNumPoints) / kKnucklesPerFinger + 1);
}

// J v.
IkVector TimesJ(const IkWorkspace& ws, int count, const JointVector& v) {
  IkVector out = ws.J.leftCols<kArmJoints>().lazyProduct(v.head<kArmJoints>());
  for (int i = 0; i < count; ++i) {
    const int c = OwnColumn(ws.points[i]);
    if (c >= 0) out.segment<3>(3 * i).noalias() += ws.J.block<3, 4>(3 * i, c) * v.segment<4>(c);
  }
  return out;
}

// Jᵀ y.
JointVector TimesJt(const IkWorkspace& ws, int count, const IkVector& y) {
  JointVector out = JointVector::Zero();
  out.head<kArmJoints>().noalias() = ws.J.leftCols<kArmJoints>().transpose().lazyProduct(y);
  for (int i = 0; i < count; ++i) {
    const int c = OwnColumn(ws.points[i]);
    if (c >= 0) {
      out.segment<4>(c).noalias() += ws.J.block<3, 4>(3 * i, c).transpose() * y.segment<3>(3 * i);
    }
  }
  return out;
}

// J D Jᵀ for diagonal D, in fixed-size 3 × 3 blocks (symmetric: the upper ones are mirrored).
void Gram(const IkWorkspace& ws, int count, const JointVector& D, GramMatrix* G) {
  G->resize(3 * count, 3 * count);
  for (int a = 0; a < count; ++a) {
    const Eigen::Matrix<double, 3, kArmJoints> JD_a =
        ws.J.block<3, kArmJoints>(3 * a, 0) * D.head<kArmJoints>().asDiagonal();
    for (int b = 0; b <= a; ++b) {
      const Eigen::Matrix3d block = JD_a * ws.J.block<3, kArmJoints>(3 * b, 0).transpose();
      G->block<3, 3>(3 * a, 3 * b) = block;
      if (b != a) G->block<3, 3>(3 * b, 3 * a) = block.transpose();
    }
  }
  // A finger's own columns: its pad's and its knuckles' rows share them.
  for (int a = 0; a < count; ++a) {
    const int c = OwnColumn(ws.points[a]);
    if (c < 0) continue;
    const Eigen::Matrix<double, 3, 4> JD_a =
        ws.J.block<3, 4>(3 * a, c) * D.segment<4>(c).asDiagonal();
    for (int b = 0; b <= a; ++b) {
      if (OwnColumn(ws.points[b]) != c) continue;
      const Eigen::Matrix3d block = JD_a * ws.J.block<3, 4>(3 * b, c).transpose();
      G->block<3, 3>(3 * a, 3 * b) += block;
      if (b != a) G->block<3, 3>(3 * b, 3 * a) += block.transpose();
    }
  }
}

// One Newton step from q (see the file comment) with the pull d = `pull`, keeping q + dq inside
// the limits: joints the step would push past a limit are set onto it and dropped from the free
// set, and the step is recomputed for the rest.
JointVector LimitedStep(const ArmModel& model, const JointVector& q, const JointVector& diagonal,
                        const JointVector& pull, int count, double residual,
                        const IkOptions& options, IkWorkspace* ws) {
  const int rows = 3 * count;
  // The damping is relative to the mean diagonal of G over the rows that constrain something.
  int live_rows = 0;
  for (int i = 0; i < count; ++i)
    live_rows += ws->height_only[i] ? 1 : 3;
  JointVector free = JointVector::Ones();
  JointVector dq_fixed = JointVector::Zero();
  JointVector dq = JointVector::Zero();
  GramMatrix G;
  for (int round = 0; round <= kNumJoints; ++round) {
    const JointVector D = diagonal.cwiseProduct(free);
    const JointVector d = pull.cwiseProduct(free);
    dq = d + dq_fixed;
    if (rows > 0) Gram(*ws, count, D, &G);
    // With every joint that moves a constrained point on its limit, G is zero and so would be
    // the damping below, which is relative to G: y overflowed and D · Jᵀ y gave 0 · inf = NaN
    // (seen with method B on K. 545). Nothing is left to move the points: the step is the pull
    // and the clamping alone.
    if (rows > 0 && G.trace() > 0.0) {
      const IkVector rhs = ws->e - TimesJ(*ws, count, dq);
      // Damped least squares keeps G positive definite at singular poses. The damping fades
      // with the residual (Levenberg–Marquardt style): damping lets the null-space pull of
      // C/D leak into the constraints by lambda² G⁻¹ J d, which must vanish at convergence.
      const double mean = G.trace() / live_rows;
      const double fade = std::min(1.0, residual / options.damping_length_m);
      double lambda2 = mean * std::max(options.damping * options.damping * fade * fade, 1e-12);
      G.diagonal().array() += lambda2;
      Eigen::LLT<GramMatrix> llt(G);
      while (llt.info() != Eigen::Success && lambda2 < mean) {
        G.diagonal().array() += 1e3 * lambda2;
        lambda2 *= 1e3;
        llt.compute(G);
      }
      const IkVector y = llt.solve(rhs);
      dq += D.cwiseProduct(TimesJt(*ws, count, y));
    }
    bool clamped = false;
    for (int j = 0; j < kNumJoints; ++j) {
      if (free[j] == 0.0) continue;
      const double next = q[j] + dq[j];
      if (next > model.upper()[j] || next < model.lower()[j]) {
        dq_fixed[j] = (next > model.upper()[j] ? model.upper()[j] : model.lower()[j]) - q[j];
        free[j] = 0.0;
        clamped = true;
      }
    }
    if (!clamped) break;
  }
  return dq;
}

// The step of the method. For C and D the null-space pull toward q_b is halved until the
// limited step keeps at least three quarters of the Newton progress on the constraints: a pull
// that drives joints onto their limits must not undo the reaching (the constraints come first).
JointVector MethodStep(const ArmModel& model, const JointVector& q, const JointVector& diagonal,
                       bool prior, double pull_scale, int count, double residual,
                       const IkOptions& options, IkWorkspace* ws) {
  if (!prior) {
    return LimitedStep(model, q, diagonal, JointVector::Zero(), count, residual, options, ws);
  }
  const double e_norm = ws->e.norm();
  JointVector pull = pull_scale * (model.q_b() - q);
  JointVector dq;
  for (int halving = 0; halving < 8; ++halving, pull *= 0.5) {
    dq = LimitedStep(model, q, diagonal, pull, count, residual, options, ws);
    const double predicted = (ws->e - TimesJ(*ws, count, dq)).norm();
    if (predicted <= 0.25 * e_norm + 0.1 * options.tolerance_m) return dq;
  }
  return LimitedStep(model, q, diagonal, JointVector::Zero(), count, residual, options, ws);
}

// `finger` is 1..5, or 0 for the wrist; the message is only built on failure.
void CheckTarget(const ArmModel& model, const Eigen::Vector3d& p, int finger) {
  const double distance = (p - model.p_KS()).norm();
  if (!p.allFinite() || !(distance <= 2.0 * model.reach_m())) {
    std::ostringstream message;
    message << "IK target for "
            << (finger == 0 ? std::string("the wrist") : "finger " + std::to_string(finger))
            << " at (" << p.x() << ", " << p.y() << ", " << p.z()
            << ") m in K is not a usable position (the arm reaches " << model.reach_m()
            << " m from its shoulder); check the keyboard layout and key frames";
    throw Error(message.str());
  }
}

void CheckHeight(const ArmModel& model, double y, int finger, const char* what = "") {
  if (!(std::abs(y - model.p_KS().y()) <= 2.0 * model.reach_m())) {
    std::ostringstream message;
    message << "IK height bound for finger " << finger << what << " at y = " << y
            << " m in K is not a usable height (the arm reaches " << model.reach_m()
            << " m from its shoulder); check the keyboard layout";
    throw Error(message.str());
  }
}

// Appends the active height bounds to the `fixed` point targets; returns the point count.
int ActivateHeightBounds(const KeyPoseTargets& targets, int fixed, double tolerance_m,
                         IkWorkspace* ws) {
  int count = fixed;
  for (int f = 0; f < kNumFingers; ++f) {
    if (!targets.y_KF_min[f] || targets.p_KF[f]) continue;
    const Eigen::Vector3d& p = ws->data.p_KP[f];
    if (p.y() >= *targets.y_KF_min[f] + tolerance_m) continue;
    ws->points[count] = f;
    ws->height_only[count] = true;
    ws->normal[count] = Eigen::Vector3d::UnitY();
    ws->targets[count++] = Eigen::Vector3d(p.x(), *targets.y_KF_min[f], p.z());
  }
  for (int f = 0; f < kNumFingers; ++f) {
    for (int k = 0; k < kKnucklesPerFinger; ++k) {
      const std::optional<HalfSpace>& bound = targets.knuckle_floor[f][k];
      if (!bound) continue;
      const int point = kNumPoints + kKnucklesPerFinger * f + k;
      const Eigen::Vector3d& p = PointK(ws->data, point);
      if (bound->n.dot(p) >= bound->c + tolerance_m) continue;
      ws->points[count] = point;
      ws->height_only[count] = true;
      ws->normal[count] = bound->n;
      ws->targets[count++] = Eigen::Vector3d(p.x(), bound->c, p.z());
    }
  }
  return count;
}

// The one row n · J of each height-only point in its y row; its x and z rows zeroed.
void KeepHeightRows(int count, IkWorkspace* ws) {
  for (int i = 0; i < count; ++i) {
    if (!ws->height_only[i]) continue;
    const Eigen::Vector3d& n = ws->normal[i];
    if (n.x() != 0.0 || n.z() != 0.0 || n.y() != 1.0) {
      ws->J.row(3 * i + 1) =
          n.x() * ws->J.row(3 * i) + n.y() * ws->J.row(3 * i + 1) + n.z() * ws->J.row(3 * i + 2);
    }
    ws->J.row(3 * i).setZero();
    ws->J.row(3 * i + 2).setZero();
  }
}

}  // namespace

JointVector IkMethodMetric(const ArmModel& model, IkMethod method) {
  switch (method) {
    case IkMethod::kSimple:
      return JointVector::Ones();
    case IkMethod::kWeighted:
      return model.weight().cwiseInverse();
    case IkMethod::kPrior:
      return model.sigma_squared();
    case IkMethod::kWeightedPrior:
      return model.sigma_squared().cwiseQuotient(model.weight());
  }
  return JointVector::Ones();
}

std::string ToString(IkMethod method) {
  switch (method) {
    case IkMethod::kSimple:
      return "simple";
    case IkMethod::kWeighted:
      return "weighted";
    case IkMethod::kPrior:
      return "prior";
    case IkMethod::kWeightedPrior:
      return "weighted-prior";
  }
  return "?";
}

IkMethod ParseIkMethod(const std::string& name) {
  for (IkMethod m :
       {IkMethod::kSimple, IkMethod::kWeighted, IkMethod::kPrior, IkMethod::kWeightedPrior}) {
    if (ToString(m) == name) return m;
  }
  throw Error("unknown IK method '" + name +
              "'; use simple, weighted, prior or weighted-prior (the paper's A, B, C, D)");
}

IkResult SolveKeyPose(const ArmModel& model, const KeyPoseTargets& targets, const JointVector& q0,
                      const IkOptions& options, IkWorkspace* ws) {
  if (!q0.allFinite()) throw Error("IK start pose q0 has a non-finite joint angle");
  // The constrained points, in a fixed order (fingers 1..5, then the wrist).
  int count = 0;
  for (int f = 0; f < kNumFingers; ++f) {
    if (!targets.p_KF[f]) continue;
    CheckTarget(model, *targets.p_KF[f], f + 1);
    ws->points[count] = f;
    ws->height_only[count] = false;
    ws->targets[count++] = *targets.p_KF[f];
  }
  if (targets.p_KW) {
    CheckTarget(model, *targets.p_KW, 0);
    ws->points[count] = kWristPoint;
    ws->height_only[count] = false;
    ws->targets[count++] = *targets.p_KW;
  }
  const int fixed = count;
  for (int f = 0; f < kNumFingers; ++f) {
    if (targets.y_KF_min[f] && !targets.p_KF[f]) CheckHeight(model, *targets.y_KF_min[f], f + 1);
    for (int k = 0; k < kKnucklesPerFinger; ++k) {
      const std::optional<HalfSpace>& bound = targets.knuckle_floor[f][k];
      if (!bound) continue;
      // As a height at the shoulder: a usable plane passes within the arm's reach of it.
      const double y =
          bound->n.y() == 0.0
              ? NAN
              : (bound->c - bound->n.x() * model.p_KS().x() - bound->n.z() * model.p_KS().z()) /
                    bound->n.y();
      if (!bound->n.allFinite() || !(std::abs(bound->n.y()) > 0.1))
        throw Error("IK knuckle floor for finger " + std::to_string(f + 1) +
                    " has a normal that is not finite or too far from vertical; check the caller");
      CheckHeight(model, y, f + 1, k == 0 ? "'s MCP" : k == 1 ? "'s PIP" : "'s DIP");
    }
  }

  bool prior = false;
  const JointVector diagonal = MethodDiagonal(model, options.method, &prior);
  IkResult result;
  JointVector q = q0.cwiseMax(model.lower()).cwiseMin(model.upper());
  JointVector q_best = q;
  JointVector q_previous = q;
  double best = std::numeric_limits<double>::infinity();
  double previous_residual = best;
  double trust_rad = options.max_step_rad;
  double pull_scale = 1.0;
  double last_step_rad = 0.0;
  int since_better = 0;
  int iteration = 0;
  double residual = 0.0;
  for (;; ++iteration) {
    // Where the points are, how far from their targets.
    ForwardKinematics(model, q, &ws->data);
    count = ActivateHeightBounds(targets, fixed, options.tolerance_m, ws);
    residual = Residual(count, ws);

    // Backtracking: a step that made the residual worse is undone and retried with half the
    // trust radius and half the null-space pull of C/D; the fingers' null spaces are curved
    // enough for full steps to oscillate. Rejected steps count as iterations, not as stalls.
    const bool worse = iteration > 0 && residual > std::max(previous_residual, options.tolerance_m);
    if (worse && trust_rad > options.step_tolerance_rad) {
      trust_rad = 0.5 * std::min(trust_rad, last_step_rad);
      pull_scale *= 0.5;
      q = q_previous;
      previous_residual = std::numeric_limits<double>::infinity();
      if (iteration >= options.max_iterations) break;
      continue;
    }
    if (residual < best * (1.0 - 1e-3)) {
      since_better = 0;
    } else {
      ++since_better;
    }
    if (residual < best) {
      best = residual;
      q_best = q;
    }
    const bool reached = residual <= options.tolerance_m;
    if (reached && !prior) break;
    if (!reached && since_better >= options.stall_iterations) break;
    if (iteration >= options.max_iterations) break;

    // The step, limited to the box and to the trust radius.
    StackJacobian(model, count, ws);
    KeepHeightRows(count, ws);
    JointVector dq =
        MethodStep(model, q, diagonal, prior, pull_scale, count, residual, options, ws);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > trust_rad) dq *= trust_rad / largest;
    last_step_rad = std::min(largest, trust_rad);
    if (reached && std::min(largest, trust_rad) <= options.step_tolerance_rad) break;
    q_previous = q;
    previous_residual = residual;
    trust_rad = std::min(options.max_step_rad, 2.0 * trust_rad);
    pull_scale = std::min(1.0, 2.0 * pull_scale);
    // The step keeps q inside the box up to rounding; the clamp removes the rounding.
    q = (q + dq).cwiseMax(model.lower()).cwiseMin(model.upper());
  }

  result.iterations = iteration;
  if (residual <= options.tolerance_m) {
    result.q = q;
    result.residual_m = residual;
    result.status = IkStatus::kConverged;
  } else {
    result.q = q_best;
    result.residual_m = best;
    result.status = best <= options.tolerance_m ? IkStatus::kConverged : IkStatus::kUnreachable;
  }
  return result;
}

IkResult SolveKeyPose(const ArmModel& model, const KeyPoseTargets& targets, const JointVector& q0,
                      const IkOptions& options) {
  IkWorkspace workspace;
  return SolveKeyPose(model, targets, q0, options, &workspace);
}

}  // namespace ph::solver
