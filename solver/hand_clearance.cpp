// The hand's clearance capsules from the model's geometry and the step that lifts them out of
// the keys a hand does not play.
#include "solver/hand_clearance.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include "core/check.h"

namespace ph::solver {
namespace {

// The skin around each capsule's axis, as ratios of hand length: the axis shifted by
// offset_z along the carrier's local Z (dorsal positive; the pads and the palm make the skin
// deeper on the palmar side), and the largest distance of the skin from it at head and tail.
// Measured from the scene's rest mesh (the signed-distance body of scene/sdf_body.cpp,
// polygonised and decimated) at hand_length_mm = 190, each rounded up by 0.3 mm; the test
// ClearanceCapsulesHoldTheRestSkin in tests/scene/frame_builder_test.cpp fails when a vertex of
// the rest skin falls outside them. Re-meshing the skin anywhere (the decimation is global)
// moves its vertices on the surface by up to about 0.5 mm: the wrist's smaller ulnar head and
// tighter forearm blend put one 0.37 mm outside the middle metacarpal's palm capsule
// (its head radius 0.0726 -> 0.0751) and one 0.003 mm outside the thenar's second (+0.0002).
struct CapsuleSkin {
  double offset_y = 0.0;  // radial positive (the right hand's)
  double offset_z = 0.0;
  double head = 0.0;
  double tail = 0.0;
};
// Per digit (thumb, index..little) its three segments from the hand out.
constexpr CapsuleSkin kDigitSkin[5][3] = {
    {{0.0176, -0.0190, 0.1042, 0.1020},
     {-0.0053, -0.0026, 0.0553, 0.0488},
     {0.0000, 0.0053, 0.0468, 0.0312}},  // thumb (its phalanges: the middle of three, kThumbAcross)
    {{0.0022, -0.0007, 0.0774, 0.0600},
     {-0.0001, -0.0010, 0.0568, 0.0526},
     {0.0000, 0.0052, 0.0547, 0.0367}},  // index
    {{-0.0102, -0.0006, 0.0821, 0.0692},
     {0.0003, -0.0010, 0.0574, 0.0536},
     {0.0000, 0.0052, 0.0558, 0.0388}},  // middle
    {{0.0010, 0.0005, 0.0763, 0.0711},
     {-0.0003, -0.0004, 0.0542, 0.0520},
     {0.0000, 0.0062, 0.0532, 0.0363}},  // ring
    {{-0.0045, 0.0021, 0.0616, 0.0583},
     {0.0000, -0.0019, 0.0484, 0.0474},
     {0.0000, 0.0055, 0.0484, 0.0319}},  // little
};
// The thumb's phalanges are flat: 25 mm wide at the IP but 15 mm thick (dorsal to palmar), and a
// pressing thumb lies on its side, its thickness across the key. One round capsule around each
// (radii 13.3 and 12.8 mm at their heads) is wider than half a white key (11.75 mm from the
// centre to the next key), so no pose held a thumb on a white key between two others clear of
// them: the chord's hand stayed splayed over the keys (480 of 499 frames with skin in unplayed
// keys). Each is three parallel capsules across its width (local Y), this far apart, with the
// radii fitted to the rest skin (ClearanceCapsulesHoldTheRestSkin) around them: a section 25.8 mm
// wide and 17.8 mm thick at the IP. Over five shoulder offsets (scene_contact_noise, with
// ClearanceOptions::stall_iterations 5) the frames with skin in unplayed keys went: the chords
// 480 -> 362, the scale 4.4 -> 1.0, the thumb-under study 2.8 -> 0.2, but Für Elise 56.8 -> 63.6
// and K. 545 43.8 -> 49.6 (single frames of a finger beside its key just before it lets go). The
// arm snaps: the chords 12.6 -> 11.2, Für Elise 29.4 -> 26.6, the thumb-under study 8.6 -> 4.8,
// K. 545 54.0 -> 55.0, the scale 1.8 -> 3.8.
constexpr double kThumbAcross = 0.0211;
// The thenar eminence around the thumb's metacarpal, beside its own capsule (the metacarpal's
// frame; the muscle reaches across toward the palm).
constexpr CapsuleSkin kThenarSkin[2] = {{-0.0610, -0.0632, 0.0016, 0.1627},
                                        {-0.0342, -0.1323, 0.0765, 0.0747}};
// The palm along each long finger's metacarpal (index..little), and the forearm at the wrist.
constexpr CapsuleSkin kPalmSkin[4] = {{0.0389, -0.0520, 0.0979, 0.0897},
                                      {-0.0124, -0.0660, 0.0751, 0.0910},
                                      {-0.0103, -0.0263, 0.0947, 0.0957},
                                      {-0.0183, -0.0215, 0.0995, 0.0979}};
// A playing long finger's distal capsule (index..little, ClearanceCapsule::playing_tail_J): its
// tail radius, 0.2-0.3 mm over the least that holds the rest skin on the shorter axis
// (ClearanceCapsulesHoldTheRestSkin prints it), and how far its tail comes in from the
// fingertip, as a fraction of that radius: the tip's sphere ends 0.2 radii past the fingertip,
// 1.4-1.7 mm. At 0.4 (with the thumb's) Für Elise went 58 -> 87 frames over five offsets,
// 71-137: chaotic.
constexpr double kPlayingTipRadius[4] = {0.0421, 0.0436, 0.0408, 0.0362};
constexpr double kPlayingTipInset = 0.8;
constexpr CapsuleSkin kForearmSkin = {-0.0044, -0.0634, 0.1905, 0.1878};
// Where the palm capsules start, as fractions of their MCP's offset from the wrist centre in
// the hand frame (x along the hand, y across it), and where the forearm capsule starts along
// the forearm.
constexpr double kPalmHeadAlong = 0.0;
constexpr double kPalmHeadAcross = 0.5;
constexpr double kForearmHead = 0.75;

std::uint32_t Chain(const ArmModel& model, int joint) {
  std::uint32_t chain = 0;
  for (int j = joint; j >= 0; j = model.joint(j).parent)
    chain |= std::uint32_t{1} << j;
  return chain;
}

// Whether any joint of `chain` has a non-zero metric (may move).
bool Moves(std::uint32_t chain, const JointVector& D) {
  for (std::uint32_t bits = chain; bits != 0; bits &= bits - 1)
    if (D[std::countr_zero(bits)] > 0) return true;
  return false;
}

// Horizontal distance from (x, z) to the box [x0, x1] × [z0, z1], squared, m².
double BoxDistance2(double x, double z, double x0, double x1, double z0, double z1) {
  const double dx = std::max({x0 - x, 0.0, x - x1});
  const double dz = std::max({z0 - z, 0.0, z - z1});
  return dx * dx + dz * dz;
}

// The least of |p − q(u)| − r(u) over u ∈ [0, 1], with q(u) = a + u (b − a) and r(u) = ra + u
// (rb − ra), and where (*u_out): convex in u, its stationary point in closed form, clamped.
double ConeDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    double ra, double rb, double* u_out) {
  const Eigen::Vector3d d = b - a;
  const double length2 = d.squaredNorm();
  double u = 0;
  if (length2 > 1e-18) {
    const double u0 = (p - a).dot(d) / length2;
    const double h = (p - (a + u0 * d)).norm();  // from the axis line
    const double dr = rb - ra;
    // f(u) = √(L² (u − u0)² + h²) − r(u): f' = 0 at u0 + h dr / (L √(L² − dr²)); where one end's
    // sphere holds the other's (|dr| ≥ L), at the larger end.
    u = dr * dr < length2 ? u0 + h * dr / std::sqrt(length2 * (length2 - dr * dr))
                          : (dr > 0 ? 1.0 : 0.0);
    u = std::clamp(u, 0.0, 1.0);
  }
  *u_out = u;
  return (p - (a + u * d)).norm() - (ra + u * (rb - ra));
}

}  // namespace

