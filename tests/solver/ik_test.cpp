// Tests of the four IK methods: convergence, prior energy, limits, unreachable and bad targets.
#include "solver/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"

namespace ph::solver {
namespace {

constexpr IkMethod kMethods[] = {IkMethod::kSimple, IkMethod::kWeighted, IkMethod::kPrior,
                                 IkMethod::kWeightedPrior};

// A reachable pose: q_b plus one prior standard deviation of Gaussian noise per joint.
JointVector NearbyPose(const ArmModel& model, std::mt19937* rng, double spread = 1.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    const double sigma = std::sqrt(model.sigma_squared()[j]);
    q[j] = std::clamp(model.q_b()[j] + spread * sigma * normal(*rng), model.lower()[j],
                      model.upper()[j]);
  }
  return q;
}

// Targets of the given fingers (bit f-1 of mask for finger f) at the pads of pose q.
KeyPoseTargets TargetsOf(const ArmModel& model, const JointVector& q, unsigned mask) {
  ArmData data;
  ForwardKinematics(model, q, &data);
  KeyPoseTargets targets;
  for (int f = 0; f < kNumFingers; ++f) {
    if (mask & (1u << f)) targets.p_KF[f] = data.p_KP[f];
  }
  return targets;
}

double WorstDistance(const ArmModel& model, const JointVector& q, const KeyPoseTargets& t) {
  ArmData data;
  ForwardKinematics(model, q, &data);
  double worst = 0.0;
  for (int f = 0; f < kNumFingers; ++f) {
    if (t.p_KF[f]) worst = std::max(worst, (data.p_KP[f] - *t.p_KF[f]).norm());
  }
  return worst;
}

bool WithinLimits(const ArmModel& model, const JointVector& q) {
  return q.allFinite() && (q.array() >= model.lower().array()).all() &&
         (q.array() <= model.upper().array()).all();
}

// Method D's own energy: Eq. (7) with Sigma W⁻¹ (see solver/ik.cpp).
double WeightedPriorEnergy(const ArmModel& model, const JointVector& q) {
  const JointVector d = q - model.q_b();
  return (d.array().square() * model.weight().array() / model.sigma_squared().array()).sum();
}

TEST(Ik, MethodNamesRoundTrip) {
  for (IkMethod m : kMethods)
    EXPECT_EQ(ParseIkMethod(ToString(m)), m);
  EXPECT_THROW(ParseIkMethod("komura"), Error);
}

// Random reachable target sets for 1 to 5 fingers, from q_b: every method converges within
// limits; C and D never end with more of their prior energy than A from the same start. The
// tolerance (1e-6 relative plus 1e-9) covers stopping at step_tolerance_rad.
void CheckRandomTargetSets(int count, unsigned seed) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const ArmModel model(ArmModelOptions{}, side);
    std::mt19937 rng(seed);
    IkWorkspace ws;
    for (int trial = 0; trial < count; ++trial) {
      const JointVector truth = NearbyPose(model, &rng);
      const unsigned mask = std::uniform_int_distribution<unsigned>(1, 31)(rng);
      const KeyPoseTargets targets = TargetsOf(model, truth, mask);
      IkResult result[4];
      for (int m = 0; m < 4; ++m) {
        IkOptions options;
        options.method = kMethods[m];
        result[m] = SolveKeyPose(model, targets, model.q_b(), options, &ws);
        ASSERT_EQ(result[m].status, IkStatus::kConverged)
            << ToString(kMethods[m]) << " trial " << trial << " residual " << result[m].residual_m;
        EXPECT_LE(result[m].residual_m, options.tolerance_m);
        EXPECT_LE(WorstDistance(model, result[m].q, targets), options.tolerance_m);
        EXPECT_TRUE(WithinLimits(model, result[m].q));
      }
      const double e_a = model.PriorEnergy(result[0].q);
      EXPECT_LE(model.PriorEnergy(result[2].q), e_a * (1 + 1e-6) + 1e-9) << "trial " << trial;
      const double w_a = WeightedPriorEnergy(model, result[0].q);
      EXPECT_LE(WeightedPriorEnergy(model, result[3].q), w_a * (1 + 1e-6) + 1e-9)
          << "trial " << trial;
    }
  }
}

TEST(Ik, RandomReachableTargetSetsConverge) {
  CheckRandomTargetSets(1000, 2024);
}

