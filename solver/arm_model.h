// The 27-joint arm-hand kinematic model of one side: options (plain numbers) and the immutable
// model.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string_view>

#include "solver/shoulder_placement.h"

namespace ph::solver {

inline constexpr int kNumJoints = 27;
// The five fingertip pads (pianists' numbering 1..5 maps to 0..4) and the wrist centre.
inline constexpr int kNumFingers = 5;
inline constexpr int kWristPoint = 5;
inline constexpr int kNumPoints = 6;

// Joint angles of one arm in radians, in the order of kJointNames.
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

enum class Side { kLeft, kRight };

// Joint order (DESIGN.md): shoulder 3, elbow, forearm, wrist 2, thumb 4, index..little 4 each.
inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "shoulder_flexion",    "shoulder_abduction", "shoulder_rotation",  "elbow_flexion",
    "forearm_pronation",   "wrist_flexion",      "wrist_deviation",    "thumb_cmc_flexion",
    "thumb_cmc_abduction", "thumb_mcp_flexion",  "thumb_ip_flexion",   "index_mcp_abduction",
    "index_mcp_flexion",   "index_pip_flexion",  "index_dip_flexion",  "middle_mcp_abduction",
    "middle_mcp_flexion",  "middle_pip_flexion", "middle_dip_flexion", "ring_mcp_abduction",
    "ring_mcp_flexion",    "ring_pip_flexion",   "ring_dip_flexion",   "little_mcp_abduction",
    "little_mcp_flexion",  "little_pip_flexion", "little_dip_flexion"};

inline constexpr int kShoulderFlexion = 0;
inline constexpr int kElbowFlexion = 3;
inline constexpr int kForearmPronation = 4;
inline constexpr int kWristFlexion = 5;
inline constexpr int kWristDeviation = 6;
inline constexpr int kThumbFirstJoint = 7;
// First joint (MCP abduction) of finger 2..5 (index..little): 11, 15, 19, 23.
constexpr int FingerFirstJoint(int finger) {
  return finger == 1 ? 7 : 11 + 4 * (finger - 2);
}

// The index of a joint name in kJointNames, or -1.
int JointIndex(std::string_view name);

// Per-joint limits, rest pose and prior, in degrees as in anatomy.md §1.5, and the method-B
// weight (dimensionless; Eq. (4)).
struct JointParameters {
  double lower_deg = 0.0;
  double upper_deg = 0.0;
  double rest_deg = 0.0;   // q_b
  double sigma_deg = 1.0;  // prior standard deviation; Sigma = diag(sigma^2) in rad^2
  double weight = 1.0;     // W_jj of Eq. (4)
};

// One long finger (index..little). Lengths are ratios of hand length (Buchholz et al. 1992),
// offsets across the palm ratios of hand breadth.
struct FingerGeometry {
  double metacarpal_ratio = 0.446;  // wrist crease -> MCP along the hand axis
  double proximal_ratio = 0.266;
  double middle_ratio = 0.170;
  double distal_ratio = 0.108;    // DIP -> fingertip
  double mcp_offset_ratio = 0.0;  // MCP centre across the palm, radial positive, of breadth
  double fan_deg = 0.0;           // metacarpal direction about the palm normal, ulnar positive
  double rest_spread_deg = 0.0;   // fixed MCP spread back toward radial
  double arch_deg = 0.0;          // fixed CMC flexion making the palm arch
};

// The thumb: CMC place and pre-rotation in the hand frame, then its links.
struct ThumbGeometry {
  double cmc_distal_ratio = 0.073;        // of hand length, from the wrist crease
  double cmc_radial_ratio = 0.196;        // of hand breadth, from the 3rd metacarpal axis
  double cmc_palmar_ratio = 0.05;         // of hand length
  double yaw_deg = 36.0;                  // about the palm normal, toward radial
  double pitch_deg = -20.0;               // toward the palm positive (negative: dorsal)
  double roll_deg = -60.0;                // about the metacarpal: pad turned toward the fingers
  double cmc_axis_offset_ratio = 0.0256;  // CMC flexion -> abduction axis, of hand length
  double metacarpal_ratio = 0.251;
  double proximal_ratio = 0.196;
  double distal_ratio = 0.158;  // IP -> tip
};

