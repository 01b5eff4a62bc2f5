// Key-pose IK speed: our four methods, warm-started along a sequence of key poses, beside the
// Orocos KDL tree solver (TreeIkSolverPos_NR_JL) on the same tree and targets.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "solver/ik.h"

#ifdef PH_HAVE_KDL
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeiksolverpos_nr_jl.hpp>
#include <kdl/treeiksolvervel_wdls.hpp>
#endif

namespace ph::solver {
namespace {

constexpr int kKeyPoses = 64;

// A pianist-like sequence: a mean-reverting random walk around q_b, five fingertip targets per
// key pose (FK of the walk, so every set is reachable).
struct Sequence {
  ArmModel model{ArmModelOptions{}, Side::kRight};
  std::vector<JointVector> truth;
  std::vector<KeyPoseTargets> targets;
  std::vector<std::array<Eigen::Matrix3d, kNumFingers>> pad_rotations;
};

const Sequence& KeyPoseSequence() {
  static const Sequence sequence = [] {
    Sequence s;
    std::mt19937 rng(1);
    std::normal_distribution<double> normal(0.0, 1.0);
    JointVector q = s.model.q_b();
    ArmData data;
    for (int i = 0; i < kKeyPoses; ++i) {
      for (int j = 0; j < kNumJoints; ++j) {
        const double sigma = std::sqrt(s.model.sigma_squared()[j]);
        q[j] += 0.5 * (s.model.q_b()[j] - q[j]) + 0.5 * sigma * normal(rng);
        q[j] = std::clamp(q[j], s.model.lower()[j], s.model.upper()[j]);
      }
      ForwardKinematics(s.model, q, &data);
      KeyPoseTargets t;
      std::array<Eigen::Matrix3d, kNumFingers> rotations;
      for (int f = 0; f < kNumFingers; ++f) {
        t.p_KF[f] = data.p_KP[f];
        rotations[f] = data.R_KJ[s.model.point(f).joint];
      }
      s.truth.push_back(q);
      s.targets.push_back(t);
      s.pad_rotations.push_back(rotations);
    }
    return s;
  }();
  return sequence;
}

double WorstDistance(const ArmModel& model, const JointVector& q, const KeyPoseTargets& t) {
  ArmData data;
  ForwardKinematics(model, q, &data);
  double worst = 0.0;
  for (int f = 0; f < kNumFingers; ++f)
    worst = std::max(worst, (data.p_KP[f] - *t.p_KF[f]).norm());
  return worst;
}

// Each key pose solved from the previous key pose's answer, as the motion stage does.
void BM_SolveKeyPose(benchmark::State& state) {
  const Sequence& s = KeyPoseSequence();
  IkOptions options;
  options.method = static_cast<IkMethod>(state.range(0));
  IkWorkspace ws;
  std::vector<JointVector> start(kKeyPoses);
  std::vector<IkResult> answers(kKeyPoses);
  JointVector previous = s.model.q_b();
  for (int i = 0; i < kKeyPoses; ++i) {
    start[i] = previous;
    answers[i] = SolveKeyPose(s.model, s.targets[i], start[i], options, &ws);
    previous = answers[i].q;
  }
  int i = 0;
  for (auto _ : state) {
    IkResult r = SolveKeyPose(s.model, s.targets[i], start[i], options, &ws);
    benchmark::DoNotOptimize(r);
    i = (i + 1) % kKeyPoses;
  }
  double iterations = 0.0, worst = 0.0, converged = 0.0;
  for (int k = 0; k < kKeyPoses; ++k) {
    iterations += answers[k].iterations;
    worst = std::max(worst, answers[k].residual_m);
    converged += answers[k].status == IkStatus::kConverged;
  }
  state.SetLabel(ToString(options.method));
  state.counters["iterations"] = iterations / kKeyPoses;
  state.counters["worst_mm"] = worst * 1e3;
  state.counters["converged"] = converged / kKeyPoses;
}
// Method A, B, C, D. Run with --benchmark_repetitions=N for medians.
BENCHMARK(BM_SolveKeyPose)->DenseRange(0, 3);

#ifdef PH_HAVE_KDL
// The same tree in KDL: a segment per joint (rotation about R_PJ·axis_J through p_PJ; KDL takes
// the tip frame at q = 0, here (R_PJ, p_PJ)), so each segment's tip frame is our joint frame;
// the pads are fixed segments.
struct KdlArm {
  KDL::Tree tree{"K"};
  std::vector<std::string> endpoints;
  KDL::JntArray q_min{kNumJoints}, q_max{kNumJoints};
};

KDL::Vector ToKdl(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
KDL::Rotation ToKdl(const Eigen::Matrix3d& r) {
  return {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)};
}

KdlArm BuildKdlArm(const ArmModel& model) {
  KdlArm arm;
  arm.tree.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None),
                                   KDL::Frame(ToKdl(model.R_KB()), ToKdl(model.p_KS()))),
                      "K");
  for (int j = 0; j < kNumJoints; ++j) {
    const Joint& joint = model.joint(j);
    const std::string name(joint.name);
    const std::string parent =
        joint.parent < 0 ? "base" : std::string(model.joint(joint.parent).name);
    arm.tree.addSegment(KDL::Segment(name,
                                     KDL::Joint(name, ToKdl(joint.p_PJ),
                                                ToKdl(Eigen::Vector3d(joint.R_PJ * joint.axis_J)),
                                                KDL::Joint::RotAxis),
                                     KDL::Frame(ToKdl(joint.R_PJ), ToKdl(joint.p_PJ))),
                        parent);
    arm.q_min(j) = model.lower()[j];
    arm.q_max(j) = model.upper()[j];
  }
  for (int f = 0; f < kNumFingers; ++f) {
    const BodyPoint& p = model.point(f);
    const std::string name = "pad" + std::to_string(f + 1);
    arm.tree.addSegment(KDL::Segment(name, KDL::Joint(KDL::Joint::None), KDL::Frame(ToKdl(p.p_JP))),
                        std::string(model.joint(p.joint).name));
    arm.endpoints.push_back(name);
  }
  return arm;
}