void PlaceCapsules(const std::vector<ClearanceCapsule>& capsules, const ArmData& data,
                   std::vector<PlacedCapsule>* placed) {
  placed->resize(capsules.size());
  for (size_t i = 0; i < capsules.size(); ++i) {
    const ClearanceCapsule& c = capsules[i];
    PlacedCapsule& p = (*placed)[i];
    p.head = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.head_J;
    p.tail = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.tail_J;
    p.head_radius_m = c.head_radius_m;
    p.tail_radius_m = c.tail_radius_m;
  }
}

OtherHand::OtherHand(const ArmModel& model, std::vector<double> time_s, std::vector<JointVector> q)
    : model_(model),
      capsules_(ClearanceCapsules(model)),
      time_s_(std::move(time_s)),
      q_(std::move(q)) {
  PH_CHECK(!time_s_.empty() && time_s_.size() == q_.size());
  PH_CHECK(std::is_sorted(time_s_.begin(), time_s_.end()));
}

void OtherHand::At(double t, std::vector<PlacedCapsule>* placed) const {
  const auto it = std::upper_bound(time_s_.begin(), time_s_.end(), t);
  JointVector q;
  if (it == time_s_.begin()) {
    q = q_.front();
  } else if (it == time_s_.end()) {
    q = q_.back();
  } else {
    const size_t i = static_cast<size_t>(it - time_s_.begin());
    const double s = (t - time_s_[i - 1]) / (time_s_[i] - time_s_[i - 1]);
    q = (1 - s) * q_[i - 1] + s * q_[i];
  }
  ArmData data;
  ForwardKinematics(model_, q, &data);
  PlaceCapsules(capsules_, data, placed);
}

