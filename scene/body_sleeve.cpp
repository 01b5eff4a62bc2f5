// The sleeve as a surface of revolution about a bent axis: a closed profile (outer cap, outer
// tube, cuff band, lip, inner tube, inner cap) swept along shoulder → elbow arc → forearm.
#include "scene/body_sleeve.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "scene/body_nails.h"
#include "scene/skeleton.h"

namespace ph::scene {
namespace {

constexpr double kPi = std::numbers::pi;

// One ring of the profile: arc length along the axis (m, negative beyond the shoulder), offset
// from the cloth's middle surface (m), and a scale toward the axis (0 at a pole).
struct ProfilePoint {
  double sigma, offset, scale;
};

double SmoothStep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Soft folds of the cloth, in units of the fold amplitude: outer and inner surfaces move
// together, so the cloth keeps its thickness, and nothing moves inward by more than one
// amplitude (the clearance to the skin is larger). Up the arm, a few slanted waves round and
// along the sleeve, faded out at the shoulder. Toward the cuff they turn into the gathers of a
// sleeve sewn into a narrower band: pleats along the arm, four to nine round it, strongest about
// 1 cm above the seam, with the cloth bloused a little outward, and pinched to the band's width
// at the seam itself. The cuff band is stiffer: shallow creases at a third of the amplitude. All of
// it is in the rest mesh, so it moves rigidly with the arm.
double Folds(double sigma, double phi, double cuff_start) {
  const double up = SmoothStep(sigma / 0.05) * (0.5 * std::sin(3 * phi + 0.7 + 20 * sigma) +
                                                0.3 * std::sin(5 * phi + 60 * sigma) +
                                                0.2 * std::sin(2 * phi + 95 * sigma + 2.0));
  const double d = cuff_start - sigma;  // above the seam, m
  // On the band, soft creases slanting across it (its cloth buckles a little round the wrist).
  const double x = sigma - cuff_start;
  const double band =
      0.35 * (0.5 * std::sin(5 * phi + 1.1 + 90 * x) + 0.3 * std::sin(7 * phi + 0.3 - 120 * x) +
              0.2 * std::sin(3 * phi + 2.0));
  if (d <= 0) return band;
  // Gathers take over from the sleeve's folds over the last 6 cm above the seam.
  const double mix = 1.0 - SmoothStep((d - 0.02) / 0.04);
  const double rise = SmoothStep(d / 0.008);  // from the seam's pinch to full pleats
  const double pleats = 0.5 * std::sin(6 * phi + 0.3 + 25 * d) +
                        0.3 * std::sin(9 * phi + 1.7 - 40 * d) +
                        0.2 * std::sin(4 * phi + 2.4 + 10 * d);
  const double gathers = rise * (0.75 * pleats + 0.25) + (1.0 - rise) * band - rise * (1.0 - rise);
  return (1.0 - mix) * up + mix * gathers;
}

}  // namespace

SleeveMesh BuildSleeve(const solver::ArmModel& model, const solver::ArmData& rest,
                       const SleeveShape& shape) {
  const double k_arm = model.options().stature_m / 1.75;
  const Eigen::Vector3d S = model.p_KS();
  const Eigen::Vector3d E = rest.p_KJ[solver::kElbowFlexion];
  const Eigen::Matrix3d& R4 = rest.R_KJ[solver::kForearmPronation];
  const Eigen::Vector3d d1 = (E - S).normalized(), d2 = R4.col(0);
  const double upper = (E - S).norm();
  const double theta = std::acos(std::clamp(d1.dot(d2), -1.0, 1.0));
  const double rho = 0.075 * k_arm;  // bend radius of the axis at the elbow
  const double tangent = rho * std::tan(0.5 * theta);
  if (theta < 1e-3 || theta > 0.75 * kPi)
    throw Error("sleeve: the rest pose's elbow must be bent between 0 and 135 degrees");
  if (shape.end_from_elbow_m < tangent + shape.cuff_height_m + 0.01 || tangent > 0.5 * upper)
    throw Error("sleeve: the cuff lies inside the elbow bend; end it further down the forearm");
  const double arc = rho * theta;
  const double sigma_a = upper - tangent, sigma_b = sigma_a + arc;
  const double sigma_c = sigma_b + (shape.end_from_elbow_m - tangent);
  const Eigen::Vector3d bend = d1.cross(d2).normalized();

  // Centre and tangent of the axis at arc length sigma.
  auto axis = [&](double sigma, Eigen::Vector3d* t) -> Eigen::Vector3d {
    if (sigma <= sigma_a) {
      *t = d1;
      return S + d1 * sigma;
    }
    if (sigma >= sigma_b) {
      *t = d2;
      return E + d2 * (tangent + sigma - sigma_b);
    }
    const double a = (sigma - sigma_a) / rho;
    const Eigen::Vector3d inward = bend.cross(d1);  // from the axis toward the bend centre
    const Eigen::Vector3d centre = S + d1 * sigma_a + inward * rho;
    const Eigen::AngleAxisd rot(a, bend);
    *t = rot * d1;
    return centre + rot * (-inward * rho);
  };
  // Half-axes of the middle surface: round on the upper arm, the forearm's ellipse below the
  // elbow, a little looser away from the cuff.
  const double half = 0.5 * shape.thickness_m;
  const double fy = shape.forearm_half_y_m + half, fz = shape.forearm_half_z_m + half;
  const double r_shoulder = std::max(0.062 * k_arm, std::max(fy, fz) * 1.12);
  const double r_elbow = std::max(0.054 * k_arm, std::max(fy, fz) * 1.05);
  auto radii = [&](double sigma) -> Eigen::Vector2d {
    if (sigma <= sigma_a) {
      const double r = r_shoulder + (r_elbow - r_shoulder) * std::max(0.0, sigma) / sigma_a;
      return {r, r};
    }
    const double loose = 1.0 + 0.06 * (1.0 - SmoothStep((sigma - sigma_b) / (sigma_c - sigma_b)));
    const Eigen::Vector2d fore(fy * loose, fz * loose);
    const double t = SmoothStep((sigma - sigma_a) / (sigma_b - sigma_a));
    return (1 - t) * Eigen::Vector2d(r_elbow, r_elbow) + t * fore;
  };
  // The cross-section's axes: the forearm's Y and Z, carried along the bend by rotation.
  auto section_axes = [&](double sigma, const Eigen::Vector3d& t, Eigen::Vector3d* u,
                          Eigen::Vector3d* v) {
    (void)sigma;
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(d2, t);
    *u = q * R4.col(1);
    *v = q * R4.col(2);
  };

  // The profile, from the outer pole round to the inner pole.
  std::vector<ProfilePoint> profile;
  const double r0 = radii(0)[0];
  constexpr int kCap = 8;
  for (int i = 0; i <= kCap; ++i) {
    const double a = 0.5 * kPi * i / kCap;
    profile.push_back({-0.6 * (r0 + half) * std::cos(a), half, std::sin(a)});
  }
  const double cuff_start = sigma_c - shape.cuff_height_m;
  const double stitch_high = cuff_start + 0.005, stitch_low = sigma_c - 0.005;
  const bool stitched = shape.cuff_height_m >= 0.015;  // room for two lines 5 mm inside
  auto tube = [&](double from, double to, double offset, bool cuff) {
    const double step_far = 0.010 * k_arm, step_near = 0.005 * k_arm;
    std::vector<double> sig;
    for (double x = from; from < to ? x < to : x > to;) {
      sig.push_back(x);
      const double near = std::min(std::abs(x - sigma_c), std::abs(x - 0.5 * (sigma_a + sigma_b)));
      double step = near < 0.06 ? step_near : step_far;
      // 1 mm rings over the seam and the stitching, which are a few millimetres wide.
      if (cuff && (std::abs(x - cuff_start - 0.003) < 0.011 || std::abs(x - stitch_low) < 0.004))
        step = 0.001;
      x += from < to ? step : -step;
    }
    for (double x : sig) {
      double o = offset;
      if (cuff && x > cuff_start) {
        // The cuff: a band proud of the sleeve, its top edge a rounded step 3 mm long at the
        // seam, with a line of topstitching (a groove 0.6 mm deep) 5 mm inside each edge.
        const double t = (x - cuff_start) / shape.cuff_height_m;
        const auto groove = [&](double at) {
          const double g = (x - at) / 0.0012;
          return stitched ? 0.12 * std::exp(-g * g) : 0.0;
        };
        o += shape.cuff_thickness_m *
             (std::sqrt(SmoothStep((x - cuff_start) / 0.003)) * (1.0 - 0.15 * t) -
              groove(stitch_high) - groove(stitch_low));
      }
      if (x > 0) profile.push_back({x, o, 1.0});
    }
  };
  tube(0.0, sigma_c, half, true);
  // The lip: a half circle from the cuff's outside to the sleeve's inside.
  const double o_out = half + shape.cuff_thickness_m * 0.85, o_in = -half;
  const double lip_r = 0.5 * (o_out - o_in), lip_m = 0.5 * (o_out + o_in);
  constexpr int kLip = 10;
  for (int i = 0; i <= kLip; ++i) {
    const double b = kPi * i / kLip;
    profile.push_back({sigma_c + lip_r * std::sin(b), lip_m + lip_r * std::cos(b), 1.0});
  }
  tube(sigma_c - 0.004 * k_arm, 0.0, -half, false);
  for (int i = kCap; i >= 0; --i) {
    const double a = 0.5 * kPi * i / kCap;
    profile.push_back({-0.6 * (r0 - half) * std::cos(a), -half, std::sin(a)});
  }

  // Sweep.
  constexpr int kAround = 64;
  SleeveMesh out;
  IndexedMesh& m = out.mesh;
  std::vector<uint32_t> ring_start;
  const Eigen::Vector3d forearm_axis = d2;
  const double lf = model.options().forearm_ratio * model.options().stature_m;
  for (const ProfilePoint& pp : profile) {
    Eigen::Vector3d t;
    const Eigen::Vector3d c = axis(std::max(pp.sigma, 0.0), &t) + d1 * std::min(pp.sigma, 0.0);
    Eigen::Vector3d u, v;
    section_axes(pp.sigma, t, &u, &v);
    const Eigen::Vector2d r = radii(std::max(pp.sigma, 0.0));
    int bone = 2;
    if (pp.sigma < 0) {
      bone = kBaseBone;
    } else if (pp.sigma > 0.5 * (sigma_a + sigma_b)) {
      bone =
          (c - E).dot(forearm_axis) > 0.5 * lf ? solver::kForearmPronation : solver::kElbowFlexion;
    }
    ring_start.push_back(static_cast<uint32_t>(m.positions.size()));
    const int n = pp.scale == 0.0 ? 1 : kAround;
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * kPi * k / kAround;
      const double fold = Folds(pp.sigma, phi, cuff_start) * shape.fold_m;
      m.positions.push_back(c + pp.scale * ((r[0] + pp.offset + fold) * std::cos(phi) * u +
                                            (r[1] + pp.offset + fold) * std::sin(phi) * v));
      out.bone_hint.push_back(bone);
    }
  }
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const uint32_t a = ring_start[i], b = ring_start[i + 1];
    const bool pole_a = profile[i].scale == 0.0, pole_b = profile[i + 1].scale == 0.0;
    for (uint32_t k = 0; k < kAround; ++k) {
      const uint32_t k1 = (k + 1) % kAround;
      if (pole_a) {
        m.triangles.push_back({a, b + k, b + k1});
      } else if (pole_b) {
        m.triangles.push_back({a + k, b, a + k1});
      } else {
        m.triangles.push_back({a + k, b + k, b + k1});
        m.triangles.push_back({a + k, b + k1, a + k1});
      }
    }
  }
  OrientOutward(&m);
  return out;
}

}  // namespace ph::scene