TEST(Ik, WarmStartAtTheSolutionTakesNoStep) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  std::mt19937 rng(11);
  const JointVector truth = NearbyPose(model, &rng);
  const KeyPoseTargets targets = TargetsOf(model, truth, 31);
  for (IkMethod m : {IkMethod::kSimple, IkMethod::kWeighted}) {
    IkOptions options;
    options.method = m;
    const IkResult r = SolveKeyPose(model, targets, truth, options);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(r.q, truth);
  }
  // The prior methods still move within the null space, and a second solve from their answer
  // is already at the answer (deterministic, warm-startable).
  IkOptions options;
  options.method = IkMethod::kPrior;
  const IkResult first = SolveKeyPose(model, targets, truth, options);
  const IkResult again = SolveKeyPose(model, targets, first.q, options);
  EXPECT_LT((again.q - first.q).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(SolveKeyPose(model, targets, truth, options).q, first.q);
}

// A height bound above where the free pad would end: every method lifts the pad to the bound
// (one y row) while the point targets stay met and the pad's x and z move freely.
TEST(Ik, HeightBoundIsMetWithThePadsXAndZFree) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  std::mt19937 rng(7);
  IkWorkspace ws;
  ArmData data;
  for (int trial = 0; trial < 40; ++trial) {
    const JointVector truth = NearbyPose(model, &rng, 0.5);
    KeyPoseTargets targets = TargetsOf(model, truth, 0b10001);  // fingers 1 and 5
    for (IkMethod m : kMethods) {
      IkOptions options;
      options.method = m;
      const IkResult free = SolveKeyPose(model, targets, model.q_b(), options, &ws);
      ASSERT_EQ(free.status, IkStatus::kConverged);
      ForwardKinematics(model, free.q, &data);
      const Eigen::Vector3d p_free = data.p_KP[2];
      KeyPoseTargets bounded = targets;
      bounded.y_KF_min[2] = p_free.y() + 0.008;
      const IkResult r = SolveKeyPose(model, bounded, model.q_b(), options, &ws);
      ASSERT_EQ(r.status, IkStatus::kConverged) << ToString(m) << " trial " << trial;
      ForwardKinematics(model, r.q, &data);
      EXPECT_GE(data.p_KP[2].y(), *bounded.y_KF_min[2] - options.tolerance_m);
      EXPECT_LE(WorstDistance(model, r.q, bounded), options.tolerance_m);
      EXPECT_TRUE(WithinLimits(model, r.q));
      // Had the IK fixed the point (x, bound, z) of the free pose, x and z would not move.
      const double sideways =
          std::hypot(data.p_KP[2].x() - p_free.x(), data.p_KP[2].z() - p_free.z());
      EXPECT_GT(sideways, 10 * options.tolerance_m) << ToString(m) << " trial " << trial;
    }
  }
}

// A bound the pad never comes near adds no row: the solve is bit for bit the one without it.
// A height bound on a finger with a point target is ignored.
TEST(Ik, InactiveHeightBoundChangesNothing) {
  const ArmModel model(ArmModelOptions{}, Side::kLeft);
  std::mt19937 rng(5);
  IkWorkspace ws;
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector truth = NearbyPose(model, &rng);
    const KeyPoseTargets targets = TargetsOf(model, truth, 0b00111);
    KeyPoseTargets bounded = targets;
    bounded.y_KF_min[0] = -10.0;  // finger 1 has a point target
    bounded.y_KF_min[3] = model.p_KS().y() - 1.5 * model.reach_m();
    bounded.y_KF_min[4] = model.p_KS().y() - 1.5 * model.reach_m();
    for (IkMethod m : kMethods) {
      IkOptions options;
      options.method = m;
      const IkResult a = SolveKeyPose(model, targets, model.q_b(), options, &ws);
      const IkResult b = SolveKeyPose(model, bounded, model.q_b(), options, &ws);
      EXPECT_EQ(a.q, b.q) << ToString(m) << " trial " << trial;
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_EQ(a.residual_m, b.residual_m);
      EXPECT_EQ(a.status, b.status);
    }
  }
}