std::vector<ClearanceCapsule> ClearanceCapsules(const ArmModel& model) {
  const ArmModelOptions& o = model.options();
  const double hl = o.hand_length_mm * 1e-3;
  // The left arm's local frames mirror the right's through local Y; X and Z keep their sense.
  std::vector<ClearanceCapsule> capsules;
  auto add = [&](int joint, const Eigen::Vector3d& head, const Eigen::Vector3d& tail,
                 const CapsuleSkin& skin, ClearancePart part, int segment) {
    ClearanceCapsule c;
    c.joint = joint;
    const double mirror = model.side() == Side::kLeft ? -1.0 : 1.0;
    const Eigen::Vector3d offset(0, mirror * skin.offset_y * hl, skin.offset_z * hl);
    c.head_J = head + offset;
    c.tail_J = tail + offset;
    c.head_radius_m = skin.head * hl;
    c.tail_radius_m = skin.tail * hl;
    c.playing_tail_J = c.tail_J;
    c.playing_tail_radius_m = c.tail_radius_m;
    c.chain = Chain(model, joint);
    c.part = part;
    c.segment = segment;
    capsules.push_back(c);
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int finger = 1; finger <= 5; ++finger) {
    const int a = FingerFirstJoint(finger);
    const ClearancePart part = static_cast<ClearancePart>(finger - 1);
    const double distal =
        finger == 1 ? o.thumb.distal_ratio * hl : o.fingers[finger - 2].distal_ratio * hl;
    // The thumb's segments hang on its CMC abduction, MCP and IP frames; a long finger's on its
    // MCP flexion, PIP and DIP frames.
    for (int s = 0; s < 3; ++s) {
      const int joint = a + 1 + s;
      const Eigen::Vector3d tail =
          s < 2 ? model.joint(joint + 1).p_PJ : Eigen::Vector3d(distal, 0, 0);
      add(joint, zero, tail, kDigitSkin[finger - 1][s], part, s);
    }
    if (finger > 1) {
      ClearanceCapsule& tip = capsules.back();
      tip.playing_tail_radius_m = kPlayingTipRadius[finger - 2] * hl;
      tip.playing_tail_J = tip.tail_J - kPlayingTipInset * tip.playing_tail_radius_m *
                                            (tip.tail_J - tip.head_J).normalized();
    }
  }
  const Eigen::Vector3d thumb_mcp = model.joint(FingerFirstJoint(1) + 2).p_PJ;
  for (int k = 0; k < 2; ++k)
    add(FingerFirstJoint(1) + 1, zero, thumb_mcp, kThenarSkin[k], ClearancePart::kThumb, 3 + k);
  for (int finger = 2; finger <= 5; ++finger) {
    const Eigen::Vector3d mcp = model.joint(FingerFirstJoint(finger)).p_PJ;
    const Eigen::Vector3d head(kPalmHeadAlong * mcp.x(), kPalmHeadAcross * mcp.y(),
                               kPalmHeadAlong * mcp.z());
    add(kWristDeviation, head, mcp, kPalmSkin[finger - 2], ClearancePart::kPalm, finger - 2);
  }
  const Eigen::Vector3d wrist = model.joint(kWristFlexion).p_PJ;
  add(kForearmPronation, kForearmHead * wrist, wrist, kForearmSkin, ClearancePart::kForearm, 0);
  // The thumb phalanges' outer two capsules (kThumbAcross), last, so that a digit's first three
  // stay at 3 (finger − 1) + segment.
  for (int s = 1; s < 3; ++s)
    for (const double side : {-1.0, 1.0}) {
      ClearanceCapsule c = capsules[s];
      const Eigen::Vector3d across(0, side * kThumbAcross * hl, 0);
      c.head_J += across;
      c.tail_J += across;
      c.playing_tail_J += across;
      capsules.push_back(c);
    }
  return capsules;
}

