// Tests of the camera presets: the used keys fill the image within the margin, seen from the
// side each preset promises, through raytrace::Camera's own projection.
#include "scene/camera_rig.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "solver/arm_model.h"
#include "solver/shoulder_placement.h"

namespace ph::scene {
namespace {

using raytrace::Transform;
using raytrace::Vec3;

constexpr CameraPreset kPresets[] = {CameraPreset::kOverhead, CameraPreset::kPlayer,
                                     CameraPreset::kSide, CameraPreset::kCloseupRight};

// NDC (x, y) of p_W through the camera, and whether it is in front of it.
struct Projected {
  double x, y;
  bool in_front;
};
Projected Project(const raytrace::Camera& camera, const Eigen::Vector3d& p) {
  float m[16];
  camera.WorldToNdc(m);
  double c[4];
  for (int i = 0; i < 4; ++i)
    c[i] = m[4 * i] * p.x() + m[4 * i + 1] * p.y() + m[4 * i + 2] * p.z() + m[4 * i + 3];
  return {c[0] / c[3], c[1] / c[3], c[3] > 0};
}

Eigen::Vector3d Apply(const Transform& X, const Eigen::Vector3d& p) {
  const Vec3 w =
      X.Point({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  return {w.x, w.y, w.z};
}

TEST(CameraRig, ParsesThePresetNames) {
  EXPECT_EQ(ParseCameraPreset("overhead"), CameraPreset::kOverhead);
  EXPECT_EQ(ParseCameraPreset("player"), CameraPreset::kPlayer);
  EXPECT_EQ(ParseCameraPreset("side"), CameraPreset::kSide);
  EXPECT_EQ(ParseCameraPreset("closeup-right"), CameraPreset::kCloseupRight);
  for (CameraPreset p : kPresets)
    EXPECT_EQ(ParseCameraPreset(CameraPresetName(p)), p);
  EXPECT_THROW(ParseCameraPreset("Overhead"), Error);
  EXPECT_THROW(ParseCameraPreset(""), Error);
}

// Every corner of the framed box (which holds every used key) lies inside the image with the
// margin, and the framing is tight: some corner reaches the margin.
TEST(CameraRig, UsedKeysFillTheImageWithinTheMargin) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const CameraRigOptions options;
  const Transform X_WK = Transform::Translate({0.2f, 0.8f, -0.1f}) *
                         Transform::Rotate(raytrace::Normalize({0.1f, 1, 0}), 0.3f);
  for (const Transform& X : {Transform(), X_WK}) {
    for (CameraPreset preset : kPresets) {
      const double margin = PresetOptions(options, preset).margin;
      for (auto [lo, hi] : {std::pair{21, 108}, {45, 88}, {60, 72}, {64, 64}}) {
        for (auto [w, h] : {std::pair{1920, 1080}, {1024, 768}, {512, 640}}) {
          const raytrace::CameraParams params =
              FrameCamera(preset, options, keyboard, X, lo, hi, static_cast<double>(w) / h);
          const raytrace::Camera camera(params, w, h);
          double reach = 0;
          for (const Eigen::Vector3d& c_K : FramedBox(preset, options, keyboard, lo, hi)) {
            const Projected p = Project(camera, Apply(X, c_K));
            EXPECT_TRUE(p.in_front);
            EXPECT_LE(std::abs(p.x), 1 - margin + 1e-4) << CameraPresetName(preset) << lo;
            EXPECT_LE(std::abs(p.y), 1 - margin + 1e-4) << CameraPresetName(preset) << lo;
            reach = std::max({reach, std::abs(p.x), std::abs(p.y)});
          }
          EXPECT_GT(reach, 1 - margin - 0.01)
              << CameraPresetName(preset) << " " << lo << ".." << hi;
          // The used keys' top corners are inside the box, hence in the image.
          const auto box = FramedBox(preset, options, keyboard, lo, hi);
          const int first = preset == CameraPreset::kCloseupRight
                                ? std::max(lo, hi - options.closeup_span_semitones)
                                : lo;
          for (int pitch : {first, hi}) {
            const solver::Key& k = keyboard.key(pitch);
            EXPECT_GE(k.front_x_min, box[0].x());
            EXPECT_LE(k.front_x_max, box[7].x());
          }
        }
      }
    }
  }
}

TEST(CameraRig, PresetsLookFromWhereTheyPromise) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const CameraRigOptions options;
  const double aspect = 16.0 / 9;
  const double right_end = keyboard.keys().back().front_x_max;
  auto camera = [&](CameraPreset p) {
    return FrameCamera(p, options, keyboard, Transform(), 45, 88, aspect);
  };
  const raytrace::CameraParams overhead = camera(CameraPreset::kOverhead);
  const raytrace::CameraParams player = camera(CameraPreset::kPlayer);
  const raytrace::CameraParams side = camera(CameraPreset::kSide);
  const raytrace::CameraParams closeup = camera(CameraPreset::kCloseupRight);
  // All above the keys; overhead steeply down from the player's side.
  for (const auto& c : {overhead, player, side, closeup})
    EXPECT_GT(c.eye.y, 0.05f);
  const Vec3 down = raytrace::Normalize(overhead.look_at - overhead.eye);
  EXPECT_LT(down.y, -0.8f);
  EXPECT_GT(overhead.eye.z, 0);
  // The player's view comes from +z behind the hands, right of the middle, above and in front
  // of the shoulders (z = 0.40 m, 0.37 m above the keys), less steeply than the overhead.
  EXPECT_GT(player.eye.z, 0.2f);
  EXPECT_LT(player.eye.z, 0.4f);
  EXPECT_GT(player.eye.y, 0.4f);
  EXPECT_GT(player.eye.x, player.look_at.x);
  EXPECT_GT(player.eye.x, overhead.eye.x);
  EXPECT_GT(raytrace::Normalize(player.look_at - player.eye).y, down.y);
  // The side view from beyond the treble end, low.
  EXPECT_GT(side.eye.x, right_end);
  EXPECT_LT(raytrace::Normalize(side.look_at - side.eye).y, -0.1f);
  EXPECT_GT(raytrace::Normalize(side.look_at - side.eye).y, -0.45f);
  // The close-up is nearer than the overhead and aims right of middle C.
  EXPECT_LT(raytrace::Length(closeup.eye - closeup.look_at),
            raytrace::Length(overhead.eye - overhead.look_at));
  EXPECT_GT(closeup.look_at.x, keyboard.key(60).centre_x);
}

// The arms end at the shoulders in sleeve tops that must never be seen: a 6 cm neighbourhood of
// each shoulder of the default pianist lies outside the image (or behind the eye) of every
// preset, for any range of keys.
TEST(CameraRig, ShouldersStayOutOfThePicture) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const CameraRigOptions options;
  const solver::ArmModelOptions arm;
  for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
    const Eigen::Vector3d shoulder = solver::ShoulderPosition(arm.placement, arm.stature_m, side);
    for (CameraPreset preset : kPresets) {
      for (auto [lo, hi] : {std::pair{21, 108}, {45, 88}, {60, 72}, {33, 60}}) {
        const raytrace::Camera camera(
            FrameCamera(preset, options, keyboard, Transform(), lo, hi, 16.0 / 9), 1600, 900);
        for (int corner = 0; corner < 27; ++corner) {
          const Eigen::Vector3d p =
              shoulder + 0.06 * Eigen::Vector3d(corner % 3 - 1, corner / 3 % 3 - 1, corner / 9 - 1);
          const Projected q = Project(camera, p);
          EXPECT_FALSE(q.in_front && std::abs(q.x) < 1 && std::abs(q.y) < 1)
              << CameraPresetName(preset) << " " << lo << ".." << hi << " sees the shoulder";
        }
      }
    }
  }
}

