// Builds the joint table of one arm from ArmModelOptions; the left arm mirrors the right.
#include "solver/arm_model.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>

#include "core/check.h"
#include "core/error.h"

namespace ph::solver {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle_deg) {
  return Eigen::AngleAxisd(angle_deg * kDegToRad, axis).toRotationMatrix();
}

void RequirePositive(double value, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw Error(std::string("arm model: ") + what + " must be a positive number, got " +
                std::to_string(value));
  }
}

// The right arm's chain in local frames (X distal, Y radial, Z dorsal), after anatomy.md §1.5.
void BuildRightChain(const ArmModelOptions& o, std::array<Joint, kNumJoints>* joints,
                     std::array<BodyPoint, kNumPoints>* points) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const double hl = o.hand_length_mm * 1e-3;
  const double hb = o.hand_breadth_ratio * hl;
  const double h = o.stature_m;
  auto set = [&](int i, int parent, const Eigen::Vector3d& p, const Eigen::Vector3d& axis,
                 const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
    Joint& j = (*joints)[i];
    j.name = kJointNames[i];
    j.parent = parent;
    j.p_PJ = p;
    j.R_PJ = r;
    j.axis_J = axis;
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();

  // Shoulder: flexion lifts the arm forward (about lateral), abduction sideways (about
  // posterior = −Y in the hanging pose), internal rotation about the arm's proximal direction.
  set(0, -1, zero, z);
  set(1, 0, zero, -y);
  set(2, 1, zero, -x);
  // Elbow flexion about the humero-ulnar axis, then pronation about the forearm (proximal).
  set(3, 2, x * (o.upper_arm_ratio * h), z);
  set(4, 3, zero, -x);
  // Wrist: flexion toward the palm (+Y), radial deviation (+Z).
  set(5, 4, x * (o.forearm_ratio * h), y);
  set(6, 5, zero, z);

  // Thumb: fixed CMC pre-rotation (yaw, pitch toward the palm, roll of the pad toward the
  // fingers), then CMC flexion and abduction on two offset hinges, MCP and IP.
  const ThumbGeometry& t = o.thumb;
  const Eigen::Matrix3d r_cmc = Rot(z, t.yaw_deg) * Rot(y, t.pitch_deg) * Rot(x, t.roll_deg);
  const double offset = t.cmc_axis_offset_ratio * hl;
  set(7, 6,
      Eigen::Vector3d(t.cmc_distal_ratio * hl, t.cmc_radial_ratio * hb, -t.cmc_palmar_ratio * hl),
      y, r_cmc);
  set(8, 7, x * offset, z);
  set(9, 8, x * (t.metacarpal_ratio * hl - offset), y);
  set(10, 9, x * (t.proximal_ratio * hl), y);
  const double depth = o.pad_depth_ratio * hl;
  (*points)[0].joint = 10;
  (*points)[0].p_JP = Eigen::Vector3d(t.distal_ratio * hl * (1.0 - o.pad_back_ratio), 0.0, -depth);

  // Long fingers: the metacarpal is fixed (fan about the palm normal, palm arch toward the
  // palm); the MCP frame points along the fan less the resting spread.
  for (int k = 0; k < 4; ++k) {
    const FingerGeometry& f = o.fingers[k];
    const int j = FingerFirstJoint(k + 2);
    const double l_mc = f.metacarpal_ratio * hl;
    const Eigen::Vector3d p_mcp(l_mc, f.mcp_offset_ratio * hb,
                                -l_mc * std::tan(f.arch_deg * kDegToRad));
    set(j, 6, p_mcp, z, Rot(z, -(f.fan_deg - f.rest_spread_deg)));
    set(j + 1, j, zero, y);
    set(j + 2, j + 1, x * (f.proximal_ratio * hl), y);
    set(j + 3, j + 2, x * (f.middle_ratio * hl), y);
    (*points)[k + 1].joint = j + 3;
    (*points)[k + 1].p_JP =
        Eigen::Vector3d(f.distal_ratio * hl * (1.0 - o.pad_back_ratio), 0.0, -depth);
  }
  (*points)[kWristPoint].joint = kWristFlexion;
  (*points)[kWristPoint].p_JP = zero;
}

}  // namespace

int JointIndex(std::string_view name) {
  for (int i = 0; i < kNumJoints; ++i) {
    if (kJointNames[i] == name) return i;
  }
  return -1;
}

std::array<FingerGeometry, 4> ArmModelOptions::DefaultFingers() {
  // Buchholz et al. 1992 ratios; fan and resting spread from the van der Hulst base rotation
  // (anatomy.md §1.1); MCP centres at +0.251 HB (Buchholz, index), 0, −0.23 and −0.45 HB [M];
  // palm arch from ring/little CMC flexion 10°/15° (Cobos et al. 2008).
  return {{
      {0.447, 0.245, 0.143, 0.097, 0.251, -6.8, 0.0, 0.0},
      {0.446, 0.266, 0.170, 0.108, 0.0, 3.6, 2.0, 0.0},
      {0.421, 0.244, 0.165, 0.107, -0.23, 13.8, 4.0, 10.0},
      {0.414, 0.204, 0.117, 0.093, -0.45, 23.9, 8.0, 15.0},
  }};
}