HandClearance::HandClearance(const ArmModel& model, const Keyboard& keyboard,
                             const ClearanceOptions& options)
    : model_(model), keyboard_(keyboard), options_(options), capsules_(ClearanceCapsules(model)) {
  black_front_z_ = -INFINITY;
  for (const Key& key : keyboard.keys())
    if (key.black) black_front_z_ = std::max(black_front_z_, key.front_z);
  PH_CHECK(capsules_.size() <= 32);
}

double HandClearance::Floor(double x, double z, double r, const PlayedKeys& played,
                            unsigned fingers) const {
  const auto& keys = keyboard_.keys();
  // Keys are in pitch order, so their centres increase with x; a key's top reaches at most
  // half a white pitch from its centre.
  const double reach = r + 0.5 * keyboard_.options().white_pitch_m;
  auto it = std::lower_bound(keys.begin(), keys.end(), x - reach,
                             [](const Key& k, double v) { return k.centre_x < v; });
  double floor = -INFINITY;
  const double r2 = r * r;
  for (; it != keys.end() && it->centre_x <= x + reach; ++it) {
    if ((played[it->pitch - kLowestPitch] & fingers) || it->top_y + r <= floor) continue;
    const double h2 =
        std::min(BoxDistance2(x, z, it->front_x_min, it->front_x_max, it->notch_z, it->front_z),
                 BoxDistance2(x, z, it->back_x_min, it->back_x_max, it->back_z, it->notch_z));
    if (h2 >= r2) continue;
    floor = std::max(floor, it->top_y + std::sqrt(r2 - h2));
  }
  return floor;
}

double HandClearance::KnuckleRadius(int finger, int k) const {
  // The digit's capsules are 3 (finger − 1) + segment; knuckle k > 0 joins segments k − 1 and k,
  // knuckle 0 is the head of segment 0.
  const ClearanceCapsule& after = capsules_[3 * (finger - 1) + k];
  if (k == 0) return after.head_radius_m;
  const ClearanceCapsule& before = capsules_[3 * (finger - 1) + k - 1];
  return std::max(before.tail_radius_m, after.head_radius_m);
}

unsigned HandClearance::Fingers(ClearancePart part) {
  const int index = static_cast<int>(part);
  return index < kNumFingers ? 1u << index : (1u << kNumFingers) - 1;
}

