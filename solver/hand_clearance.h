// Clearance of the whole hand: tapered capsules around the bones that must stay out of the keys
// the hand is not playing, and the constrained step that keeps them out.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "solver/arm_model.h"
#include "solver/ik.h"
#include "solver/keyboard.h"
#include "solver/kinematics.h"

namespace ph::solver {

// The part of the hand a capsule covers (for reports).
enum class ClearancePart { kThumb, kIndex, kMiddle, kRing, kLittle, kPalm, kForearm };

// A tapered capsule carried rigidly by one joint frame: the axis from head to tail (both in that
// frame, m) and the skin's largest distance from it, growing linearly from head_radius_m to
// tail_radius_m. Together the capsules hold every vertex of the rendered skin of the hand and
// wrist at the rest pose (scene_frame_test checks it against the mesh).
struct ClearanceCapsule {
  int joint = 0;
  Eigen::Vector3d head_J = Eigen::Vector3d::Zero();
  Eigen::Vector3d tail_J = Eigen::Vector3d::Zero();
  double head_radius_m = 0.0;
  double tail_radius_m = 0.0;
  // Where its digit plays a key (HandClearance::Place): a long finger's distal capsule then ends
  // this short of the fingertip, with this tail radius, so that it holds the tip without
  // reaching past it. The full capsule's tail sphere reaches 6-7 mm beyond the tip, and a pad
  // pressing a white key just in front of a black one or beside its neighbour put it in that
  // key, where no pose with the pad held clears it: the step stalled, and its allowance let the
  // phalanx stay that deep (over five shoulder offsets, Für Elise's frames with skin in unplayed
  // keys 58.2 -> 54.0, K. 545's 95.0 -> 88.8, scene_contact_noise). A free finger keeps the full
  // tip: its sphere is the margin that keeps a fingertip from grazing the keys (every finger
  // short: Für Elise 72 frames at offset 0). So does the thumb, which plays on the side of its
  // tip: short, it halved the arm snaps, but at inset 0.8 its side grazed the key beside its
  // own (Für Elise 54 -> 66 frames) and at 0.5 free fingers went deep into keys (K. 545's
  // deepest 3.6 -> 20.5 mm). Every other capsule has these equal to tail_J and tail_radius_m.
  Eigen::Vector3d playing_tail_J = Eigen::Vector3d::Zero();
  double playing_tail_radius_m = 0.0;
  std::uint32_t chain = 0;  // bit j set when joint j moves the capsule
  ClearancePart part = ClearancePart::kPalm;
  int segment = 0;  // along its digit from the hand: 0 metacarpal (thumb) / proximal, 1, 2;
                    // 3, 4 the thenar; the palm's by finger 2..5 from 0
};

// The capsules of `model`'s hand: three per digit (the thumb's metacarpal, proximal and distal
// phalanges; the long fingers' three phalanges; index 3 d + s), two more around the thumb's
// metacarpal for the thenar eminence, four along the palm's metacarpals, the forearm's last
// part at the wrist, and last two beside each of the thumb's phalanges, whose skin is flat (26).
// The palm's and the forearm's hold their palmar half only: the back of a pronated hand faces up
// at the keys. The skin radii are ratios of hand length measured from the scene's rest mesh
// (scene/sdf_body.*): the one table of them is in hand_clearance.cpp.
std::vector<ClearanceCapsule> ClearanceCapsules(const ArmModel& model);

// Keys a hand may enter at a moment: per key (index pitch − 21), bit f set when finger f + 1
// plays it. A digit's capsules may enter only the keys that digit plays (another finger there
// would press the key too); the palm's and the wrist's any key the hand plays.
using PlayedKeys = std::array<std::uint8_t, kNumKeys>;

struct ClearanceOptions {
  // Every capsule stays this far above the top of any key the hand does not play (m): the skin
  // goes at most this much past its rest-pose radius under skinning and interpolation.
  double margin_m = 0.001;
  // Points checked along each capsule's axis at most this far apart, m.
  double spacing_m = 0.004;
  // The step: a capsule counts as clear within tolerance_m of its bound; one within active_m
  // of it joins the constraints. m.
  double tolerance_m = 0.0001;
  double active_m = 0.0005;
  // Between two poses (key_poses.h) an in-between frame is inserted where the interpolation
  // takes a capsule more than this deeper into a key than either pose has it, m: less is
  // within the margin.
  double interval_slack_m = 0.0005;
  // A free finger whose capsules stay deeper than this after the step is tried again from its
  // rest shape, from a straight, lifted one and from one raised at its knuckle, at key frames
  // and in long in-between frames (KeyPoseOptions::hand_clearance, reseed_in_between_min_s), m.
  double reseed_depth_m = 0.005;
  // At key frames, each finger with a target is moved too, by its own joints with its pad held
  // (KeyPoseOptions::hand_clearance): a pressing finger hooked back under its pad (its PIP and
  // DIP beyond the pad, the distal phalanx pointing at the player) has its knuckles' sides in
  // the keys beside its own.
  bool playing_fingers = true;
  // And then the whole arm, every pad target and bound held (the null space of the pads),
  // where that leaves the deepest capsule shallower: a hand collapsed onto the keys or a
  // finger abducted across its neighbour needs the palm to move. Only at key frames: the
  // in-between frames keep the striking paths.
  bool whole_arm = true;
  // The other hand (OtherHand, KeyPoseOptions::hand_clearance): every capsule keeps
  // hands_margin_m from every capsule of the other hand at the same moment, where this hand can
  // move out of its way with its pads held. BuildMotion solves the right hand, the left around
  // it and the right again around that left: the score's own hand crossings (Für Elise's bridge,
  // both hands on E5 and D#5 in turn) had the hands inside each other.
  bool hands_apart = true;
  double hands_margin_m = 0.002;
  // The step gives up when its deepest violation has not shrunk by a tenth in stall_iterations.
  // The thumb's side-by-side capsules (hand_clearance.cpp, kThumbAcross) can hold it level
  // for four before it falls again (ClearLiftsTheHandAndKeepsThePressingPad: cleared at 25).
  int max_iterations = 30;
  int stall_iterations = 5;
  double max_step_rad = 0.15;
};

// A capsule placed in K at a moment: its axis from head to tail and the skin's radii there (m).
struct PlacedCapsule {
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
  Eigen::Vector3d tail = Eigen::Vector3d::Zero();
  double head_radius_m = 0.0;
  double tail_radius_m = 0.0;
};

// `capsules` placed by the pose in `data`.
void PlaceCapsules(const std::vector<ClearanceCapsule>& capsules, const ArmData& data,
                   std::vector<PlacedCapsule>* placed);

// The other arm along its key poses, joint angles linear between them (as the key poses' solver
// checks its own interpolation): its hand's capsules (ClearanceCapsules) at any moment.
class OtherHand {
 public:
  // `time_s` strictly increasing, one pose of `q` each, not empty.
  OtherHand(const ArmModel& model, std::vector<double> time_s, std::vector<JointVector> q);