// A knuckle's floor (the finger's shape, KeyPoseTargets::knuckle_floor) is met with the pads on
// their targets: the finger's PIP lifted 1 mm over the free solution's, or its DIP 1 mm up a floor
// rising 45° away from the player (a black key behind it; a DIP goes at most a few millimetres
// higher with its pad held), or its MCP head 3 mm (the arm lifts the hand), by every method; a
// floor far below changes nothing.
TEST(Ik, KnuckleBoundIsMetWithThePadsOnTheirTargets) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  std::mt19937 rng(11);
  IkWorkspace ws;
  ArmData data;
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector truth = NearbyPose(model, &rng, 0.5);
    const KeyPoseTargets targets = TargetsOf(model, truth, 0b00110);  // fingers 2 and 3
    for (IkMethod m : kMethods) {
      IkOptions options;
      options.method = m;
      const IkResult free = SolveKeyPose(model, targets, model.q_b(), options, &ws);
      ASSERT_EQ(free.status, IkStatus::kConverged);
      ForwardKinematics(model, free.q, &data);
      KeyPoseTargets bounded = targets, sloped = targets, raised = targets;
      bounded.knuckle_floor[2][1] =
          HalfSpace{Eigen::Vector3d::UnitY(), data.p_KJ[KnuckleJoint(3, 1)].y() + 0.001};
      const Eigen::Vector3d n(0.0, 1.0, 1.0);
      sloped.knuckle_floor[2][2] = HalfSpace{n, n.dot(data.p_KJ[KnuckleJoint(3, 2)]) + 0.001};
      // The hand's arch: an MCP head 3 mm higher moves the arm, the pads held.
      raised.knuckle_floor[2][0] =
          HalfSpace{Eigen::Vector3d::UnitY(), data.p_KJ[KnuckleJoint(3, 0)].y() + 0.003};
      KeyPoseTargets below = targets;
      below.knuckle_floor[1][0] =
          HalfSpace{Eigen::Vector3d::UnitY(), model.p_KS().y() - 1.5 * model.reach_m()};
      for (const KeyPoseTargets* t : {&bounded, &sloped, &raised}) {
        const IkResult r = SolveKeyPose(model, *t, model.q_b(), options, &ws);
        ASSERT_EQ(r.status, IkStatus::kConverged)
            << ToString(m) << " trial " << trial << (t == &sloped ? " sloped" : "") << " residual "
            << r.residual_m;
        ForwardKinematics(model, r.q, &data);
        for (int k = 0; k < kKnucklesPerFinger; ++k) {
          if (!t->knuckle_floor[2][k]) continue;
          const HalfSpace& h = *t->knuckle_floor[2][k];
          EXPECT_GE(h.n.dot(data.p_KJ[KnuckleJoint(3, k)]), h.c - options.tolerance_m);
        }
        EXPECT_LE(WorstDistance(model, r.q, *t), options.tolerance_m);
        EXPECT_TRUE(WithinLimits(model, r.q));
      }
      const IkResult same = SolveKeyPose(model, below, model.q_b(), options, &ws);
      EXPECT_EQ(same.q, free.q) << ToString(m) << " trial " << trial;
      EXPECT_EQ(same.iterations, free.iterations);
    }
  }
}

TEST(Ik, BadHeightBoundIsAnError) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  KeyPoseTargets targets;
  targets.y_KF_min[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SolveKeyPose(model, targets, model.q_b(), IkOptions{}), Error);
  targets.y_KF_min[1] = 100.0;
  EXPECT_THROW(SolveKeyPose(model, targets, model.q_b(), IkOptions{}), Error);
  KeyPoseTargets knuckle;
  knuckle.knuckle_floor[3][2] = HalfSpace{Eigen::Vector3d::UnitY(), INFINITY};
  EXPECT_THROW(SolveKeyPose(model, knuckle, model.q_b(), IkOptions{}), Error);
  knuckle.knuckle_floor[3][2] = HalfSpace{Eigen::Vector3d::UnitX(), 0.0};
  EXPECT_THROW(SolveKeyPose(model, knuckle, model.q_b(), IkOptions{}), Error);
}

TEST(Ik, WeightedPriorDiffersFromPriorOnlyThroughW) {
  ArmModelOptions unit;
  for (JointParameters& p : unit.joints)
    p.weight = 1.0;
  const ArmModel unweighted(unit, Side::kRight);
  const ArmModel weighted(ArmModelOptions{}, Side::kRight);
  std::mt19937 rng(13);
  int differing = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const KeyPoseTargets targets = TargetsOf(weighted, NearbyPose(weighted, &rng), 31);
    IkOptions c, d;
    c.method = IkMethod::kPrior;
    d.method = IkMethod::kWeightedPrior;
    // W = I: D is C, bit for bit; and B is A.
    EXPECT_EQ(SolveKeyPose(unweighted, targets, unweighted.q_b(), d).q,
              SolveKeyPose(unweighted, targets, unweighted.q_b(), c).q);
    IkOptions a, b;
    a.method = IkMethod::kSimple;
    b.method = IkMethod::kWeighted;
    EXPECT_EQ(SolveKeyPose(unweighted, targets, unweighted.q_b(), b).q,
              SolveKeyPose(unweighted, targets, unweighted.q_b(), a).q);
    // The configured W changes D's answer.
    const JointVector q_c = SolveKeyPose(weighted, targets, weighted.q_b(), c).q;
    const JointVector q_d = SolveKeyPose(weighted, targets, weighted.q_b(), d).q;
    if ((q_c - q_d).cwiseAbs().maxCoeff() > 1e-3) ++differing;
  }
  EXPECT_EQ(differing, 20);
}