bool HandClearance::Playing(ClearancePart part, const PlayedKeys& played) {
  const unsigned fingers = Fingers(part);
  return std::any_of(played.begin(), played.end(),
                     [&](std::uint8_t bits) { return (bits & fingers) != 0; });
}

Eigen::Vector2d HandClearance::FloorSlope(double x, double z, double r, const PlayedKeys& played,
                                          ClearancePart part) const {
  constexpr double h = 0.0005;
  const unsigned fingers = Fingers(part);
  Eigen::Vector2d slope;
  for (int axis = 0; axis < 2; ++axis) {
    const double dx = axis == 0 ? h : 0, dz = axis == 0 ? 0 : h;
    const double f0 = Floor(x, z, r, played, fingers);
    const double fp = Floor(x + dx, z + dz, r, played, fingers);
    const double fm = Floor(x - dx, z - dz, r, played, fingers);
    if (std::isfinite(fp) && std::isfinite(fm)) {
      slope[axis] = (fp - fm) / (2 * h);
    } else if (std::isfinite(fp) && std::isfinite(f0)) {
      slope[axis] = (fp - f0) / h;
    } else if (std::isfinite(fm) && std::isfinite(f0)) {
      slope[axis] = (f0 - fm) / h;
    } else {
      slope[axis] = 0;
    }
  }
  // At a key's edge the floor of a sphere rises like √(r² − h²), steeper without bound: a row
  // dominated by it would swing the finger sideways onto the next key. At most 45°.
  const double norm = slope.norm();
  return norm > 1.0 ? Eigen::Vector2d(slope / norm) : slope;
}

PlacedCapsule HandClearance::Place(const ArmData& data, int index, const PlayedKeys& played) const {
  const ClearanceCapsule& c = capsules_[index];
  return Place(data, c, Playing(c.part, played));
}

PlacedCapsule HandClearance::Place(const ArmData& data, const ClearanceCapsule& c, bool playing) {
  const Eigen::Matrix3d& R = data.R_KJ[c.joint];
  PlacedCapsule p;
  p.head = data.p_KJ[c.joint] + R * c.head_J;
  p.tail = data.p_KJ[c.joint] + R * (playing ? c.playing_tail_J : c.tail_J);
  p.head_radius_m = c.head_radius_m;
  p.tail_radius_m = playing ? c.playing_tail_radius_m : c.tail_radius_m;
  return p;
}

CapsuleDepth HandClearance::Depth(const ArmData& data, int index, const PlayedKeys& played,
                                  double margin_m) const {
  const ClearanceCapsule& c = capsules_[index];
  const bool playing = Playing(c.part, played);
  const PlacedCapsule placed = Place(data, c, playing);
  const Eigen::Vector3d& head = placed.head;
  const Eigen::Vector3d& tail = placed.tail;
  const Eigen::Vector3d& tail_J = playing ? c.playing_tail_J : c.tail_J;
  CapsuleDepth out;
  out.depth_m = -INFINITY;
  // Nothing of it reaches down to the black tops (the highest keys): clear.
  const double r_max = std::max(placed.head_radius_m, placed.tail_radius_m);
  if (std::min(head.y(), tail.y()) - r_max > keyboard_.options().black_height_m + margin_m)
    return out;
  const int n = 1 + static_cast<int>(std::ceil((tail - head).norm() / options_.spacing_m));
  const double black_top = keyboard_.options().black_height_m;
  const unsigned fingers = Fingers(c.part);
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const Eigen::Vector3d p = head + s * (tail - head);
    const double r = placed.head_radius_m + s * (placed.tail_radius_m - placed.head_radius_m);
    // A point higher than the highest key top within its reach (white tops at 0, black ones
    // only behind black_front_z_) plus the margin and the active band cannot matter.
    const double highest = p.z() - r > black_front_z_ ? 0.0 : black_top;
    if (p.y() - r > highest + margin_m + options_.active_m) continue;
    const double depth = Floor(p.x(), p.z(), r, played, fingers) + margin_m - p.y();
    if (depth > out.depth_m) {
      out.depth_m = depth;
      out.p_J = c.head_J + s * (tail_J - c.head_J);
      out.radius_m = r;
    }
  }
  return out;
}