TEST(CameraRig, CloseupLeavesTheFarKeysOut) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const CameraRigOptions options;
  const raytrace::CameraParams params =
      FrameCamera(CameraPreset::kCloseupRight, options, keyboard, Transform(), 40, 96, 16.0 / 9);
  const raytrace::Camera camera(params, 1600, 900);
  const solver::Key& far = keyboard.key(40);
  const Projected p = Project(camera, {far.front_x_min, 0, far.front_z});
  EXPECT_GT(std::abs(p.x), 1.0);
  const solver::Key& used = keyboard.key(96);
  const Projected q = Project(camera, {used.front_x_max, 0, used.front_z});
  EXPECT_LT(std::abs(q.x), 1.0);
}

// reach_behind_m moves the box's back face behind the keys' back ends, nothing else.
TEST(CameraRig, ReachBehindWidensTheBoxBackward) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  CameraRigOptions options;
  options.side.reach_behind_m = 0;
  const auto plain = FramedBox(CameraPreset::kSide, options, keyboard, 50, 80);
  options.side.reach_behind_m = 0.35;
  const auto deep = FramedBox(CameraPreset::kSide, options, keyboard, 50, 80);
  const double back_z = keyboard.key(60).back_z;
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(deep[i].x(), plain[i].x());
    EXPECT_EQ(deep[i].y(), plain[i].y());
    if (i & 4) {
      EXPECT_EQ(deep[i].z(), plain[i].z());
    } else {
      EXPECT_NEAR(plain[i].z(), back_z, 1e-9);
      EXPECT_NEAR(deep[i].z(), back_z - 0.35, 1e-9);
    }
  }
}

TEST(CameraRig, RejectsBadOptions) {
  CameraRigOptions options;
  options.side.fov_y_deg = 0;
  EXPECT_THROW(FrameCamera(CameraPreset::kSide, options, solver::DefaultKeyboard(), Transform(), 21,
                           108, 1.5),
               Error);
  EXPECT_THROW(FrameCamera(CameraPreset::kOverhead, CameraRigOptions{}, solver::DefaultKeyboard(),
                           Transform(), 21, 108, 0),
               Error);
  // Reversed and out-of-range pitches are put in order and clamped rather than refused.
  const auto a = FrameCamera(CameraPreset::kOverhead, CameraRigOptions{}, solver::DefaultKeyboard(),
                             Transform(), 200, -5, 1.5);
  const auto b = FrameCamera(CameraPreset::kOverhead, CameraRigOptions{}, solver::DefaultKeyboard(),
                             Transform(), 21, 108, 1.5);
  EXPECT_NEAR(a.eye.x, b.eye.x, 1e-6f);
  EXPECT_NEAR(a.eye.z, b.eye.z, 1e-6f);
}

}  // namespace
}  // namespace ph::scene