  // Its capsules at time t (s); before its first pose and after its last, those poses'.
  void At(double t, std::vector<PlacedCapsule>* placed) const;

 private:
  const ArmModel& model_;
  std::vector<ClearanceCapsule> capsules_;
  std::vector<double> time_s_;
  std::vector<JointVector> q_;
};

// How far capsule `index` overlaps the deepest of `others` at the pose of `data`, including
// the margin (m; ≤ 0 when apart): the radii at the closest points of the two axes, plus the
// margin, less their distance. p_J is this capsule's axis point there (its carrier frame) and
// n_K the unit direction from the other axis point to it (K), the way out.
struct CapsuleOverlap {
  double depth_m = -1.0;
  Eigen::Vector3d p_J = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_K = Eigen::Vector3d::UnitY();
};

// How deep capsule `index` of `capsules` is inside the keys not in `played` at the pose of
// `data`, including the margin (m; ≤ 0 when clear), and its deepest axis point in the carrier
// frame. A point at height y with skin radius r over a key whose top is at horizontal
// distance h < r needs y ≥ top + √(r² − h²) + margin.
struct CapsuleDepth {
  double depth_m = -1.0;
  Eigen::Vector3d p_J = Eigen::Vector3d::Zero();
  double radius_m = 0.0;  // the skin radius there
};

class HandClearance {
 public:
  HandClearance(const ArmModel& model, const Keyboard& keyboard,
                const ClearanceOptions& options = {});

  const std::vector<ClearanceCapsule>& capsules() const { return capsules_; }
  const ClearanceOptions& options() const { return options_; }