double HandClearance::Deepest(const ArmData& data, const PlayedKeys& played, double margin_m,
                              int* index) const {
  double deepest = -INFINITY;
  if (index) *index = -1;
  for (int i = 0; i < static_cast<int>(capsules_.size()); ++i) {
    const double d = Depth(data, i, played, margin_m).depth_m;
    if (d > deepest) {
      deepest = d;
      if (index) *index = i;
    }
  }
  return deepest;
}

CapsuleOverlap HandClearance::Overlap(const ArmData& data, int index,
                                      std::span<const PlacedCapsule> others,
                                      double margin_m) const {
  const ClearanceCapsule& c = capsules_[index];
  const Eigen::Matrix3d& R = data.R_KJ[c.joint];
  const Eigen::Vector3d head = data.p_KJ[c.joint] + R * c.head_J;
  const Eigen::Vector3d tail = data.p_KJ[c.joint] + R * c.tail_J;
  const Eigen::Vector3d centre = 0.5 * (head + tail);
  const double reach = 0.5 * (tail - head).norm() + std::max(c.head_radius_m, c.tail_radius_m) +
                       margin_m + options_.active_m;
  CapsuleOverlap out;
  out.depth_m = -INFINITY;
  for (const PlacedCapsule& o : others) {
    // Bounding spheres first: most pairs are far apart.
    const double other_reach =
        0.5 * (o.tail - o.head).norm() + std::max(o.head_radius_m, o.tail_radius_m);
    if ((0.5 * (o.head + o.tail) - centre).squaredNorm() >
        (reach + other_reach) * (reach + other_reach))
      continue;
    // The least of |p(s) − q(u)| − r(s) − r'(u) is a convex problem in (s, u) (a norm of an affine
    // map less affine radii): golden section in s over the closed form in u.
    double u = 0;
    const auto gap = [&](double s_at, double* u_at) {
      const Eigen::Vector3d p = head + s_at * (tail - head);
      return ConeDistance(p, o.head, o.tail, o.head_radius_m, o.tail_radius_m, u_at) -
             (c.head_radius_m + s_at * (c.tail_radius_m - c.head_radius_m));
    };
    constexpr double kGolden = 0.6180339887498949;
    double lo = 0, hi = 1;
    double s1 = hi - kGolden * (hi - lo), s2 = lo + kGolden * (hi - lo);
    double g1 = gap(s1, &u), g2 = gap(s2, &u);
    for (int it = 0; it < 24; ++it) {
      if (g1 < g2) {
        hi = s2;
        s2 = s1;
        g2 = g1;
        s1 = hi - kGolden * (hi - lo);
        g1 = gap(s1, &u);
      } else {
        lo = s1;
        s1 = s2;
        g1 = g2;
        s2 = lo + kGolden * (hi - lo);
        g2 = gap(s2, &u);
      }
    }
    // The ends too: the minimum may sit on one (the bracket only approaches it).
    double s = 0.5 * (lo + hi);
    double least = gap(s, &u);
    for (double end : {0.0, 1.0}) {
      double u_end = 0;
      const double g = gap(end, &u_end);
      if (g < least) {
        least = g;
        s = end;
        u = u_end;
      }
    }
    const Eigen::Vector3d p = head + s * (tail - head);
    const Eigen::Vector3d away = p - (o.head + u * (o.tail - o.head));
    const double distance = away.norm();
    const double depth = margin_m - least;
    if (depth <= out.depth_m) continue;
    out.depth_m = depth;
    out.p_J = c.head_J + s * (c.tail_J - c.head_J);
    // Axes that cross: up, out of the other hand's way over it.
    out.n_K = distance > 1e-9 ? Eigen::Vector3d(away / distance) : Eigen::Vector3d::UnitY();
  }
  return out;
}

