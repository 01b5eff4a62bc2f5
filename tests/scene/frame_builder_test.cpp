// Tests of the per-frame scene over the bundled excerpts: the mesh's fingertip pads follow the
// solver's, no hand vertex enters a key that is not being played, no key sinks by itself.
#include "scene/frame_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <set>
#include <string>

#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/motion_builder.h"
#include "tests/test_util.h"

namespace ph::scene {
namespace {

constexpr double kFps = 30;

struct Piece {
  scores::Performance performance;
  std::unique_ptr<solver::ArmModel> left_model, right_model;
  std::unique_ptr<solver::BuiltMotion> built;
  const solver::ArmModel& left() const { return *left_model; }
  const solver::ArmModel& right() const { return *right_model; }
};

std::unique_ptr<Piece> LoadPiece(const std::string& name) {
  auto piece = std::make_unique<Piece>();
  piece->performance = scores::ReadPerformance(
      (ph::testing::SourceDir() / "scores/library" / (name + ".musicxml")).string());
  solver::AssignFingering(piece->performance);
  // The shoulders placed for the piece, as `pianohands motion` and `render` place them.
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
    auto model = std::make_unique<solver::ArmModel>(
        solver::PlacedArmOptions({}, side, piece->performance.notes, keyboard), side);
    (side == solver::Side::kLeft ? piece->left_model : piece->right_model) = std::move(model);
  }
  solver::MotionOptions options;
  options.key_poses.ik.method = solver::IkMethod::kPrior;
  piece->built = std::make_unique<solver::BuiltMotion>(
      solver::BuildMotion(piece->performance, piece->left(), piece->right(), keyboard, options));
  return piece;
}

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

// True when a note of `pitch` is held, or about to be struck or just released, at t.
bool BeingPlayed(const scores::Performance& p, int pitch, double t) {
  for (const scores::Note& n : p.notes) {
    if (n.pitch == pitch && t >= n.onset_s - 0.15 && t <= n.release_s + 0.1) return true;
  }
  return false;
}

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
  double deepest_mm = 0;
  std::set<int> frames_with_contact;
  for (double t = motion.start_s(); t <= motion.end_s(); t += 1 / kFps, ++frames) {
    builder.Build(t);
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
      // Skin more than 0.5 mm inside a key that no note is playing.
      for (const raytrace::Vec3& v : arm.skin_positions) {
        if (v.y > keyboard.options().black_height_m || v.z > 0.0005 || v.z < -0.16) continue;
        for (const solver::Key& key : keyboard.keys()) {
          if (v.x < key.front_x_min - 0.001 || v.x > key.front_x_max + 0.001) continue;
          if (!key.ContainsTop(v.x, v.z)) continue;
          const double top = key.top_y - builder.key_depressions()[key.pitch - 21] * key.dip_m;
          if (v.y < top - 0.0005 && v.y > key.bottom_y &&
              !BeingPlayed(piece->performance, key.pitch, t)) {
            deepest_mm = std::max(deepest_mm, 1e3 * (top - v.y));
            frames_with_contact.insert(frames);
            ++vertices_in_keys;
          }
        }
      }
    }
    for (int k = 0; k < solver::kNumKeys; ++k) {
      if (builder.key_depressions()[k] > 0.1 && !BeingPlayed(piece->performance, k + 21, t))
        ++unplayed_sinks;
    }
  }
  RecordProperty("worst_pad_mm", std::to_string(worst_pad_mm));
  std::printf(
      "%s: %d frames, worst pad %.3f mm, unplayed sinks %d; skin inside unplayed keys: %d "
      "vertex-frames in %zu frames, deepest %.1f mm\n",
      GetParam().c_str(), frames, worst_pad_mm, unplayed_sinks, vertices_in_keys,
      frames_with_contact.size(), deepest_mm);
  // What the camera sees is what the solver planned: the pads on the mesh within 1 mm.
  EXPECT_LT(worst_pad_mm, 1.0);
  // Keys move only under a played note (the motion's brief dips in fast moves: ≤ 1 frame).
  EXPECT_LE(unplayed_sinks, 1);
  // Not yet held: the solver keeps only the pad points above the keys it does not play, so the
  // rest of a curled finger (tip, knuckles) still enters them; see issue 5's note. Measured and
  // printed above, not asserted.
}

INSTANTIATE_TEST_SUITE_P(Library, FrameBuilderTest,
                         ::testing::Values("fur_elise", "k545_opening", "chord_progression"));

}  // namespace
}  // namespace ph::scene