enum class PriorCovariance {
  kAnatomical,  // Sigma = diag(sigma_deg^2) from the joint table (elbow, wrist narrow)
  kIdentity,    // Sigma = I, as in the paper's experiment (§V-D)
};

// Everything that defines an arm-hand model. Defaults are the values of anatomy.md §1–2 and
// equal config/hand/default.toml.
struct ArmModelOptions {
  double hand_length_mm = 190.0;     // HL: scales every hand length
  double hand_breadth_ratio = 0.41;  // HB / HL (Buchholz: 80 / 195)
  double stature_m = 1.75;           // H: scales the arm
  double upper_arm_ratio = 0.186;    // shoulder -> elbow, of stature (Drillis–Contini)
  double forearm_ratio = 0.146;      // elbow -> wrist, of stature
  // Key-contact pad: this fraction of the distal segment behind the tip, and this far (ratio
  // of hand length) to the palmar side of the bone axis.
  double pad_back_ratio = 0.25;
  double pad_depth_ratio = 0.025;
  ThumbGeometry thumb;
  std::array<FingerGeometry, 4> fingers = DefaultFingers();  // index, middle, ring, little
  std::array<JointParameters, kNumJoints> joints = DefaultJoints();
  PriorCovariance prior_covariance = PriorCovariance::kAnatomical;
  ShoulderPlacementOptions placement;

  static std::array<FingerGeometry, 4> DefaultFingers();
  static std::array<JointParameters, kNumJoints> DefaultJoints();
};

// One revolute joint: its frame J sits in its parent's (post-rotation) frame P at the fixed
// offset (R_PJ, p_PJ) and rotates about axis_J.
struct Joint {
  std::string_view name;
  int parent = -1;  // -1: the shoulder base frame B
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();     // m
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  // unit
  // Set by ArmModel for the fast path of forward kinematics: axis_J = axis_sign · e_axis_index,
  // and whether R_PJ is the identity.
  int axis_index = 2;
  double axis_sign = 1.0;
  bool R_PJ_is_identity = true;
};

// A point carried by a joint frame: a fingertip pad or the wrist centre.
struct BodyPoint {
  int joint = 0;                                   // the frame it moves with
  Eigen::Vector3d p_JP = Eigen::Vector3d::Zero();  // m, in that frame
  std::uint32_t chain = 0;                         // bit j set when joint j moves the point
};

// The immutable model of one arm. Local frames (right arm): X distal, Y radial, Z dorsal; in the
// zero pose the arm hangs down (−y of K) with the thumb forward (−z of K). The left arm is the
// mirror image through the plane x = placement.centre_x_m: the same q gives mirrored poses.
class ArmModel {
 public:
  ArmModel(const ArmModelOptions& options, Side side);

  Side side() const { return side_; }
  const ArmModelOptions& options() const { return options_; }
  const Joint& joint(int i) const { return joints_[i]; }
  const BodyPoint& point(int i) const { return points_[i]; }
  // The shoulder base frame B in K: its origin is the shoulder joint centre.
  const Eigen::Matrix3d& R_KB() const { return R_KB_; }
  const Eigen::Vector3d& p_KS() const { return p_KS_; }

  // Joint limits, rest pose q_b and prior in radians; Sigma's diagonal in rad^2; W's diagonal.
  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }
  const JointVector& q_b() const { return q_b_; }
  const JointVector& sigma_squared() const { return sigma_squared_; }
  const JointVector& weight() const { return weight_; }

  // Eq. (7): E(q) = (q − q_b)ᵀ Sigma⁻¹ (q − q_b), dimensionless.
  double PriorEnergy(const JointVector& q) const;
  // The longest distance any point can be from the shoulder, m (a bound for sanity checks).
  double reach_m() const { return reach_m_; }

 private:
  ArmModelOptions options_;
  Side side_;
  std::array<Joint, kNumJoints> joints_;
  std::array<BodyPoint, kNumPoints> points_;
  Eigen::Matrix3d R_KB_;
  Eigen::Vector3d p_KS_;
  JointVector lower_, upper_, q_b_, sigma_squared_, weight_;
  double reach_m_ = 0.0;
};

}  // namespace ph::solver
