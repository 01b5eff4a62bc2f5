// Places the primitives of the hand and forearm along the rest-pose bones and evaluates their
// smooth union.
#include "scene/sdf_body.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "scene/skeleton.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

// Marks a forearm primitive: its bone is 3 (elbow) or 4 (pronation) by position along it.
constexpr int kForearmBone = -1;

// Iñigo Quilez's rounded cone in 2D: x along the axis (0..h), rho the radial distance.
double RoundCone(double x, double rho, double r0, double r1, double h) {
  if (h <= 0.0) return std::sqrt(x * x + rho * rho) - r0;
  const double b = (r0 - r1) / h;
  const double a = std::sqrt(std::max(0.0, 1.0 - b * b));
  const double k = -b * rho + a * x;
  if (k < 0.0) return std::sqrt(x * x + rho * rho) - r0;
  if (k > a * h) return std::sqrt((x - h) * (x - h) + rho * rho) - r1;
  return a * rho + b * x - r0;
}

// A frame with X along `axis` and Z as close to `up` as possible (both in K).
Eigen::Matrix3d FrameAlong(const Eigen::Vector3d& axis, const Eigen::Vector3d& up) {
  const Eigen::Vector3d x = axis.normalized();
  const Eigen::Vector3d z = (up - up.dot(x) * x).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

// A cone from a to b (K, m) with half-thickness r0 -> r1 (local Z) and width ratio ey.
SdfPrimitive Cone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& up,
                  double r0, double r1, double ey, double oz, int bone) {
  SdfPrimitive p;
  p.R_KL = FrameAlong(b - a, up);
  p.p_KL = a;
  p.length = (b - a).norm();
  p.r0 = r0;
  p.r1 = r1;
  p.ey = ey;
  p.oz = oz;
  p.bone = bone;
  PH_CHECK(std::abs(r0 - r1) < p.length);
  return p;
}

SdfPrimitive Ellipsoid(const Eigen::Vector3d& c, const Eigen::Matrix3d& R_KL, double ax, double ay,
                       double az, int bone) {
  SdfPrimitive p;
  p.R_KL = R_KL;
  p.p_KL = c;
  p.length = 0.0;
  p.r0 = p.r1 = ax;
  p.ey = ay / ax;
  p.ez = az / ax;
  p.bone = bone;
  return p;
}

double GroupEval(const SdfGroup& g, const Eigen::Vector3d& p) {
  double v = g.primitives[0].Eval(p);
  for (size_t i = 1; i < g.primitives.size(); ++i) {
    const SdfPrimitive& q = g.primitives[i];
    const double k = q.k >= 0.0 ? q.k : g.k;
    // smin(v, q, k) = v exactly when q >= v + k; the bounding sphere proves it cheaply.
    if (((p - q.centre).norm() - q.radius) * q.stretch >= v + k) continue;
    v = SmoothMin(v, q.Eval(p), k);
  }
  return v;
}

// Finger breadths at the MCP, PIP, DIP and the tip (m at hand length 190 mm), index..little.
constexpr double kBreadth[4][4] = {
    {0.0200, 0.0190, 0.0168, 0.0155},
    {0.0205, 0.0195, 0.0172, 0.0160},
    {0.0190, 0.0182, 0.0163, 0.0150},
    {0.0165, 0.0158, 0.0145, 0.0135},
};

}  // namespace

double SmoothMin(double a, double b, double k) {
  if (k <= 0.0 || std::abs(a - b) >= k) return std::min(a, b);
  const double h = 0.5 + 0.5 * (b - a) / k;
  return b + (a - b) * h - k * h * (1.0 - h);
}

double SdfPrimitive::Eval(const Eigen::Vector3d& p_K) const {
  const Eigen::Vector3d l = R_KL.transpose() * (p_K - p_KL);
  double x = l.x();
  if (x < 0.0) {
    x /= cap0;
  } else if (x > length) {
    x = length + (x - length) / cap1;
  }
  const double y = l.y() / ey, z = (l.z() - oz) / ez;
  const double rho = std::sqrt(y * y + z * z);
  const double scale = std::min({1.0, ey, ez, cap0, cap1});
  return RoundCone(x, rho, r0, r1, length) * scale;
}

void SdfPrimitive::Bound() {
  const double reach = std::max(r0, r1) * std::max({1.0, ey, ez, cap0, cap1}) + std::abs(oz);
  centre = p_KL + R_KL.col(0) * (0.5 * length);
  radius = 0.5 * length + reach;
  stretch = std::min({1.0, ey, ez, cap0, cap1}) /
            std::max({1.0, ey, ez, cap0, cap1, 1.0 / cap0, 1.0 / cap1});
}