TEST(Ik, PriorPullsTowardTheRestPose) {
  // One fingertip at its rest position: the prior methods return q_b itself; A does not.
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  const KeyPoseTargets targets = TargetsOf(model, model.q_b(), 1u << 2);
  std::mt19937 rng(17);
  const JointVector start = NearbyPose(model, &rng, 0.5);
  IkOptions options;
  options.method = IkMethod::kPrior;
  const IkResult c = SolveKeyPose(model, targets, start, options);
  EXPECT_EQ(c.status, IkStatus::kConverged);
  EXPECT_LT((c.q - model.q_b()).cwiseAbs().maxCoeff(), 1e-4);
  options.method = IkMethod::kSimple;
  const IkResult a = SolveKeyPose(model, targets, start, options);
  EXPECT_GT((a.q - model.q_b()).cwiseAbs().maxCoeff(), 0.05);
}

TEST(Ik, TargetNeedingAJointPastItsLimitIsReportedNotReached) {
  // The shoulder-wrist distance depends on the elbow alone: a wrist target nearer the shoulder
  // than the 145° elbow limit allows cannot be reached by any legal pose.
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  const double lu = model.joint(kElbowFlexion).p_PJ.norm();
  const double lf = model.joint(kWristFlexion).p_PJ.norm();
  const double at_limit = std::sqrt(lu * lu + lf * lf - 2 * lu * lf * std::cos(35.0 * M_PI / 180));
  KeyPoseTargets targets;
  targets.p_KW = model.p_KS() + Eigen::Vector3d(0.0, -0.5, -0.5).normalized() * (0.8 * at_limit);
  for (IkMethod m : kMethods) {
    IkOptions options;
    options.method = m;
    const IkResult r = SolveKeyPose(model, targets, model.q_b(), options);
    EXPECT_EQ(r.status, IkStatus::kUnreachable) << ToString(m);
    EXPECT_TRUE(WithinLimits(model, r.q));
    EXPECT_NEAR(r.q[kElbowFlexion], model.upper()[kElbowFlexion], 1e-9);
    EXPECT_NEAR(r.residual_m, 0.2 * at_limit, 1e-4);
  }
}

TEST(Ik, UnreachableTargetsReturnTheBestPose) {
  // A twelfth (C4 to G5, 11 white keys of 23.5 mm) for a small hand, and a point behind the
  // keyboard: status unreachable, a legal pose and its residual.
  ArmModelOptions small;
  small.hand_length_mm = 165.0;
  small.stature_m = 1.60;
  const ArmModel model(small, Side::kRight);
  KeyPoseTargets twelfth;
  twelfth.p_KF[0] = Eigen::Vector3d(23.5 * 0.0235, 0.0, -0.03);
  twelfth.p_KF[4] = Eigen::Vector3d(34.5 * 0.0235, 0.0, -0.03);
  KeyPoseTargets behind;
  behind.p_KF[1] = Eigen::Vector3d(0.6, -0.1, -0.6);
  for (const KeyPoseTargets& targets : {twelfth, behind}) {
    for (IkMethod m : kMethods) {
      IkOptions options;
      options.method = m;
      const IkResult r = SolveKeyPose(model, targets, model.q_b(), options);
      EXPECT_EQ(r.status, IkStatus::kUnreachable) << ToString(m);
      EXPECT_TRUE(WithinLimits(model, r.q));
      EXPECT_GT(r.residual_m, 0.005);
      EXPECT_NEAR(WorstDistance(model, r.q, targets), r.residual_m, 1e-12);
      EXPECT_LE(r.iterations, options.max_iterations);
    }
  }
}

TEST(Ik, BadInputIsAnError) {
  const ArmModel model(ArmModelOptions{}, Side::kLeft);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  KeyPoseTargets targets;
  targets.p_KF[1] = Eigen::Vector3d(nan, 0.0, 0.0);
  EXPECT_THROW(SolveKeyPose(model, targets, model.q_b(), IkOptions{}), Error);
  targets.p_KF[1] = Eigen::Vector3d(100.0, 0.0, 0.0);
  EXPECT_THROW(SolveKeyPose(model, targets, model.q_b(), IkOptions{}), Error);
  targets.p_KF[1] = Eigen::Vector3d(0.4, 0.0, -0.05);
  JointVector q0 = model.q_b();
  q0[3] = nan;
  EXPECT_THROW(SolveKeyPose(model, targets, q0, IkOptions{}), Error);
}