  // Capsule `index` placed at the pose of `data` as Depth measures it: with its playing tail
  // where its digit has a key in `played` (ClearanceCapsule::playing_tail_J).
  PlacedCapsule Place(const ArmData& data, int index, const PlayedKeys& played) const;
  CapsuleDepth Depth(const ArmData& data, int index, const PlayedKeys& played,
                     double margin_m) const;
  // The deepest of all capsules (m, ≤ 0 when clear) and which one (or −1).
  double Deepest(const ArmData& data, const PlayedKeys& played, double margin_m,
                 int* index = nullptr) const;
  CapsuleOverlap Overlap(const ArmData& data, int index, std::span<const PlacedCapsule> others,
                         double margin_m) const;
  // The largest overlap of all capsules with `others` (m, ≤ 0 when apart, −inf when none near).
  double DeepestOverlap(const ArmData& data, std::span<const PlacedCapsule> others,
                        double margin_m) const;
  // How far this hand at q is inside the hand of `other` (the other arm's HandClearance) at
  // q_other: DeepestOverlap, no margin, with the other's capsules placed by q_other (m, ≤ 0 when
  // apart, −inf when none near).
  double HandsDepth(const JointVector& q, const HandClearance& other,
                    const JointVector& q_other) const;

  // From q, the least change (the diagonal metric D, rad²-weighted like the IK's method) that
  // keeps every point target and active height bound of `targets` and lifts every capsule
  // out of the keys not in `played` (an active set of one-row depth constraints, each at its
  // capsule's deepest point: the point's height against the floor under it, whose slope in x
  // and z (a key's edge within the skin radius) enters the row, so that a capsule beside a key
  // moves away from it as well as up; Jacobian as in ComputePointJacobian). Joints with D = 0 stay,
  // and points and capsules that only such joints move are left out. Returns true and updates q
  // when every target is within target_tolerance_m and every capsule clear within
  // tolerance_m; leaves q unchanged otherwise, and sets `stuck` (when given) to the capsules
  // still inside then. It gives up when the deepest violation has not shrunk by a tenth in
  // stall_iterations. With `allowance` (m, per capsule), capsule i need only come up to
  // keys[i] of depth (its depth where it cannot be cleared: no deeper than it was). With
  // `other_hand`, every capsule also comes out of those capsules by hands_margin_m (one row
  // each, along the way out at its closest point), or to hand[i] of overlap.
  struct Allowance {
    std::array<double, 32> keys{};
    std::array<double, 32> hand{};
  };
  bool Clear(const KeyPoseTargets& targets, const PlayedKeys& played, const JointVector& D,
             double target_tolerance_m, JointVector* q, int* iterations = nullptr,
             const Allowance* allowance = nullptr, std::uint32_t* stuck = nullptr,
             std::span<const PlacedCapsule> other_hand = {}) const;

  // The highest point over (x, z) a sphere of radius r must keep its centre at (m), or −inf:
  // each key within r horizontally, its rest top plus √(r² − h²); keys whose played bits meet
  // `fingers` (bit f for finger f + 1) do not count.
  double Floor(double x, double z, double r, const PlayedKeys& played, unsigned fingers) const;
  // Its slope (∂/∂x, ∂/∂z, dimensionless, at most 1 in norm) for the capsules of `part`, 0 where
  // it is flat or −inf.
  Eigen::Vector2d FloorSlope(double x, double z, double r, const PlayedKeys& played,
                             ClearancePart part) const;
  // The skin's radius around knuckle k (KnuckleJoint) of finger 1..5, m: the larger of the two
  // capsules that meet there.
  double KnuckleRadius(int finger, int k) const;

 private:
  // The played bits a capsule of `part` may enter (its digit's; the palm's and wrist's any).
  static unsigned Fingers(ClearancePart part);
  // Whether any key in `played` is played by a digit `part` covers.
  static bool Playing(ClearancePart part, const PlayedKeys& played);
  // `c` placed at the pose of `data`, with its playing tail or its full one.
  static PlacedCapsule Place(const ArmData& data, const ClearanceCapsule& c, bool playing);

  const ArmModel& model_;
  const Keyboard& keyboard_;
  ClearanceOptions options_;
  double black_front_z_ = 0;  // no black key reaches further toward the player (K, m)
  std::vector<ClearanceCapsule> capsules_;
};

}  // namespace ph::solver
