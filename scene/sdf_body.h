// The signed-distance body of one right hand and forearm at the rest pose: tapered elliptical
// capsules and ellipsoids along the bones, blended with a smooth minimum.
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

#include "solver/arm_model.h"

namespace ph::scene {

// One primitive: a rounded cone along local X from 0 to length (radii r0, r1), its cross-section
// stretched by ey (local Y) and ez (local Z) about an axis shifted by oz along local Z, its end
// caps squashed along X by cap0 / cap1. An ellipsoid is a cone of length 0. Frame in K (m).
struct SdfPrimitive {
  Eigen::Matrix3d R_KL = Eigen::Matrix3d::Identity();  // columns: local X, Y, Z in K
  Eigen::Vector3d p_KL = Eigen::Vector3d::Zero();      // m
  double length = 0.0;                                 // m
  double r0 = 0.01, r1 = 0.01;                         // m
  double ey = 1.0, ez = 1.0, oz = 0.0;                 // ratios; oz in m
  double cap0 = 1.0, cap1 = 1.0;                       // ratios
  // Blend radius against the group's earlier primitives (m); negative: the group's k. A small
  // bony landmark takes a tighter blend than the soft tissue it sits on, or the group's wide
  // blend swells it into a lump.
  double k = -1.0;
  int bone = 0;  // scene/skeleton.h numbering
  // A bounding sphere (K, m) and a lower bound of Eval / (distance to the shape), set by Bound.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0, stretch = 1.0;
  void Bound();

  // A lower bound of the Euclidean distance (1-Lipschitz), negative inside; m.
  double Eval(const Eigen::Vector3d& p_K) const;
};

// Primitives smoothly joined with blend radius k (m), plus a bounding sphere for culling.
struct SdfGroup {
  std::vector<SdfPrimitive> primitives;
  double k = 0.0;
  double join_k = 0.0;  // blend radius against the palm-and-forearm group
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double stretch = 1.0;  // a lower bound of (group value) / (distance to its shape)
  void Bound();
};

// The body: F = min over digits d of smin(G_d, P, k_d), P the palm and forearm. Digits are joined
// to the palm only, so neighbouring fingers never web together. 1-Lipschitz, negative inside.
class BodySdf {
 public:
  BodySdf() = default;
  // Builds the body of `model` (which must be a right arm) at its rest pose.
  explicit BodySdf(const solver::ArmModel& model, double skin_end_from_elbow_m);

  double Eval(const Eigen::Vector3d& p_K) const;
  // Central-difference gradient (unit length up to the field's accuracy).
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p_K, double h = 1e-5) const;
  // The bone of the primitive with the smallest distance at p_K.
  int NearestBone(const Eigen::Vector3d& p_K) const;

  // Axis-aligned bounds of the body in the hand frame H (bone 6 at rest), m.
  Eigen::Vector3d lower_H() const { return lower_H_; }
  Eigen::Vector3d upper_H() const { return upper_H_; }
  const Eigen::Matrix3d& R_KH() const { return R_KH_; }
  const Eigen::Vector3d& p_KH() const { return p_KH_; }
  // Forearm axis in K at rest: elbow and wrist centre, m.
  const Eigen::Vector3d& elbow() const { return elbow_; }
  const Eigen::Vector3d& wrist() const { return wrist_; }

 private:
  double EvalPalm(const Eigen::Vector3d& p) const;
  SdfGroup palm_;
  std::array<SdfGroup, 5> digits_;  // thumb, index..little
  Eigen::Matrix3d R_KH_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_KH_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lower_H_ = Eigen::Vector3d::Zero(), upper_H_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_ = Eigen::Vector3d::Zero(), wrist_ = Eigen::Vector3d::Zero();
};

// The polynomial smooth minimum (Quilez): exactly min(a, b) when |a − b| >= k, and a convex
// combination of the gradients elsewhere, so it keeps the 1-Lipschitz bound.
double SmoothMin(double a, double b, double k);

}  // namespace ph::scene