TEST(Ik, StartPoseOutsideTheLimitsIsClampedAndNeverNaN) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  JointVector q0 = model.upper() + JointVector::Constant(1.0);  // everything past its limit
  std::mt19937 rng(19);
  const KeyPoseTargets targets = TargetsOf(model, NearbyPose(model, &rng), 31);
  for (IkMethod m : kMethods) {
    IkOptions options;
    options.method = m;
    const IkResult r = SolveKeyPose(model, targets, q0, options);
    EXPECT_TRUE(WithinLimits(model, r.q)) << ToString(m);
    EXPECT_TRUE(std::isfinite(r.residual_m));
  }
}

TEST(Ik, SingularStartAndOutOfReachTargetsStayFinite) {
  // The zero pose is singular (straight arm, straight fingers); the target lies past the end
  // of the straight arm, so the answer is the stretched arm, damped, finite and within limits.
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  KeyPoseTargets targets;
  targets.p_KF[2] = model.p_KS() + Eigen::Vector3d(0.0, -1.2 * model.reach_m(), 0.0);
  for (IkMethod m : kMethods) {
    IkOptions options;
    options.method = m;
    const IkResult r = SolveKeyPose(model, targets, JointVector::Zero(), options);
    EXPECT_EQ(r.status, IkStatus::kUnreachable) << ToString(m);
    EXPECT_TRUE(WithinLimits(model, r.q));
    EXPECT_TRUE(std::isfinite(r.residual_m));
    EXPECT_GT(r.residual_m, 0.1 * model.reach_m());
  }
}

// Starts in corners of the joint box with targets pushing farther out: every joint that moves a
// constrained point ends up on its limit within one step, so J D Jᵀ is zero. The damping was
// relative to it (1e-312, denormal), y overflowed and D Jᵀ y gave 0 · inf = NaN steps (found
// behind a non-finite pose with method B on K. 545). The result must stay finite, inside the
// limits, its residual the true one, and never worse than the start.
TEST(Ik, EveryMovingJointOnItsLimitGivesFiniteSteps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Side side : {Side::kRight, Side::kLeft}) {
    const ArmModel model(ArmModelOptions{}, side);
    for (int trial = 0; trial < 60; ++trial) {
      JointVector q0, q1;
      for (int j = 0; j < kNumJoints; ++j) {
        const double span = model.upper()[j] - model.lower()[j];
        q0[j] = model.lower()[j] + (unit(rng) < 0.5 ? 0.0 : span);
        q1[j] = model.lower()[j] + unit(rng) * span;
      }
      const unsigned mask = 1 + rng() % 31;
      KeyPoseTargets targets = TargetsOf(model, q1, mask);
      for (auto& p : targets.p_KF) {
        if (p) *p += 0.3 * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
      }
      const double start = WorstDistance(model, q0, targets);
      for (IkMethod m : kMethods) {
        IkOptions options;
        options.method = m;
        const IkResult r = SolveKeyPose(model, targets, q0, options);
        ASSERT_TRUE(WithinLimits(model, r.q)) << ToString(m) << " trial " << trial;
        ASSERT_TRUE(std::isfinite(r.residual_m));
        EXPECT_NEAR(r.residual_m, WorstDistance(model, r.q, targets), 1e-9);
        EXPECT_LE(r.residual_m, start + 1e-12);
      }
    }
  }
}

TEST(Ik, IdentityCovarianceAndWristTargetsWork) {
  ArmModelOptions o;
  o.prior_covariance = PriorCovariance::kIdentity;
  const ArmModel model(o, Side::kLeft);
  std::mt19937 rng(23);
  const JointVector truth = NearbyPose(model, &rng);
  KeyPoseTargets targets = TargetsOf(model, truth, 0b10101);
  ArmData data;
  ForwardKinematics(model, truth, &data);
  targets.p_KW = data.p_KP[kWristPoint];
  for (IkMethod m : kMethods) {
    IkOptions options;
    options.method = m;
    const IkResult r = SolveKeyPose(model, targets, model.q_b(), options);
    EXPECT_EQ(r.status, IkStatus::kConverged) << ToString(m);
    ForwardKinematics(model, r.q, &data);
    EXPECT_LT((data.p_KP[kWristPoint] - *targets.p_KW).norm(), options.tolerance_m);
  }
}

}  // namespace
}  // namespace ph::solver