double HandClearance::DeepestOverlap(const ArmData& data, std::span<const PlacedCapsule> others,
                                     double margin_m) const {
  double deepest = -INFINITY;
  for (int i = 0; i < static_cast<int>(capsules_.size()) && !others.empty(); ++i)
    deepest = std::max(deepest, Overlap(data, i, others, margin_m).depth_m);
  return deepest;
}

double HandClearance::HandsDepth(const JointVector& q, const HandClearance& other,
                                 const JointVector& q_other) const {
  ArmData data, other_data;
  ForwardKinematics(model_, q, &data);
  ForwardKinematics(other.model_, q_other, &other_data);
  std::vector<PlacedCapsule> placed;
  PlaceCapsules(other.capsules_, other_data, &placed);
  return DeepestOverlap(data, placed, 0.0);
}

bool HandClearance::Clear(const KeyPoseTargets& targets, const PlayedKeys& played,
                          const JointVector& D, double target_tolerance_m, JointVector* q_io,
                          int* iterations, const Allowance* allowance, std::uint32_t* stuck,
                          std::span<const PlacedCapsule> other_hand) const {
  // Fixed capacity, no allocation: the point targets and wrist (18 rows) and two rows a capsule
  // (the keys, the other hand).
  constexpr int kRows = 3 * kNumPoints + 64;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, kNumJoints, 0, kRows, kNumJoints>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kRows, 1>;
  using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kRows, kRows>;
  JointVector q = *q_io;
  ArmData data;
  Matrix J(kRows, kNumJoints);
  Vector e(kRows);
  Gram G;
  PointJacobian J_point;
  double best = INFINITY;
  int since_better = 0;
  std::uint32_t inside = 0;
  for (int it = 0; it < options_.max_iterations; ++it) {
    ForwardKinematics(model_, q, &data);
    int rows = 0;
    bool done = true;
    double violation = 0;  // the largest target error or capsule depth, m
    inside = 0;
    // The point targets (three rows each) and the active pad height bounds (one); a point no
    // joint of the metric moves keeps where it is and needs no row.
    for (int f = 0; f < kNumFingers; ++f) {
      if (!Moves(model_.point(f).chain, D)) continue;
      if (targets.p_KF[f]) {
        const Eigen::Vector3d d = *targets.p_KF[f] - data.p_KP[f];
        done &= d.norm() <= target_tolerance_m;
        violation = std::max(violation, d.norm());
        ComputePointJacobian(model_, data, f, J_point);
        J.middleRows<3>(rows) = J_point;
        e.segment<3>(rows) = d;
        rows += 3;
      } else if (targets.y_KF_min[f] &&
                 data.p_KP[f].y() < *targets.y_KF_min[f] + options_.active_m) {
        const double d = *targets.y_KF_min[f] - data.p_KP[f].y();
        done &= d <= target_tolerance_m;
        violation = std::max(violation, d);
        ComputePointJacobian(model_, data, f, J_point);
        J.row(rows) = J_point.row(1);
        e[rows++] = d;
      }
    }
    if (targets.p_KW && Moves(model_.point(kWristPoint).chain, D)) {
      const Eigen::Vector3d d = *targets.p_KW - data.p_KP[kWristPoint];
      done &= d.norm() <= target_tolerance_m;
      ComputePointJacobian(model_, data, kWristPoint, J_point);
      J.middleRows<3>(rows) = J_point;
      e.segment<3>(rows) = d;
      rows += 3;
    }
    // A capsule's row at its point p (K), `depth_m` past its bound: each joint's share of the
    // point's velocity v along the way out, along(v).
    const auto add_row = [&](int i, double depth_m, const Eigen::Vector3d& p, const auto& along) {
      done &= depth_m <= options_.tolerance_m;
      violation = std::max(violation, depth_m);
      if (depth_m > options_.tolerance_m) inside |= std::uint32_t{1} << i;
      J.row(rows).setZero();
      for (std::uint32_t bits = capsules_[i].chain; bits != 0; bits &= bits - 1) {
        const int j = std::countr_zero(bits);
        J(rows, j) = along(Eigen::Vector3d(data.axis_K[j].cross(p - data.p_KJ[j])));
      }
      // Inside or on its bound: move it out or hold it there (a row must not pull it in).
      e[rows++] = std::max(depth_m, 0.0);
    };
    // The capsules near or inside a key: a height row at the deepest point of each.
    for (int i = 0; i < static_cast<int>(capsules_.size()); ++i) {
      if (!Moves(capsules_[i].chain, D)) continue;
      CapsuleDepth depth = Depth(data, i, played, options_.margin_m);
      if (allowance) depth.depth_m -= allowance->keys[i];
      if (depth.depth_m < -options_.active_m) continue;
      const ClearanceCapsule& c = capsules_[i];
      const Eigen::Vector3d p = data.p_KJ[c.joint] + data.R_KJ[c.joint] * depth.p_J;
      // The floor's slope under the point (central differences; one-sided at the edge of the
      // floor, where the other side is −inf): lifting a finger by extending it also moves it
      // back over the black keys, and only the slope says so.
      const Eigen::Vector2d slope = FloorSlope(p.x(), p.z(), depth.radius_m, played, c.part);
      add_row(i, depth.depth_m, p, [&](const Eigen::Vector3d& v) {
        return v.y() - slope.x() * v.x() - slope.y() * v.z();
      });
    }
    // The capsules near or inside the other hand: a row along the way out at the closest point.
    for (int i = 0; i < static_cast<int>(capsules_.size()) && !other_hand.empty(); ++i) {
      if (!Moves(capsules_[i].chain, D)) continue;
      CapsuleOverlap overlap = Overlap(data, i, other_hand, options_.hands_margin_m);
      if (allowance) overlap.depth_m -= allowance->hand[i];
      if (overlap.depth_m < -options_.active_m) continue;
      const ClearanceCapsule& c = capsules_[i];
      const Eigen::Vector3d p = data.p_KJ[c.joint] + data.R_KJ[c.joint] * overlap.p_J;
      add_row(i, overlap.depth_m, p, [&](const Eigen::Vector3d& v) { return overlap.n_K.dot(v); });
    }
    if (iterations) ++*iterations;
    if (done) {
      *q_io = q;
      if (stuck) *stuck = 0;
      return true;
    }
    // Targets and capsules that cannot all be had together stall the step.
    if (violation < 0.9 * best) {
      best = violation;
      since_better = 0;
    } else if (++since_better >= options_.stall_iterations) {
      break;
    }
    // dq = D Jᵀ (J D Jᵀ + λ² I)⁻¹ e over the joints not on a limit the step pushes past.
    JointVector free = JointVector::Ones();
    JointVector dq = JointVector::Zero();
    for (int round = 0; round <= kNumJoints; ++round) {
      const JointVector Df = D.cwiseProduct(free);
      const auto Jr = J.topRows(rows);
      G.noalias() = Jr * Df.asDiagonal() * Jr.transpose();
      const double mean = std::max(G.trace() / std::max(rows, 1), 1e-30);
      G.diagonal().array() += 1e-6 * mean;
      const Vector y = Eigen::LLT<Gram>(G).solve(e.head(rows));
      dq = Df.cwiseProduct(Jr.transpose() * y);
      // The trust region before the limits: an ill-conditioned full step would push every
      // joint past a limit in turn and leave none free.
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options_.max_step_rad) dq *= options_.max_step_rad / largest;
      bool clamped = false;
      for (int j = 0; j < kNumJoints; ++j) {
        if (free[j] == 0.0) continue;
        const double next = q[j] + dq[j];
        if (next > model_.upper()[j] + 1e-12 || next < model_.lower()[j] - 1e-12) {
          free[j] = 0.0;
          clamped = true;
        }
      }
      if (!clamped) break;
    }
    if (!dq.allFinite()) return false;
    q = (q + dq).cwiseMax(model_.lower()).cwiseMin(model_.upper());
  }
  if (stuck) *stuck = inside;
  return false;
}

}  // namespace ph::solver