void SdfGroup::Bound() {
  for (SdfPrimitive& p : primitives)
    p.Bound();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
  for (const SdfPrimitive& p : primitives) {
    const double reach =
        std::max(p.r0, p.r1) * std::max({1.0, p.ey, p.ez, p.cap0, p.cap1}) + std::abs(p.oz);
    for (double x : {0.0, p.length}) {
      const Eigen::Vector3d c = p.p_KL + p.R_KL.col(0) * x;
      lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(reach));
      hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(reach));
    }
  }
  centre = 0.5 * (lo + hi);
  radius = 0.5 * (hi - lo).norm();
  stretch = 1.0;
  for (const SdfPrimitive& p : primitives)
    stretch = std::min(stretch, p.stretch);
}

BodySdf::BodySdf(const solver::ArmModel& model, double skin_end_from_elbow_m) {
  PH_CHECK(model.side() == solver::Side::kRight);
  const solver::ArmModelOptions& o = model.options();
  solver::ArmData data;
  solver::ForwardKinematics(model, RestPose(model), &data);
  const double hl = o.hand_length_mm * 1e-3;
  const double hb = o.hand_breadth_ratio * hl;
  const double s = hl / 0.19;
  const double mm = 1e-3 * s;  // a millimetre of the 190 mm hand
  const double depth = o.pad_depth_ratio * hl;

  // The hand frame H (bone 6 at rest): X distal, Y radial, Z dorsal.
  R_KH_ = data.R_KJ[solver::kWristDeviation];
  p_KH_ = data.p_KJ[solver::kWristDeviation];
  const Eigen::Vector3d hx = R_KH_.col(0), hz = R_KH_.col(2);
  auto H = [&](double x, double y, double z) {
    return Eigen::Vector3d(p_KH_ + R_KH_ * Eigen::Vector3d(x, y, z));
  };
  auto to_H = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(R_KH_.transpose() * (p - p_KH_));
  };

  // Palm: metacarpals fused by a wide blend, the carpus, thenar and hypothenar pads, knuckles.
  palm_.k = 10 * mm;
  palm_.primitives.push_back(Cone(H(-0.005 * hl, 0, -0.003 * hl),
                                  H(0.10 * hl, -0.02 * hb, -0.02 * hl), hz, 17.5 * mm, 17 * mm, 1.7,
                                  0.0, solver::kWristDeviation));
  for (int k = 0; k < 4; ++k) {
    const int j = solver::FingerFirstJoint(k + 2);
    const Eigen::Vector3d m = to_H(data.p_KJ[j]);
    const double half_t = (k == 3 ? 10.5 : k == 2 ? 12.0 : 12.5) * mm;
    const double half_w = 0.5 * kBreadth[k][0] * s * 0.95;
    palm_.primitives.push_back(Cone(H(0.10 * hl, 0.55 * m.y(), 0.4 * m.z()), data.p_KJ[j], hz,
                                    half_t * 0.92, half_t, half_w / half_t, -4.5 * mm,
                                    solver::kWristDeviation));
  }
  {
    const Eigen::Matrix3d r =
        R_KH_ * Eigen::AngleAxisd(-0.12, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    palm_.primitives.push_back(Ellipsoid(H(0.20 * hl, -0.36 * hb, -0.058 * hl), r, 0.17 * hl,
                                         0.068 * hl, 0.055 * hl, solver::kWristDeviation));
  }
  {
    const Eigen::Vector3d c = to_H(data.p_KJ[7]), m = to_H(data.p_KJ[9]);
    const Eigen::Matrix3d r = FrameAlong(R_KH_ * (m - c), hz);
    palm_.primitives.push_back(
        Ellipsoid(H(0.17 * hl, 0.09 * hb, -0.068 * hl), r, 0.15 * hl, 0.095 * hl, 0.068 * hl, 8));
  }
  // Forearm, in the pronated forearm frame (bone 4): w is the distance from the wrist.
  const Eigen::Matrix3d R4 = data.R_KJ[solver::kForearmPronation];
  elbow_ = data.p_KJ[solver::kForearmPronation];
  const double lf = o.forearm_ratio * o.stature_m;
  wrist_ = elbow_ + R4.col(0) * lf;
  auto F = [&](double w, double y, double z) {
    return Eigen::Vector3d(elbow_ + R4 * Eigen::Vector3d(lf - w, y, z));
  };
  const double w_end = lf - skin_end_from_elbow_m;
  {
    // One tapering cone from inside the sleeve to the wrist, flatter than round: two cones of
    // different flatness blended left ridges where they cross.
    const double r0 = 33 * mm, cap0 = 0.35;
    SdfPrimitive fb = Cone(F(w_end - cap0 * r0, 0, 0), F(0.015, 0, 0), R4.col(2), r0, 19.5 * mm,
                           1.38, 0.0, kForearmBone);
    fb.cap0 = cap0;
    // The forearm meets the palm's cap at the wrist with a tighter blend than the palm's own:
    // at 10 mm the two similar widths swelled into a bulge 4 mm proud on the radial side of the
    // wrist (the wrist is the arm's narrowest point, not a bulge); 6 mm leaves a slight waist.
    fb.k = 6 * mm;
    palm_.primitives.push_back(fb);
    // The head of the ulna, dorsal on the little-finger side of the wrist: a knob about 2.6 mm
    // proud of the forearm's ulnar-dorsal surface, with a tight blend. Bigger (9 x 7 x 7 mm at
    // (-23, 9) mm) and blended with the palm's 10 mm it stood 7.2 mm proud, 3 mm of it the
    // blend's swelling (2.8 mm sideways too): the lump on the back of the wrist in the
    // overhead frames.
    SdfPrimitive ulna =
        Ellipsoid(F(0.022, -21.5 * mm, 7.5 * mm), R4, 10 * mm, 6.5 * mm, 6.5 * mm, kForearmBone);
    ulna.k = 5 * mm;
    palm_.primitives.push_back(ulna);
  }
  palm_.Bound();

  // Knuckles (metacarpal heads) join the palm with a tighter blend.
  for (int k = 0; k < 4; ++k) {
    const int j = solver::FingerFirstJoint(k + 2);
    const double r = 0.40 * kBreadth[k][0] * s;
    palm_.primitives.push_back(Ellipsoid(data.p_KJ[j] + hz * 2.5 * mm - hx * 1.0 * mm, R_KH_, r, r,
                                         0.9 * r, solver::kWristDeviation));
  }

  // Long fingers: tapered phalanges, the distal one shaped so its palmar surface passes
  // through the pad point; joined to each other by a small blend (knuckle rounding).
  for (int k = 0; k < 4; ++k) {
    const int j = solver::FingerFirstJoint(k + 2);
    const double* b = kBreadth[k];
    SdfGroup& g = digits_[k + 1];
    g.k = 3.5 * mm;
    g.join_k = 5 * mm;
    const double tp = 0.85, tm = 0.82;
    g.primitives.push_back(Cone(data.p_KJ[j + 1], data.p_KJ[j + 2], data.R_KJ[j + 1].col(2),
                                0.5 * tp * b[0] * s, 0.5 * tp * b[1] * s, 1.0 / tp, -0.5 * mm,
                                j + 1));
    g.primitives.push_back(Cone(data.p_KJ[j + 2], data.p_KJ[j + 3], data.R_KJ[j + 2].col(2),
                                0.5 * tm * b[1] * s * 0.97, 0.5 * tm * b[2] * s, 1.0 / tm,
                                -0.3 * mm, j + 2));
    // Knuckles: the heads of the proximal and middle phalanges show on the dorsal side.
    for (int joint : {j + 2, j + 3}) {
      const double half_t = 0.5 * tm * b[joint - j - 1] * s, half_w = 0.5 * b[joint - j - 1] * s;
      const Eigen::Vector3d up =
          (data.R_KJ[joint - 1].col(2) + data.R_KJ[joint].col(2)).normalized();
      const Eigen::Matrix3d r = FrameAlong(data.R_KJ[joint - 1].col(0), up);
      g.primitives.push_back(Ellipsoid(data.p_KJ[joint] + up * 0.3 * half_t, r, 0.55 * half_t,
                                       0.8 * half_w, 0.72 * half_t, joint - 1));
    }
    const Eigen::Vector3d tip = FingertipEnd(model, data, k + 2);
    // As wide as the middle phalanx at the DIP, thinner on the palmar side (the DIP crease).
    const double r1 = depth + 0.8 * mm, ey = 0.5 * b[3] * s / r1;
    SdfPrimitive d = Cone(data.p_KJ[j + 3], tip, data.R_KJ[j + 3].col(2),
                          std::max(0.5 * b[2] * s / ey, 1.02 * r1), r1, ey, 0.8 * mm, j + 3);
    d.cap1 = 1.15;
    d.length -= d.cap1 * r1;
    g.primitives.push_back(d);
  }
  // Thumb: metacarpal (inside the thenar pad), proximal and distal phalanges.
  {
    SdfGroup& g = digits_[0];
    g.k = 4 * mm;
    g.join_k = 13 * mm;
    g.primitives.push_back(Cone(data.p_KJ[7], data.p_KJ[9], data.R_KJ[8].col(2), 10 * mm, 8.5 * mm,
                                1.25, -1.5 * mm, 8));
    g.primitives.push_back(Cone(data.p_KJ[9], data.p_KJ[10], data.R_KJ[9].col(2), 8.5 * mm,
                                8.0 * mm, 1.3, -0.5 * mm, 9));
    const Eigen::Vector3d tip = FingertipEnd(model, data, 1);
    const double r1 = depth + 1.2 * mm;
    SdfPrimitive d =
        Cone(data.p_KJ[10], tip, data.R_KJ[10].col(2), r1 * 1.15, r1, 10 * mm / r1, 0.8 * mm, 10);
    d.cap1 = 1.15;
    d.length -= d.cap1 * r1;
    g.primitives.push_back(d);
  }
  for (SdfGroup& g : digits_)
    g.Bound();

  // Put each pad point on the surface: shift the distal phalanx's section along its Z (the pad
  // lies on its palmar symmetry line, so the normal there stays palmar).
  for (int f = 1; f <= 5; ++f) {
    SdfPrimitive& d = digits_[f - 1].primitives.back();
    const Eigen::Vector3d pad = data.p_KP[f - 1];
    double lo = -d.r1, hi = d.r1;
    for (int it = 0; it < 60; ++it) {
      d.oz = 0.5 * (lo + hi);
      (Eval(pad) > 0.0 ? hi : lo) = d.oz;
    }
    digits_[f - 1].Bound();
  }

  // Bounds in H.
  lower_H_ = Eigen::Vector3d::Constant(1e30);
  upper_H_ = Eigen::Vector3d::Constant(-1e30);
  auto grow = [&](const SdfGroup& g) {
    for (const SdfPrimitive& p : g.primitives) {
      const double reach = std::max(p.r0, p.r1) * std::max({1.0, p.ey, p.ez}) + std::abs(p.oz) +
                           std::max(g.k, g.join_k);
      for (double x : {-p.r0 * p.cap0, p.length + p.r1 * p.cap1}) {
        const Eigen::Vector3d c = to_H(p.p_KL + p.R_KL.col(0) * x);
        lower_H_ = lower_H_.cwiseMin(c - Eigen::Vector3d::Constant(reach));
        upper_H_ = upper_H_.cwiseMax(c + Eigen::Vector3d::Constant(reach));
      }
    }
  };
  palm_.Bound();
  grow(palm_);
  for (const SdfGroup& g : digits_)
    grow(g);
}