std::array<JointParameters, kNumJoints> ArmModelOptions::DefaultJoints() {
  // anatomy.md §1.5: {lower, upper, q_b, sigma} in degrees, then the Eq. (4) weight. The
  // elbow's q_b is 65° rather than 95°: with 25° shoulder flexion 95° lifts the forearm 30°
  // above horizontal and the hand 19 cm above the keys; 65° puts the forearm level and the
  // resting fingertips on the white keys (config/hand/default.toml gives the reasoning).
  return {{
      {-60, 180, 25, 8, 8},  {-30, 180, 15, 8, 8}, {-90, 70, 15, 10, 8},
      {0, 145, 65, 6, 4},    {-85, 80, 80, 5, 2},  {-70, 75, -5, 6, 1.5},
      {-30, 20, -5, 6, 1.5},  // wrist deviation
      {-15, 50, 20, 10, 1},  {0, 60, 40, 10, 1},   {-10, 55, 15, 10, 1},
      {-15, 80, 10, 12, 1},  // thumb IP
      {-20, 20, 5, 6, 1},    {-30, 90, 35, 15, 1}, {0, 110, 45, 15, 1},
      {-5, 80, 20, 12, 1},  // index
      {-15, 15, 0, 6, 1},    {-30, 90, 35, 15, 1}, {0, 110, 45, 15, 1},
      {-5, 80, 20, 12, 1},  // middle
      {-20, 20, -4, 6, 1},   {-30, 90, 35, 15, 1}, {0, 120, 45, 15, 1},
      {-5, 80, 20, 12, 1},  // ring
      {-30, 30, -10, 8, 1},  {-30, 90, 30, 15, 1}, {0, 135, 40, 15, 1},
      {-5, 90, 20, 12, 1},  // little
  }};
}

ArmModel::ArmModel(const ArmModelOptions& options, Side side) : options_(options), side_(side) {
  RequirePositive(options.hand_length_mm, "hand_length_mm");
  RequirePositive(options.stature_m, "stature_m");
  RequirePositive(options.hand_breadth_ratio, "hand_breadth_ratio");
  RequirePositive(options.upper_arm_ratio, "upper_arm_ratio");
  RequirePositive(options.forearm_ratio, "forearm_ratio");
  for (int i = 0; i < kNumJoints; ++i) {
    const JointParameters& p = options.joints[i];
    const std::string name(kJointNames[i]);
    if (!(p.lower_deg < p.upper_deg) || !(p.rest_deg >= p.lower_deg) ||
        !(p.rest_deg <= p.upper_deg)) {
      throw Error("arm model: joint " + name +
                  " needs lower_deg < upper_deg and rest_deg between them");
    }
    RequirePositive(p.sigma_deg, "sigma_deg");
    RequirePositive(p.weight, "weight");
    lower_[i] = p.lower_deg * kDegToRad;
    upper_[i] = p.upper_deg * kDegToRad;
    q_b_[i] = p.rest_deg * kDegToRad;
    const double sigma =
        options.prior_covariance == PriorCovariance::kIdentity ? 1.0 : p.sigma_deg * kDegToRad;
    sigma_squared_[i] = sigma * sigma;
    weight_[i] = p.weight;
  }

  BuildRightChain(options, &joints_, &points_);
  // Base frame B of the right arm in K: X down (distal), Y forward (radial), Z lateral.
  R_KB_ << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  p_KS_ = ShoulderPosition(options.placement, options.stature_m, side);
  if (side == Side::kLeft) {
    // Mirror through x = const: X_L = M X_R N with M = diag(−1,1,1) in K and N = diag(1,−1,1)
    // locally, so fixed parts map as N·N and a joint about a maps to one about −N a.
    const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
    const Eigen::Matrix3d n = Eigen::Vector3d(1, -1, 1).asDiagonal();
    R_KB_ = m * R_KB_ * n;
    for (Joint& j : joints_) {
      j.p_PJ = n * j.p_PJ;
      j.R_PJ = n * j.R_PJ * n;
      j.axis_J = -(n * j.axis_J);
    }
    for (BodyPoint& p : points_)
      p.p_JP = n * p.p_JP;
  }

  // Every axis of the chain is a coordinate axis of its frame; forward kinematics relies on it.
  for (Joint& j : joints_) {
    Eigen::Index k = 0;
    j.axis_J.cwiseAbs().maxCoeff(&k);
    j.axis_index = static_cast<int>(k);
    j.axis_sign = j.axis_J[k] > 0 ? 1.0 : -1.0;
    PH_CHECK(j.axis_J == j.axis_sign * Eigen::Vector3d::Unit(k));
    j.R_PJ_is_identity = j.R_PJ == Eigen::Matrix3d::Identity();
  }

  // Chains of joints moving each point, and a reach bound.
  for (BodyPoint& p : points_) {
    double length = p.p_JP.norm();
    for (int j = p.joint; j >= 0; j = joints_[j].parent) {
      p.chain |= std::uint32_t{1} << j;
      length += joints_[j].p_PJ.norm();
    }
    reach_m_ = std::max(reach_m_, length);
  }
}

double ArmModel::PriorEnergy(const JointVector& q) const {
  const JointVector d = q - q_b_;
  return (d.array().square() / sigma_squared_.array()).sum();  // Eq. (7), diagonal Sigma
}

}  // namespace ph::solver