// Counts forward-kinematics calls: NR_JL makes one per endpoint per iteration.
class CountingFk : public KDL::TreeFkSolverPos_recursive {
 public:
  using KDL::TreeFkSolverPos_recursive::TreeFkSolverPos_recursive;
  int JntToCart(const KDL::JntArray& q, KDL::Frame& p, std::string segment) override {
    ++calls;
    return KDL::TreeFkSolverPos_recursive::JntToCart(q, p, std::move(segment));
  }
  long calls = 0;
};

void BM_KdlTreeIk(benchmark::State& state) {
  const Sequence& s = KeyPoseSequence();
  KdlArm arm = BuildKdlArm(s.model);
  CountingFk fk(arm.tree);
  KDL::TreeIkSolverVel_wdls vel(arm.tree, arm.endpoints);
  // Positions only: the rotational rows of each endpoint's twist get no weight.
  Eigen::MatrixXd weight_ts = Eigen::MatrixXd::Zero(6 * kNumFingers, 6 * kNumFingers);
  for (int f = 0; f < kNumFingers; ++f)
    weight_ts.block<3, 3>(6 * f, 6 * f).setIdentity();
  vel.setWeightTS(weight_ts);
  vel.setLambda(1e-3);
  KDL::TreeIkSolverPos_NR_JL ik(arm.tree, arm.endpoints, arm.q_min, arm.q_max, fk, vel,
                                state.range(0), state.range(1) * 1e-6);

  // The same kinematics: KDL's forward kinematics of a pose equals ours.
  {
    KDL::JntArray q(kNumJoints);
    for (int j = 0; j < kNumJoints; ++j)
      q(j) = s.truth[3][j];
    ArmData data;
    ForwardKinematics(s.model, s.truth[3], &data);
    for (int f = 0; f < kNumFingers; ++f) {
      KDL::Frame frame;
      fk.JntToCart(q, frame, arm.endpoints[f]);
      const Eigen::Vector3d p(frame.p.x(), frame.p.y(), frame.p.z());
      if ((p - data.p_KP[f]).norm() > 1e-12) {
        state.SkipWithError("KDL tree does not match the model");
        return;
      }
    }
  }

  std::vector<KDL::Frames> goals(kKeyPoses);
  for (int i = 0; i < kKeyPoses; ++i) {
    for (int f = 0; f < kNumFingers; ++f) {
      goals[i][arm.endpoints[f]] =
          KDL::Frame(ToKdl(s.pad_rotations[i][f]), ToKdl(*s.targets[i].p_KF[f]));
    }
  }
  std::vector<KDL::JntArray> start(kKeyPoses, KDL::JntArray(kNumJoints));
  std::vector<JointVector> answers(kKeyPoses);
  KDL::JntArray previous(kNumJoints), out(kNumJoints);
  for (int j = 0; j < kNumJoints; ++j)
    previous(j) = s.model.q_b()[j];
  double worst = 0.0, converged = 0.0;
  fk.calls = 0;
  for (int i = 0; i < kKeyPoses; ++i) {
    start[i] = previous;
    ik.CartToJnt(start[i], goals[i], out);
    for (int j = 0; j < kNumJoints; ++j)
      answers[i][j] = out(j);
    const double distance = WorstDistance(s.model, answers[i], s.targets[i]);
    worst = std::max(worst, distance);
    converged += distance <= IkOptions{}.tolerance_m;
    previous = out;
  }
  const double iterations = static_cast<double>(fk.calls) / (kNumFingers * kKeyPoses);
  int i = 0;
  for (auto _ : state) {
    ik.CartToJnt(start[i], goals[i], out);
    benchmark::DoNotOptimize(out);
    i = (i + 1) % kKeyPoses;
  }
  state.SetLabel("KDL TreeIkSolverPos_NR_JL + wdls");
  state.counters["iterations"] = iterations;
  state.counters["worst_mm"] = worst * 1e3;
  state.counters["converged"] = converged / kKeyPoses;
}
// Arguments: KDL's iteration limit and its convergence threshold eps in 1e-6 (twist norm).
BENCHMARK(BM_KdlTreeIk)->Args({100, 10})->Args({100, 50});
#endif

}  // namespace
}  // namespace ph::solver

BENCHMARK_MAIN();