double BodySdf::EvalPalm(const Eigen::Vector3d& p) const {
  return GroupEval(palm_, p);
}

double BodySdf::Eval(const Eigen::Vector3d& p_K) const {
  const double palm = EvalPalm(p_K);
  double f = palm;
  for (const SdfGroup& g : digits_) {
    // smin(G, palm, k) = palm exactly when G >= palm + k. G is at least the distance to the
    // bounding sphere times the group's worst stretch ratio, which proves it cheaply.
    if (((p_K - g.centre).norm() - g.radius) * g.stretch >= palm + g.join_k) continue;
    f = std::min(f, SmoothMin(GroupEval(g, p_K), palm, g.join_k));
  }
  return f;
}

Eigen::Vector3d BodySdf::Gradient(const Eigen::Vector3d& p_K, double h) const {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d a = p_K, b = p_K;
    a[i] += h;
    b[i] -= h;
    g[i] = (Eval(a) - Eval(b)) / (2 * h);
  }
  return g;
}

int BodySdf::NearestBone(const Eigen::Vector3d& p_K) const {
  double best = std::numeric_limits<double>::infinity();
  int bone = solver::kWristDeviation;
  auto visit = [&](const SdfGroup& g) {
    for (const SdfPrimitive& p : g.primitives) {
      const double d = p.Eval(p_K);
      if (d < best) {
        best = d;
        bone = p.bone;
      }
    }
  };
  visit(palm_);
  for (const SdfGroup& g : digits_)
    visit(g);
  if (bone == kForearmBone) {
    const Eigen::Vector3d axis = wrist_ - elbow_;
    const double t = (p_K - elbow_).dot(axis) / axis.squaredNorm();
    bone = t > 0.5 ? solver::kForearmPronation : solver::kElbowFlexion;
  }
  return bone;
}

}  // namespace ph::scene
