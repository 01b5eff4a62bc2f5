// Tests of the per-frame scene over the bundled excerpts: the mesh's fingertip pads follow the
// solver's, no hand vertex enters a key that is not being played, no key sinks by itself.
#include "scene/frame_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "scene/skeleton.h"
#include "solver/hand_clearance.h"
#include "solver/motion_builder.h"
#include "tests/scene/library_contact.h"

namespace ph::scene {
namespace {

constexpr double kFps = 30;

using test_library::BeingPlayed;
using test_library::DigitOfBone;
using test_library::FingerFree;
using test_library::InPlayedWindow;
using test_library::LoadPiece;
using test_library::Piece;

Eigen::Vector3d ToEigen(const raytrace::Vec3& v) {
  return {v.x, v.y, v.z};
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection §5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// The triangles of the skin whose three vertices belong to finger f's distal bone.
std::vector<uint32_t> DistalTriangles(const BodyMesh& skin, int finger) {
  const int bone = solver::FingerFirstJoint(finger) + 3;
  std::vector<uint32_t> tris;
  for (size_t t = 0; t < skin.indices.size() / 3; ++t) {
    bool all = true;
    for (int k = 0; k < 3; ++k)
      all &= skin.bone_hint[skin.indices[3 * t + k]] == bone;
    if (all) tris.push_back(static_cast<uint32_t>(t));
  }
  return tris;
}

// The solver keeps its clearance capsules (solver/hand_clearance.h) out of the keys a hand does
// not play; that keeps the rendered skin out only if every skin vertex of the hand lies inside
// a capsule of the bone that carries it. At the rest pose (where the mesh is modelled), per
// vertex: its distance from the capsule's axis less the capsule's radius there. It also prints
// the tightest table (axis offsets and radii, ratios of hand length) for hand_clearance.cpp.
TEST(ClearanceCapsules, HoldTheRestSkin) {
  const solver::ArmModel model({}, solver::Side::kRight);
  const ArmMeshes meshes = BuildArmMeshes(model);
  const solver::JointVector q = RestPose(model);
  solver::ArmData data;
  solver::ForwardKinematics(model, q, &data);
  const auto segments = ComputeBoneSegments(model, q);
  const std::vector<solver::ClearanceCapsule> capsules = solver::ClearanceCapsules(model);
  // Per capsule, its vertices in the carrier's frame and where they project on the axis.
  std::vector<std::vector<std::pair<double, Eigen::Vector3d>>> assigned(capsules.size());
  double worst = -1, worst_playing = -1;
  int checked = 0, checked_playing = 0;
  for (size_t v = 0; v < meshes.skin.positions.size(); ++v) {
    const int carrier = segments[meshes.skin.bone_hint[v]].carrier;
    const Eigen::Vector3d p = ToEigen(meshes.skin.positions[v]);
    double best = 1e30;
    int best_i = -1;
    double best_s = 0;
    for (size_t i = 0; i < capsules.size(); ++i) {
      const solver::ClearanceCapsule& c = capsules[i];
      if (c.joint != carrier) continue;
      const Eigen::Vector3d a = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.head_J;
      const Eigen::Vector3d b = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.tail_J;
      // The forearm capsule covers only the wrist end of the forearm.
      if (c.part == solver::ClearancePart::kForearm && (p - a).dot(b - a) < 0) continue;
      const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const double r = c.head_radius_m + s * (c.tail_radius_m - c.head_radius_m);
      const double excess = (p - (a + s * (b - a))).norm() - r;
      if (excess < best) {
        best = excess;
        best_i = static_cast<int>(i);
        best_s = s;
      }
    }
    if (best_i < 0) continue;  // the forearm and upper arm away from the wrist
    // The palm's and the forearm's capsules hold their palmar half (hand_clearance.h).
    const solver::ClearancePart part = capsules[best_i].part;
    if ((part == solver::ClearancePart::kPalm || part == solver::ClearancePart::kForearm) &&
        (data.R_KJ[carrier].transpose() * (p - data.p_KJ[carrier])).z() > 0)
      continue;
    ++checked;
    worst = std::max(worst, best);
    const solver::ClearanceCapsule& c = capsules[best_i];
    // A long finger's distal capsule where the finger plays ends short of the tip
    // (ClearanceCapsule::playing_tail_J): it too must hold its vertices.
    if (c.playing_tail_J != c.tail_J) {
      const Eigen::Vector3d a = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.head_J;
      const Eigen::Vector3d b = data.p_KJ[c.joint] + data.R_KJ[c.joint] * c.playing_tail_J;
      const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const double r = c.head_radius_m + s * (c.playing_tail_radius_m - c.head_radius_m);
      worst_playing = std::max(worst_playing, (p - (a + s * (b - a))).norm() - r);
      ++checked_playing;
    }
    assigned[best_i].emplace_back(best_s,
                                  data.R_KJ[c.joint].transpose() * (p - data.p_KJ[c.joint]));
  }
  const double hl = model.options().hand_length_mm * 1e-3;
  for (size_t i = 0; i < capsules.size(); ++i) {
    const solver::ClearanceCapsule& c = capsules[i];
    // The tightest fit: the axis moved to the middle of the vertices' cross-section, then the
    // radii r0 (head) and r1 (tail) of least sum holding every vertex, plus 0.3 mm.
    Eigen::Vector2d lo(1, 1), hi(-1, -1);
    for (const auto& [s, local] : assigned[i]) {
      const Eigen::Vector3d d = local - (c.head_J + s * (c.tail_J - c.head_J));
      lo = lo.cwiseMin(d.tail<2>());
      hi = hi.cwiseMax(d.tail<2>());
    }
    const Eigen::Vector2d mid = 0.5 * (lo + hi);
    const Eigen::Vector3d shift(0, mid.x(), mid.y());
    const Eigen::Vector3d head = c.head_J + shift, tail = c.tail_J + shift;
    std::vector<std::pair<double, double>> sd;
    double d_max = 0;
    for (const auto& [s0, local] : assigned[i]) {
      const double s =
          std::clamp((local - head).dot(tail - head) / (tail - head).squaredNorm(), 0.0, 1.0);
      sd.emplace_back(s, (local - (head + s * (tail - head))).norm());
      d_max = std::max(d_max, sd.back().second);
    }
    double best_r0 = d_max, best_r1 = d_max;
    for (double r0 = 0; r0 <= d_max + 2e-4; r0 += 1e-4) {
      double r1 = 0;
      bool ok = true;
      for (const auto& [s, d] : sd) {
        if (s < 1e-3) {
          ok &= r0 >= d;
        } else {
          r1 = std::max(r1, (d - r0 * (1 - s)) / s);
        }
      }
      if (ok && r0 + r1 < best_r0 + best_r1) {
        best_r0 = r0;
        best_r1 = r1;
      }
    }
    const double pad = 0.0003;
    std::printf(
        "capsule %zu (part %d seg %d, joint %d): %zu vertices; axis moved by (y %.4f, z %.4f), "
        "radii %.4f %.4f (HL)\n",
        i, static_cast<int>(c.part), c.segment, c.joint, assigned[i].size(), mid.x() / hl,
        mid.y() / hl, (best_r0 + pad) / hl, (best_r1 + pad) / hl);
    if (c.playing_tail_J == c.tail_J) continue;
    // The playing tip's least tail radius on its shorter axis, the head radius as it is.
    double r1 = 0;
    const Eigen::Vector3d axis = c.playing_tail_J - c.head_J;
    for (const auto& [s0, local] : assigned[i]) {
      const double s = std::clamp((local - c.head_J).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
      const double d = (local - (c.head_J + s * axis)).norm();
      if (s > 1e-3) r1 = std::max(r1, (d - c.head_radius_m * (1 - s)) / s);
    }
    std::printf("  playing tip: tail radius %.4f (HL) holds it; %.4f used\n", r1 / hl,
                c.playing_tail_radius_m / hl);
  }
  std::printf("%d hand vertices checked, worst %.3f mm outside\n", checked, 1e3 * worst);
  std::printf("%d fingertip vertices checked against the playing tips, worst %.3f mm outside\n",
              checked_playing, 1e3 * worst_playing);
  EXPECT_GT(checked, static_cast<int>(meshes.skin.positions.size() / 2));
  EXPECT_LE(worst, 0.0);
  EXPECT_GT(checked_playing, 100);
  EXPECT_LE(worst_playing, 0.0);
}

// The same over a piece, posed (the solver relies on it: every frame with skin in a key it does
// not play is a frame where it left a capsule there): each vertex of a digit's bones and the
// thenar, skinned by the frame builder (no key contact), against every capsule placed by the
// frame's pose, and the digits' against their playing tips too. The thenar's skin, blended
// between the palm and the thumb's CMC, goes up to 1.6 mm outside (measured over the bundled
// excerpts: 1.1 mm in the chords, 1.4 mm in Für Elise), 0.6 mm past the solver's margin
// (ClearanceOptions::margin_m). The digits' stay inside but for the thumb's proximal phalanx,
// whose three flat capsules (solver/hand_clearance.cpp, kThumbAcross) hold its rest skin within
// 0.3 mm: flexed at 9.83 s, its skin goes 0.51 mm outside them, within the margin.
TEST(ClearanceCapsules, HoldThePosedSkin) {
  const auto piece = LoadPiece("thumb_under");
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  FrameBuilderOptions options;
  options.key_contact_m = 0;
  FrameBuilder builder(piece->built->motion, piece->left(), piece->right(), keyboard, options);
  const solver::Motion& motion = piece->built->motion;
  solver::PlayedKeys everything;
  everything.fill(0x1f);
  double digits = -1, tips = -1, thenar = -1;
  long checked = 0;
  for (double t = motion.start_s(); t <= motion.end_s(); t += 1 / kFps) {
    builder.Build(t);
    for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
      const solver::ArmModel& model = side == solver::Side::kLeft ? piece->left() : piece->right();
      const solver::HandClearance clearance(model, keyboard);
      const std::vector<solver::ClearanceCapsule>& capsules = clearance.capsules();
      const ArmFrame& arm = builder.arm(side);
      solver::ArmData data;
      solver::ForwardKinematics(model, arm.q, &data);
      std::vector<solver::PlacedCapsule> placed, playing(capsules.size());
      solver::PlaceCapsules(capsules, data, &placed);
      for (size_t i = 0; i < capsules.size(); ++i)
        playing[i] = clearance.Place(data, static_cast<int>(i), everything);
      const auto outside = [](const solver::PlacedCapsule& c, const Eigen::Vector3d& p) {
        const Eigen::Vector3d ab = c.tail - c.head;
        const double s = std::clamp((p - c.head).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        return (p - (c.head + s * ab)).norm() -
               (c.head_radius_m + s * (c.tail_radius_m - c.head_radius_m));
      };
      const auto segments = ComputeBoneSegments(model, arm.q);
      const std::vector<uint8_t>& bones = builder.meshes(side).skin.bone_hint;
      for (size_t v = 0; v < arm.skin_positions.size(); ++v) {
        const int carrier = segments[bones[v]].carrier;
        // The capsule of its bone it lies deepest in (the thumb's metacarpal frame carries the
        // thenar's two as well), for the report; then how far it is outside all of them.
        const Eigen::Vector3d p = ToEigen(arm.skin_positions[v]);
        int own = -1;
        for (size_t i = 0; i < capsules.size(); ++i)
          if (capsules[i].joint == carrier && capsules[i].part <= solver::ClearancePart::kLittle &&
              (own < 0 || outside(placed[i], p) < outside(placed[own], p)))
            own = static_cast<int>(i);
        if (own < 0) continue;
        double least = 1e30;
        for (const solver::PlacedCapsule& c : placed)
          least = std::min(least, outside(c, p));
        ++checked;
        double& group = capsules[own].segment >= 3 ? thenar : digits;
        group = std::max(group, least);
        if (capsules[own].segment == 2) tips = std::max(tips, outside(playing[own], p));
      }
    }
  }
  std::printf(
      "%ld vertex-frames: outside their capsules by at most %.2f mm (digits), %.2f mm "
      "(the playing tips), %.2f mm (the thenar)\n",
      checked, 1e3 * digits, 1e3 * tips, 1e3 * thenar);
  EXPECT_GT(checked, 1000000);
  EXPECT_LE(digits, 0.0006);
  EXPECT_LE(tips, 0.0);
  EXPECT_LE(thenar, 0.0017);
}

// Per piece, what the skin inside unplayed keys is held to (measured; see the report of the
// session that added the clearance capsules): frames with any vertex deeper than 0.5 mm and the
// deepest, for the whole skin and for the fingers that play nothing at the time.
struct ContactBound {
  int frames;
  double deepest_mm;
  int free_frames;
  double free_deepest_mm;
  int hands_frames;  // frames with the hands' capsules more than 2 mm inside each other
};

// The note finger `finger` of `hand` plays around t (the window of BeingPlayed), nearest in
// time, or −1.
int PitchOfFinger(const scores::Performance& p, scores::Hand hand, int finger, double t) {
  int pitch = -1;
  double nearest = 1e30;
  for (const scores::Note& n : p.notes) {
    if (n.hand != hand || n.finger != finger || !InPlayedWindow(n, t)) continue;
    const double d = t < n.onset_s ? n.onset_s - t : t > n.release_s ? t - n.release_s : 0.0;
    if (d < nearest) {
      nearest = d;
      pitch = n.pitch;
    }
  }
  return pitch;
}

// 0 when t lies between two planned key frames of arm `side` (or outside its poses), 1 when
// either end of its interval is an in-between pose.
int IntervalKind(const Piece& piece, int side, double t) {
  const std::vector<double>& ts =
      piece.built->motion.track(side == 0 ? solver::Side::kLeft : solver::Side::kRight).time_s;
  if (!(t > ts.front()) || t >= ts.back()) return 0;
  const size_t i = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin()) - 1;
  const std::set<double>& keys = piece.key_times[side];
  return keys.count(ts[i]) && keys.count(ts[i + 1]) ? 0 : 1;
}

// Where the skin inside unplayed keys comes from, per piece: what enters (a finger playing a
// key, a finger playing nothing, the thumb, the palm) and which key (the black neighbour of the
// white key a finger plays, a white neighbour, another key), and how deep (frames by their
// deepest vertex). It decides what to fix; the test prints it.
struct ContactBreakdown {
  static constexpr int kCauses = 5, kKeys = 4, kBins = 7;
  static constexpr const char* kCauseNames[kCauses] = {"long finger playing", "long finger free",
                                                       "thumb playing", "thumb free", "palm/arm"};
  static constexpr const char* kKeyNames[kKeys] = {"black beside its white key",
                                                   "white beside its key",
                                                   "black beside its black key", "other key"};
  static constexpr double kBinEdges[kBins] = {0.5, 1, 2, 3, 5, 10, 20};  // mm, lower edges
  // Per cause and key: frames with a vertex there, and the deepest (mm).
  std::array<std::array<std::set<int>, kKeys>, kCauses> frames;
  std::array<std::array<double, kKeys>, kCauses> deepest{};
  std::array<int, kBins> histogram{};
  // Frames by the interval of the arm with the deepest vertex (IntervalKind), and deeper than
  // 3 mm.
  std::array<int, 2> intervals{}, deep_intervals{};
  void AddInterval(int kind, double mm) {
    ++intervals[kind];
    if (mm >= 3) ++deep_intervals[kind];
  }
  void Add(int frame, int cause, int key, double mm) {
    frames[cause][key].insert(frame);
    deepest[cause][key] = std::max(deepest[cause][key], mm);
  }
  void AddFrame(double mm) {
    int bin = 0;
    while (bin + 1 < kBins && mm >= kBinEdges[bin + 1])
      ++bin;
    ++histogram[bin];
  }
  void Print() const {
    for (int c = 0; c < kCauses; ++c)
      for (int k = 0; k < kKeys; ++k)
        if (!frames[c][k].empty())
          std::printf("  %-20s in %-27s %4zu frames, deepest %5.2f mm\n", kCauseNames[c],
                      kKeyNames[k], frames[c][k].size(), deepest[c][k]);
    std::printf("  frames by their deepest vertex, mm:");
    for (int b = 0; b < kBins; ++b)
      std::printf(
          " [%g, %s) %d", kBinEdges[b],
          b + 1 < kBins ? std::to_string(static_cast<int>(kBinEdges[b + 1])).c_str() : "inf",
          histogram[b]);
    std::printf(
        "\n  frames between two key frames %d (%d deeper than 3 mm), next to an in-between "
        "pose %d (%d)\n",
        intervals[0], deep_intervals[0], intervals[1], deep_intervals[1]);
  }
};

class FrameBuilderTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FrameBuilderTest, PadsTrackTheModelAndKeysOnlyMoveWhenPlayed) {
  const auto piece = LoadPiece(GetParam());
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const FrameBuilderOptions options;
  FrameBuilder builder(piece->built->motion, piece->left(), piece->right(), keyboard, options);
  std::array<std::array<std::vector<uint32_t>, 5>, 2> distal;
  for (int s = 0; s < 2; ++s) {
    for (int f = 1; f <= 5; ++f) {
      distal[s][f - 1] = DistalTriangles(
          builder.meshes(s == 0 ? solver::Side::kLeft : solver::Side::kRight).skin, f);
      ASSERT_FALSE(distal[s][f - 1].empty());
    }
  }
  const solver::Motion& motion = piece->built->motion;
  double worst_pad_mm = 0;
  int unplayed_sinks = 0, vertices_in_keys = 0, frames = 0;
  // Skin vertices the builder pushed out of keys they grazed (key_contact_m), and their frames.
  long contact_vertices = 0;
  int contact_frames = 0;
  double deepest_mm = 0, free_deepest_mm = 0;
  int free_deepest_frame = -1, free_deepest_side = -1, free_deepest_digit = -1;
  int deepest_bone = -1;
  std::set<int> frames_with_contact, frames_with_free_contact;
  std::map<int, int> frames_by_bone;  // the bone of each contact frame's deepest vertex
  // Per frame with skin inside an unplayed key: its deepest vertex, mm, and that vertex's bone.
  std::vector<std::tuple<int, double, int>> contacts;
  ContactBreakdown breakdown;
  const solver::HandClearance left_clearance(piece->left(), keyboard),
      right_clearance(piece->right(), keyboard);
  std::set<int> frames_with_free_capsule;
  double free_capsule_mm = 0;
  // The hands inside each other: frames where a capsule of the left hand overlaps one of the
  // right's by more than 2 mm (the capsules bound the skin from outside), and the deepest.
  int hands_frames = 0;
  double hands_mm = 0, hands_t = 0;
  for (double t = motion.start_s(); t <= motion.end_s(); t += 1 / kFps, ++frames) {
    builder.Build(t);
    const int grazed = builder.arm(solver::Side::kLeft).contact_vertices +
                       builder.arm(solver::Side::kRight).contact_vertices;
    contact_vertices += grazed;
    contact_frames += grazed > 0;
    double frame_mm = 0;
    int frame_bone = -1, frame_side = -1;
    for (int s = 0; s < 2; ++s) {
      const solver::Side side = s == 0 ? solver::Side::kLeft : solver::Side::kRight;
      const ArmFrame& arm = builder.arm(side);
      const auto& idx = builder.meshes(side).skin.indices;
      for (int f = 0; f < 5; ++f) {
        double best = 1e30;
        for (uint32_t tri : distal[s][f]) {
          best = std::min(
              best, PointTriangleDistance(arm.pads_K[f], ToEigen(arm.skin_positions[idx[3 * tri]]),
                                          ToEigen(arm.skin_positions[idx[3 * tri + 1]]),
                                          ToEigen(arm.skin_positions[idx[3 * tri + 2]])));
        }
        worst_pad_mm = std::max(worst_pad_mm, 1e3 * best);
      }
      // The solver's view: the deepest capsule of a digit that plays nothing, in the keys no
      // finger of the hand plays (hand_clearance.h, the rest key tops).
      {
        const scores::Hand hand = s == 0 ? scores::Hand::kLeft : scores::Hand::kRight;
        solver::PlayedKeys played{};
        for (const scores::Note& n : piece->performance.notes)
          if (n.hand == hand && n.finger && InPlayedWindow(n, t))
            played[n.pitch - 21] |= static_cast<uint8_t>(1u << (*n.finger - 1));
        const solver::HandClearance& hc = s == 0 ? left_clearance : right_clearance;
        solver::ArmData data;
        solver::ForwardKinematics(s == 0 ? piece->left() : piece->right(), arm.q, &data);
        for (int c = 0; c < static_cast<int>(hc.capsules().size()); ++c) {
          const int part = static_cast<int>(hc.capsules()[c].part);
          if (part >= 5 || !FingerFree(piece->performance, hand, part + 1, t)) continue;
          const double d = hc.Depth(data, c, played, 0.0).depth_m;
          if (d > 0.0005) frames_with_free_capsule.insert(frames);
          free_capsule_mm = std::max(free_capsule_mm, 1e3 * d);
        }
      }
      // Skin more than 0.5 mm inside a key that no note is playing.
      const std::vector<uint8_t>& bones = builder.meshes(side).skin.bone_hint;
      for (size_t i = 0; i < arm.skin_positions.size(); ++i) {
        const solver::Key* in = nullptr;
        const double mm = 1e3 * test_library::DepthInUnplayedKey(arm.skin_positions[i], keyboard,
                                                                 builder.key_depressions(),
                                                                 piece->performance, t, &in);
        if (in == nullptr) continue;
        const solver::Key& key = *in;
        if (mm > frame_mm) {
          frame_mm = mm;
          frame_bone = bones[i];
          frame_side = s;
        }
        frames_with_contact.insert(frames);
        ++vertices_in_keys;
        const int digit = DigitOfBone(bones[i]);
        const scores::Hand hand = s == 0 ? scores::Hand::kLeft : scores::Hand::kRight;
        const int own = digit > 0 ? PitchOfFinger(piece->performance, hand, digit, t) : -1;
        const int cause = digit == 0 ? 4 : (digit == 1 ? 2 : 0) + (own < 0 ? 1 : 0);
        int relation = 3;
        if (own >= 0 && key.black && !solver::IsBlackPitch(own) && std::abs(key.pitch - own) == 1)
          relation = 0;
        else if (own >= 0 && !key.black && std::abs(key.pitch - own) <= 2)
          relation = 1;
        else if (own >= 0 && key.black && solver::IsBlackPitch(own) &&
                 std::abs(key.pitch - own) <= 3)
          relation = 2;
        breakdown.Add(frames, cause, relation, mm);
        if (digit > 0 && FingerFree(piece->performance, hand, digit, t)) {
          frames_with_free_contact.insert(frames);
          if (mm > free_deepest_mm) {
            free_deepest_mm = mm;
            free_deepest_frame = frames;
            free_deepest_side = s;
            free_deepest_digit = digit;
          }
        }
      }
    }
    {
      const double mm =
          1e3 * left_clearance.HandsDepth(builder.arm(solver::Side::kLeft).q, right_clearance,
                                          builder.arm(solver::Side::kRight).q);
      hands_frames += mm > 2;
      if (mm > hands_mm) {
        hands_mm = mm;
        hands_t = t;
      }
    }
    if (frame_bone >= 0) {
      breakdown.AddFrame(frame_mm);
      breakdown.AddInterval(IntervalKind(*piece, frame_side, t), frame_mm);
      contacts.emplace_back(frames, frame_mm, frame_bone);
      ++frames_by_bone[frame_bone];
      if (frame_mm > deepest_mm) {
        deepest_mm = frame_mm;
        deepest_bone = frame_bone;
      }
    }
    for (int k = 0; k < solver::kNumKeys; ++k) {
      if (builder.key_depressions()[k] > 0.1 && !BeingPlayed(piece->performance, k + 21, t)) {
        ++unplayed_sinks;
        std::printf("  key %d sinks by %.2f at %.3f s unplayed\n", k + 21,
                    builder.key_depressions()[k], t);
      }
    }
  }
  // The poses themselves: the deepest skin of each arm at each key pose's time, planned key
  // frames and in-between poses apart (poses deeper than 0.5 mm / all).
  {
    std::array<int, 2> deep{}, all{};
    for (int s = 0; s < 2; ++s) {
      const solver::Side side = s == 0 ? solver::Side::kLeft : solver::Side::kRight;
      for (double t : motion.track(side).time_s) {
        builder.Build(t);
        const ArmFrame& arm = builder.arm(side);
        double mm = 0;
        for (const raytrace::Vec3& v : arm.skin_positions) {
          if (v.y > keyboard.options().black_height_m || v.z > 0.0005 || v.z < -0.16) continue;
          for (const solver::Key& key : keyboard.keys()) {
            if (v.x < key.front_x_min - 0.001 || v.x > key.front_x_max + 0.001) continue;
            if (!key.ContainsTop(v.x, v.z)) continue;
            const double top = key.top_y - builder.key_depressions()[key.pitch - 21] * key.dip_m;
            if (v.y < top && v.y > key.bottom_y && !BeingPlayed(piece->performance, key.pitch, t))
              mm = std::max(mm, 1e3 * (top - v.y));
          }
        }
        const int kind = piece->key_times[s].count(t) ? 0 : 1;
        ++all[kind];
        if (mm > 0.5) ++deep[kind];
      }
    }
    std::printf("  poses with skin deeper than 0.5 mm: key frames %d of %d, in-between %d of %d\n",
                deep[0], all[0], deep[1], all[1]);
  }
  RecordProperty("worst_pad_mm", std::to_string(worst_pad_mm));
  std::printf(
      "%s: %d frames, worst pad %.3f mm, unplayed sinks %d; skin more than 0.5 mm inside "
      "unplayed keys: %d vertex-frames in %zu frames, deepest %.2f mm (bone %d)\n",
      GetParam().c_str(), frames, worst_pad_mm, unplayed_sinks, vertices_in_keys,
      frames_with_contact.size(), deepest_mm, deepest_bone);
  std::printf("  by the bone of each frame's deepest vertex:");
  for (const auto& [bone, count] : frames_by_bone)
    std::printf(" %d: %d", bone, count);
  std::printf(
      "\n  fingers playing nothing then: %zu frames, deepest %.2f mm (frame %d, %s finger %d)\n",
      frames_with_free_contact.size(), free_deepest_mm, free_deepest_frame,
      free_deepest_side == 0 ? "left" : "right", free_deepest_digit);
  breakdown.Print();
  std::printf(
      "  skin pushed out of keys it grazed (up to %.1f mm): %ld vertex-frames in %d frames\n",
      1e3 * options.key_contact_m, contact_vertices, contact_frames);
  std::printf(
      "  the solver's capsules of fingers playing nothing: %zu frames deeper than 0.5 mm, "
      "deepest %.2f mm\n",
      frames_with_free_capsule.size(), free_capsule_mm);
  std::printf(
      "  the hands' capsules inside each other by more than 2 mm: %d frames, deepest %.1f "
      "mm at %.3f s\n",
      hands_frames, hands_mm, hands_t);
  std::sort(contacts.begin(), contacts.end(),
            [](const auto& a, const auto& b) { return std::get<1>(a) > std::get<1>(b); });
  for (size_t i = 0; i < std::min<size_t>(contacts.size(), 8); ++i) {
    const auto& [frame, mm, bone] = contacts[i];
    std::printf("  frame %d (%.3f s): %.2f mm, bone %d\n", frame, motion.start_s() + frame / kFps,
                mm, bone);
  }
  // What the camera sees is what the solver planned: the pads on the mesh within 1 mm.
  EXPECT_LT(worst_pad_mm, 1.0);
  // Keys move only under a played note (the motion's brief dips in fast moves: ≤ 1 frame).
  EXPECT_LE(unplayed_sinks, 1);
  // No hand vertex more than 0.5 mm inside a key no note is playing: the solver lifts the
  // clearance capsules (solver/hand_clearance.h) of the fingers without a target out of every
  // key, at the key frames and (fingers free at both ends) the in-between frames, and at key
  // frames moves each playing finger about its held pad and then the whole arm with every pad
  // held. Not reached (the breakdown above says where). Most of it was a pressing finger whose pad
  // sits on its key's centre line and at its pressed top, but whose middle phalanx and DIP
  // knuckle lay 8–14 mm below the pad: hooked back under its pad, slanted across its key, so that
  // the knuckle, 18–20 mm wide, was below the neighbours' tops. The hand now keeps a shape in the
  // pads' IK (KeyPoseOptions::finger_shape, knuckle floors): every finger's PIP and DIP above the
  // keys it does not play by the skin's radius, and an arch (MCP heads 40 mm above the white
  // tops, a playing finger's PIP 20 mm and DIP 10 mm above its pad), also in the in-between frames
  // (without the MCP heads' floor there, and without the free fingers' floors). The knuckle floors
  // alone, at key frames, flattened the hand (the finger laid along its key, the wrist dropped);
  // with the arch it stays curved. Frames with skin in an unplayed key, before the shape → with
  // it: Für Elise 753 → 480 (deepest 28.9 → 29.1 mm), K. 545 439 → 295 (22.3 mm), the chords 485
  // → 487 (14.1 → 11.3 mm); the frames between two key frames 279 → 22 in Für Elise. The
  // slimmer wrist of the rest mesh (scene/sdf_body.cpp) moved every skin vertex by up to 0.5 mm
  // and took Für Elise to 485 frames. What is left: the frames next to an in-between pose (Für
  // Elise 458 of 480); a finger pressing a white
  // key's narrow back part between two black keys, whose DIP cannot rise over them with its pad
  // held (black beside its white key, 88 frames in Für Elise); the thumb playing on its side
  // (143); the chords, a finger slanted across its white neighbour with three pads held; and the
  // fingers playing nothing (Für Elise 224 frames): the left hand stretched from E2 to E3 (frame
  // 849, the middle finger 29 mm deep). Floors on the free fingers of the in-between frames too
  // took the chords' left ring finger deeper (66 → 127 frames, 6.8 → 10.3 mm) for 8 fewer Für
  // Elise frames, so they are not used. Then the skin gives: up to 2 mm inside a key at rest it is
  // pushed to the key's nearest face (FrameBuilderOptions::key_contact_m, scene/key_contact.h), as
  // a finger's side flattens against the wall of the key beside its own. Frames with skin in an
  // unplayed key: Für Elise 485 → 185, K. 545 294 → 137, the chords 487 → 483 (the chords' are
  // 5–11 mm deep: the hand held low over three pads). What is left is deeper than the skin gives,
  // and is the pose's. An in-between frame that the shape would swing the arm in goes without it
  // (KeyPoseOptions::finger_shape_in_between_arm_rad: such swings struck notes of the corpus Für
  // Elise up to 96 ms early): Für Elise 185 → 200 (deepest 29.1 → 26.8 mm), K. 545 137 → 139.
  // The left hand kept out of the right's (ClearanceOptions::hands_apart): Für Elise 200 → 205
  // (free fingers 103 → 109), K. 545 139 → 142 (108 → 113), the chords unchanged; a hand that gives
  // way to the other with its pads held lowers or turns a little into the keys beside them.
  // The scale and the thumb-under study, measured when they joined this test (every bundled
  // score is here): 52 of 347 and 60 of 379 frames, nearly all of them fingers playing nothing
  // (49 and 51), in single frames between two poses: a finger on its way from one key to the
  // next, free in the in-between frames but not at both their ends, was not moved there, and
  // hung its distal bones into the keys beside (KeyPoseOptions::free_finger_ramp_s). With it
  // moved: Für Elise 205 → 119 (free fingers 109 → 14), K. 545 142 → 99 (113 → 67), the chords
  // 483 → 481 (35 → 17), the scale 52 → 7 (49 → 3), the thumb-under study 60 → 26 (51 → 20);
  // the hands inside each other in Für Elise 79 → 73 frames. A capsule inside a key at an end of
  // an interval now held in between to its ends' depth (it was not checked): Für Elise 119 → 114,
  // K. 545 99 → 92, the scale 7 → 3, the thumb-under study 26 → 21 (deepest 7.7 → 3.9 mm).
  // A free finger still hooked at a key frame tried again raised at its knuckle as well
  // (key_poses_clearance.cpp): Für Elise's deepest 26.6 → 17.5 mm (its free fingers 12 → 10
  // frames, 26.6 → 6.0 mm deep; vertex-frames 6438 → 4582), but 114 → 116 frames, and the
  // hands inside each other 73 → 76: a raised finger of one hand in the bridge meets the other.
  // A hand stretched across an octave strikes a white key among black keys on its front part
  // (KeyboardOptions::stretch_semitones): Für Elise 116 → 102 frames, deepest 17.5 → 9.9 mm
  // (frames 10 mm deep or more 29 → 0; long fingers in the black key beside theirs 59 → 32
  // frames), vertex-frames 4582 → 2156, free fingers 10 → 9 (6.0 → 5.2 mm), the hands inside
  // each other 76 → 78; the other scores unchanged. The pads waiting over their keys 4 mm
  // above them instead of 3 (KeyFrameOptions::over_m: a steep fingertip reaches below its pad
  // point): Für Elise 102 → 59 (vertex-frames 2156 → 1266, the hands 78 → 73), K. 545 92 → 76
  // (free fingers 66 → 52, 4.9 → 3.2 mm), the chords 481 → 479 but deeper (10.2 → 15.6 mm,
  // frames 10 mm deep or more 33 → 68), the scale 3 → 7, the thumb-under study 21 → 16 (3.9 →
  // 4.9 mm). A key frame that only lifts fingers solved again by the least change where the
  // prior would turn the arm (KeyPoseOptions::lift_max_arm_change_rad; the left wrist's flicks
  // in Für Elise): Für Elise 59 → 56 (free fingers 6 → 2, 5.0 → 4.1 mm; the hands inside each
  // other 73 → 76), K. 545 76 → 78 (free fingers 52 → 53, 3.2 → 3.6 mm), the others unchanged.
  // The bounds below are what is reached, to keep it from getting worse. K. 545's frames are not
  // stable under noise: both shoulders moved along x by 1 nm gave 88 and 104 frames (free fingers
  // 64 and 66), by 1 µm 96, and the capsules' key floors computed in a form equal up to rounding
  // (about 1e-16) 91; the other four moved by at most one frame. A K. 545 failure after a change
  // that is not meant to touch it may be that noise: judge such a change on the other scores,
  // and every solver change on the mean over shoulder offsets that scene_contact_noise prints
  // (tests/scene/contact_noise.cpp). With offsets 0, ±1 nm and ±1 µm it gave Für Elise 56–62
  // frames (mean 58.2), K. 545 78–107 (95.0), the chords 479, the scale 6–7, the thumb-under
  // study 16–17. A playing long finger's distal capsule ending at its tip, not a sphere past it
  // (ClearanceCapsule::playing_tail_J; the thumb's as it was), over those five offsets: Für Elise
  // 58.2 → 54.0 frames (52–56; free fingers 3.4 → 2.0 frames, deepest 4.4 → 3.9 mm, arm snaps
  // 21.8 → 18.2), K. 545 95.0 → 88.8 (72–101; free 63.4 → 60.4 frames, arm snaps 72.6 → 67.4,
  // but its free fingers' deepest 5.2 → 7.8 mm: 8.0 mm in three of five, the left index in A3
  // while the thumb strikes C4 again at 10.9 s), the chords 479 → 480, the scale 6.2 → 7.0
  // (deepest 6.1 → 6.5 mm), the thumb-under study 16.8 → 16.6. A finger's key no longer its own
  // once let go, and its release point 5 mm higher (KeyPoseOptions::release_extra_m; a hand at
  // rest kept its skin in the keys it had let go), over five offsets: K. 545 88.8 → 43.8 frames
  // (40–53; free fingers 60.4 → 14.8, deepest 7.8 → 4.1 mm), the thumb-under study 16.6 → 2.8
  // (free 13 → 1.2), the scale 7.0 → 4.4 (but deepest 6.5 → 7.3 mm), the chords 480, and Für
  // Elise 54.0 → 56.8 (54–59; free 2.0 → 3.2). The thumb's phalanges three flat capsules side by
  // side, not one round one (solver/hand_clearance.cpp, kThumbAcross; a thumb on a white key
  // between two others could not be cleared), over five offsets: the chords 480 → 362 frames,
  // the scale 4.4 → 1.0, the thumb-under study 2.8 → 0.2, but Für Elise 56.8 → 63.6 (the left
  // index's DIP in F3 a frame before it lets E3 go, 8 times) and K. 545 43.8 → 49.6 (free
  // fingers 14.8 → 19.4, deepest 4.1 → 6.6 mm). An octave chord's thumb at the front edge of its
  // key and its little finger 30 mm in (Keyboard::StrikePoint; the hand had yawed toward the
  // little finger and rolled its fingers into the keys beside theirs), over five offsets: the
  // chords 362 → 114.8 frames (68–190), deepest 15.6 → 11.3 mm, but now 55.4 frames of a finger
  // playing nothing (0 before): the right middle finger, free in C-F-A-C between the index on F4
  // and the ring finger on A4, hooked 11 mm into G4; the other scores unchanged (no octave
  // chords). A finger that let a key go making way for the other hand (KeyFrameOptions::
  // other_hand_s) and the in-between frames kept apart from it only where that does not swing
  // the arm (KeyPoseOptions::apart_in_between_arm_rad), over five offsets: Für Elise 63.6 → 68.0
  // (62–75; worse: at −1 µm the left hand's free fingers 15 mm inside G#4 in the bridge), free
  // fingers 3.6 → 7.0; the other scores unchanged (the hands share no key). A free finger
  // reseeded in the in-between frames of a long interval too (KeyPoseOptions::
  // reseed_in_between_min_s), over five offsets: the chords 114.8 → 78.8 (39–146; the right
  // middle finger out of G4, fingers playing nothing 55.4 → 3.0, but deepest 11.3 → 11.8 mm: the
  // index and ring fingers' knuckles in E4 and G#4 in another configuration of the held hand),
  // K. 545 49.6 → 46.6, the others unchanged. The bounds are the offset 0.
  const std::map<std::string, ContactBound> bounds = {
      {"fur_elise", {62, 9.9, 2, 2.5, 39}},          // of 1260 frames
      {"k545_opening", {49, 19.2, 17, 6.6, 6}},      // of 660
      {"chord_progression", {39, 11.8, 5, 7.9, 0}},  // of 499
      {"c_major_scale", {1, 3.7, 0, 0.0, 0}},        // of 347
      {"thumb_under", {1, 2.8, 1, 2.8, 0}},          // of 379
  };
  const ContactBound& bound = bounds.at(GetParam());
  EXPECT_LE(static_cast<int>(frames_with_contact.size()), bound.frames);
  EXPECT_LE(deepest_mm, bound.deepest_mm);
  EXPECT_LE(static_cast<int>(frames_with_free_contact.size()), bound.free_frames);
  EXPECT_LE(free_deepest_mm, bound.free_deepest_mm);
  // The hands apart: the left hand is solved around the right and the right again around it
  // (solver/motion_builder.h). Frames with the capsules more than 2 mm inside each other, without
  // → with: Für Elise 111 → 79 (deepest 48.8 → 53.1 mm), K. 545 17 → 6 (13.2 → 10.8 mm). What is
  // left is the bridge of Für Elise (26.4–30.5 s), where the score has the two hands take E5 and
  // D#5 in turn 0.23 s apart, each with its palm over the same keys: with the pads held the
  // hands cannot pass each other (the frames that strike or approach a key keep their pose).
  // With the finger that let E5 or D#5 go free while the other hand comes (KeyFrameOptions::
  // other_hand_s), Für Elise 74 → 39 (over five offsets 70.2 → 39.0, deepest 51.4 → 55.3 mm:
  // the two thenar eminences, where the turns change hands).
  EXPECT_LE(hands_frames, bound.hands_frames);
}

INSTANTIATE_TEST_SUITE_P(Library, FrameBuilderTest,
                         ::testing::Values("fur_elise", "k545_opening", "chord_progression",
                                           "c_major_scale", "thumb_under"));

}  // namespace
}  // namespace ph::scene
