// Tests of motion blur in the per-frame scene: one shutter step is the unblurred frame bit for
// bit, every step is the pose a single-step Build gives at its time (as the renderer's rays see
// it), and the fastest finger of Für Elise streaks where it moves and nowhere else.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#include "core/error.h"
#include "raytrace/render.h"
#include "scene/frame_builder.h"
#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/kinematics.h"
#include "solver/motion_builder.h"
#include "tests/test_util.h"

namespace ph::scene {
namespace {

constexpr double kFps = 30;

// Für Elise's motion as `pianohands render` makes it, and one builder for all the tests.
struct Piece {
  scores::Performance performance;
  std::unique_ptr<solver::ArmModel> left, right;
  std::unique_ptr<solver::BuiltMotion> built;
  std::unique_ptr<FrameBuilder> builder;
  raytrace::Vec3 light_W;  // the centre of the one light, m
  const solver::Motion& motion() const { return built->motion; }
};

Piece& SharedPiece() {
  static const std::unique_ptr<Piece> piece = [] {
    auto p = std::make_unique<Piece>();
    p->performance = scores::ReadPerformance(
        (ph::testing::SourceDir() / "scores/library/fur_elise.musicxml").string());
    solver::AssignFingering(p->performance);
    const solver::Keyboard& keyboard = solver::DefaultKeyboard();
    p->left = std::make_unique<solver::ArmModel>(
        solver::PlacedArmOptions({}, solver::Side::kLeft, p->performance.notes, keyboard),
        solver::Side::kLeft);
    p->right = std::make_unique<solver::ArmModel>(
        solver::PlacedArmOptions({}, solver::Side::kRight, p->performance.notes, keyboard),
        solver::Side::kRight);
    solver::MotionOptions options;
    options.key_poses.ik.method = solver::IkMethod::kPrior;
    p->built = std::make_unique<solver::BuiltMotion>(
        solver::BuildMotion(p->performance, *p->left, *p->right, keyboard, options));
    // Only the key light (the softbox above the keys), made small so that its shadows are sharp
    // and FastFingerStreaksOnlyWhereItMoves knows where they fall.
    FrameBuilderOptions frame_options;
    frame_options.look.studio.key.width_m = 0.05f;
    frame_options.look.studio.key.height_m = 0.05f;
    frame_options.look.studio.fill.enabled = false;
    frame_options.look.studio.rim.enabled = false;
    frame_options.look.studio.environment.zenith = raytrace::Color(0);
    frame_options.look.studio.environment.horizon = raytrace::Color(0);
    frame_options.look.studio.environment.ground = raytrace::Color(0);
    p->light_W = frame_options.look.studio.key.centre_m;
    p->builder = std::make_unique<FrameBuilder>(p->built->motion, *p->left, *p->right, keyboard,
                                                frame_options);
    return p;
  }();
  return *piece;
}

// The frame (at 30 fps) whose fingertip pad moves fastest, and that pad's position then (K = W).
// `alone`: fastest relative to its wrist among the frames where both wrists are nearly still
// (under 20 cm/s), so that the finger is what moves.
struct FastFinger {
  double t_s = 0, speed_m_per_s = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

FastFinger FindFastFinger(const Piece& piece, bool alone) {
  FastFinger best;
  std::array<solver::ArmData, 2> a, b;
  const double h = 1 / (4 * kFps);
  for (double t = piece.motion().start_s(); t <= piece.motion().end_s(); t += 1 / kFps) {
    double wrists_m_per_s = 0;
    for (int s = 0; s < 2; ++s) {
      const solver::Side side = s == 0 ? solver::Side::kLeft : solver::Side::kRight;
      const solver::ArmModel& model = s == 0 ? *piece.left : *piece.right;
      solver::ForwardKinematics(model, piece.motion().Sample(side, t - h), &a[s]);
      solver::ForwardKinematics(model, piece.motion().Sample(side, t + h), &b[s]);
      const int w = solver::kWristPoint;
      wrists_m_per_s = std::max(wrists_m_per_s, (b[s].p_KP[w] - a[s].p_KP[w]).norm() / (2 * h));
    }
    if (alone && wrists_m_per_s > 0.2) continue;
    for (int s = 0; s < 2; ++s) {
      const int w = solver::kWristPoint;
      for (int f = 0; f < solver::kNumFingers; ++f) {
        Eigen::Vector3d d = b[s].p_KP[f] - a[s].p_KP[f];
        if (alone) d -= b[s].p_KP[w] - a[s].p_KP[w];
        const double speed = d.norm() / (2 * h);
        if (speed > best.speed_m_per_s) best = {t, speed, 0.5 * (a[s].p_KP[f] + b[s].p_KP[f])};
      }
    }
  }
  return best;
}

// A 64×36 view straight down onto p (m), 0.3 m above it, about 24 cm wide: a crop of the hand.
raytrace::Camera CropCamera(const Eigen::Vector3d& p) {
  raytrace::CameraParams c;
  c.look_at = raytrace::Vec3(static_cast<float>(p.x()), static_cast<float>(p.y()),
                             static_cast<float>(p.z()));
  c.eye = c.look_at + raytrace::Vec3(0, 0.3f, 0.02f);
  c.up = raytrace::Vec3(0, 0, -1);
  c.fov_y_deg = 25;
  return raytrace::Camera(c, 64, 36);
}

raytrace::ShutterOptions OpenShutter() {
  raytrace::ShutterOptions s;
  s.enabled = true;
  return s;
}

raytrace::Film RenderCrop(const raytrace::Scene& scene, const raytrace::Camera& camera,
                          bool shutter) {
  raytrace::RenderOptions o;
  o.width = 64;
  o.height = 36;
  o.spp = 8;
  o.threads = 2;
  o.path.max_depth = 2;
  o.shutter.enabled = shutter;
  return raytrace::Render(scene, camera, o);
}

// The first hit of each pixel centre's ray at ray time `time`.
std::vector<std::optional<raytrace::SurfaceHit>> TraceCentres(const raytrace::Scene& scene,
                                                              const raytrace::Camera& camera,
                                                              float time) {
  std::vector<std::optional<raytrace::SurfaceHit>> hits;
  for (int y = 0; y < 36; ++y) {
    for (int x = 0; x < 64; ++x) {
      raytrace::Ray ray = camera.GenerateRay({x + 0.5f, y + 0.5f}, {0.5f, 0.5f});
      ray.time = time;
      hits.push_back(scene.Intersect(ray));
    }
  }
  return hits;
}

bool SameBits(const std::vector<raytrace::Vec3>& a, const std::vector<raytrace::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(FrameShutter, IntervalAndStepTimes) {
  raytrace::ShutterOptions s = OpenShutter();
  FrameShutter f = MakeFrameShutter(s, 2.0, 30, 5);
  EXPECT_DOUBLE_EQ(f.open_s, 2.0 - 0.25 / 30);  // 180°: half the frame interval, centred
  EXPECT_DOUBLE_EQ(f.close_s, 2.0 + 0.25 / 30);
  EXPECT_EQ(f.StepTime(0), f.open_s);
  EXPECT_EQ(f.StepTime(4), f.close_s);
  EXPECT_NEAR(f.StepTime(2), 2.0, 1e-15);
  EXPECT_NEAR(f.StepTime(1), 2.0 - 0.125 / 30, 1e-15);
  s.centred = false;
  s.angle_deg = 90;
  f = MakeFrameShutter(s, 2.0, 30, 3);
  EXPECT_EQ(f.open_s, 2.0);
  EXPECT_DOUBLE_EQ(f.close_s, 2.0 + 0.25 / 30);
  // No blur: one step at the frame's time.
  s.enabled = false;
  f = MakeFrameShutter(s, 2.0, 30, 5);
  EXPECT_EQ(f.steps, 1);
  EXPECT_EQ(f.open_s, 2.0);
  EXPECT_EQ(f.close_s, 2.0);
  EXPECT_EQ(MakeFrameShutter(OpenShutter(), 2.0, 30, 1).steps, 1);
}

TEST(FrameBlur, BadShuttersAreErrors) {
  FrameBuilder& builder = *SharedPiece().builder;
  EXPECT_THROW(builder.Build(1.0, FrameShutter{1.0, 1.1, 0}), Error);
  EXPECT_THROW(builder.Build(1.0, FrameShutter{1.0, 1.1, 130}), Error);
  EXPECT_THROW(builder.Build(1.0, FrameShutter{1.1, 1.0, 3}), Error);
  EXPECT_THROW(builder.Build(1.0, FrameShutter{std::nan(""), 1.0, 3}), Error);
}

// Shutter 0 (one step) renders today's frame bit for bit, even after blurred frames: nothing of
// the multi-step geometry stays behind.
TEST(FrameBlur, OneStepIsTheUnblurredFrameBitForBit) {
  Piece& piece = SharedPiece();
  const FastFinger fast = FindFastFinger(piece, false);
  const raytrace::Camera camera = CropCamera(fast.p_W);
  const raytrace::Film before = RenderCrop(piece.builder->Build(fast.t_s), camera, false);
  piece.builder->Build(fast.t_s, MakeFrameShutter(OpenShutter(), fast.t_s, kFps, 3));
  piece.builder->Build(fast.t_s + 1 / kFps, MakeFrameShutter(OpenShutter(), fast.t_s, kFps, 5));
  raytrace::ShutterOptions off;
  const raytrace::Film after = RenderCrop(
      piece.builder->Build(fast.t_s, MakeFrameShutter(off, fast.t_s, kFps, 3)), camera, false);
  ASSERT_EQ(before.beauty.size(), after.beauty.size());
  EXPECT_EQ(std::memcmp(before.beauty.data(), after.beauty.data(),
                        before.beauty.size() * sizeof(before.beauty[0])),
            0);
  EXPECT_EQ(piece.builder->arm_steps(solver::Side::kRight).size(), 1u);
}

// Each step of a blurred frame is what Build gives at that step's time: the skinned vertices,
// pads and keys bit for bit, and what the renderer's rays hit at ray time k / (steps − 1).
TEST(FrameBlur, StepsArePosesAtTheStepTimes) {
  Piece& piece = SharedPiece();
  FrameBuilder& builder = *piece.builder;
  const FastFinger fast = FindFastFinger(piece, false);
  RecordProperty("fast_t_s", std::to_string(fast.t_s));
  RecordProperty("fast_speed_m_per_s", std::to_string(fast.speed_m_per_s));
  // A pad that fast moves several millimetres while a 180° shutter is open.
  ASSERT_GT(fast.speed_m_per_s, 0.3);
  const raytrace::Camera camera = CropCamera(fast.p_W);
  constexpr int kSteps = 5;
  const FrameShutter shutter = MakeFrameShutter(OpenShutter(), fast.t_s, kFps, kSteps);
  const raytrace::Scene& blurred = builder.Build(fast.t_s, shutter);

  // Copy what the blurred Build made before the single-step Builds replace it.
  ASSERT_EQ(builder.step_times().size(), static_cast<size_t>(kSteps));
  const std::vector<double> times = builder.step_times();
  EXPECT_EQ(times[0], shutter.open_s);
  EXPECT_EQ(times[kSteps - 1], shutter.close_s);
  EXPECT_EQ(times[kSteps / 2], fast.t_s);  // the frame's own time is the middle step
  std::array<std::vector<ArmFrame>, 2> steps = {builder.arm_steps(solver::Side::kLeft),
                                                builder.arm_steps(solver::Side::kRight)};
  const std::array<ArmFrame, 2> frame = {builder.arm(solver::Side::kLeft),
                                         builder.arm(solver::Side::kRight)};
  const auto keys = builder.key_depression_steps();
  std::vector<std::vector<std::optional<raytrace::SurfaceHit>>> seen;
  for (int k = 0; k < kSteps; ++k)
    seen.push_back(TraceCentres(blurred, camera, static_cast<float>(k) / (kSteps - 1)));

  int moved = 0;  // pixel centres whose hit changes over the shutter: the test sees motion
  for (size_t i = 0; i < seen[0].size(); ++i) {
    moved += seen[0][i].has_value() != seen.back()[i].has_value() ||
             (seen[0][i] && std::abs(seen[0][i]->t - seen.back()[i]->t) > 1e-4f);
  }
  EXPECT_GT(moved, 5);
  for (int k = 0; k < kSteps; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const raytrace::Scene& single = builder.Build(times[k]);
    for (int a = 0; a < 2; ++a) {
      const ArmFrame& got = steps[a][k];
      const ArmFrame& want = builder.arm(a == 0 ? solver::Side::kLeft : solver::Side::kRight);
      EXPECT_TRUE(got.q == want.q);
      EXPECT_TRUE(SameBits(got.skin_positions, want.skin_positions));
      EXPECT_TRUE(SameBits(got.skin_normals, want.skin_normals));
      EXPECT_TRUE(SameBits(got.sleeve_positions, want.sleeve_positions));
      for (int f = 0; f < solver::kNumFingers; ++f)
        EXPECT_TRUE(got.pads_K[f] == want.pads_K[f]);
      if (k == kSteps / 2) {
        EXPECT_TRUE(SameBits(frame[a].skin_positions, want.skin_positions));
      }
    }
    EXPECT_TRUE(keys[k] == builder.key_depressions());
    // The renderer interpolates the steps as Embree does, so at a step's own ray time a ray
    // meets the single-step geometry (to float rounding of the two intersectors).
    const auto hits = TraceCentres(single, camera, 0.5f);
    int mismatches = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
      const auto& s = seen[k][i];
      mismatches += hits[i].has_value() != s.has_value() ||
                    (s && (hits[i]->object != s->object || std::abs(hits[i]->t - s->t) > 1e-5f ||
                           Length(hits[i]->ns - s->ns) > 1e-3f));
    }
    EXPECT_EQ(mismatches, 0);
  }
}

// The fastest finger's blurred crop differs from the sharp one only where the hand moves. Both
// are rendered with the shutter open, so that their samples are the same (the ray time takes a
// sampler dimension) and a pixel can differ only when its rays meet moving geometry.
TEST(FrameBlur, FastFingerStreaksOnlyWhereItMoves) {
  Piece& piece = SharedPiece();
  FrameBuilder& builder = *piece.builder;
  const FastFinger fast = FindFastFinger(piece, true);
  const raytrace::Camera camera = CropCamera(fast.p_W);
  const raytrace::Film sharp = RenderCrop(builder.Build(fast.t_s), camera, true);
  const raytrace::Film blurred = RenderCrop(
      builder.Build(fast.t_s, MakeFrameShutter(OpenShutter(), fast.t_s, kFps, 3)), camera, true);

  // Where the moving vertices pass: the pixels of every skin and sleeve vertex (of both arms)
  // that moves more than 0.5 mm over the shutter and of its shadow, at the first and last step,
  // grown by the footprint of the pixel filter and the shadows' penumbra (3 px, 11 mm).
  std::vector<char> near(64 * 36, 0);
  float m[16];
  camera.WorldToNdc(m);
  auto pixel_of = [&](const raytrace::Vec3& p) {
    const float w = m[12] * p.x + m[13] * p.y + m[14] * p.z + m[15];
    const float x = (m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3]) / w;
    const float y = (m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7]) / w;
    return std::pair{static_cast<int>(std::floor((x + 1) / 2 * 64)),
                     static_cast<int>(std::floor((1 - y) / 2 * 36))};
  };
  auto mark = [&](const raytrace::Vec3& p) {
    const auto [px, py] = pixel_of(p);
    for (int dy = -3; dy <= 3; ++dy) {
      for (int dx = -3; dx <= 3; ++dx) {
        const int qx = px + dx, qy = py + dy;
        if (qx >= 0 && qx < 64 && qy >= 0 && qy < 36) near[qy * 64 + qx] = 1;
      }
    }
  };
  // A point's shadow from the (small) key light on the plane of the white key tops (y = 0).
  const raytrace::Vec3 light = SharedPiece().light_W;
  auto mark_with_shadow = [&](const raytrace::Vec3& p) {
    mark(p);
    if (p.y > 0 && p.y < light.y) mark(light + (p - light) * (light.y / (light.y - p.y)));
  };
  for (const solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
    const std::vector<ArmFrame>& steps = builder.arm_steps(side);
    for (auto positions : {&ArmFrame::skin_positions, &ArmFrame::sleeve_positions}) {
      const auto &first = steps.front().*positions, &last = steps.back().*positions;
      for (size_t v = 0; v < first.size(); ++v) {
        if (Length(last[v] - first[v]) < 5e-4f) continue;
        mark_with_shadow(first[v]);
        mark_with_shadow(last[v]);
      }
    }
  }
  // And the keys that move over the shutter: all of a key's top tilts about its hinge.
  const auto& keys = builder.key_depression_steps();
  int moving_keys = 0;
  for (const solver::Key& key : solver::DefaultKeyboard().keys()) {
    const int i = key.pitch - solver::kLowestPitch;
    if (keys.front()[i] == keys.back()[i]) continue;
    ++moving_keys;
    std::array<int, 4> box = {64, 36, -1, -1};  // the outline's pixels: x0, y0, x1, y1
    for (const Eigen::Vector2d& c : key.Outline()) {
      const auto [px, py] = pixel_of(raytrace::Vec3(
          static_cast<float>(c.x()), static_cast<float>(key.top_y), static_cast<float>(c.y())));
      box = {std::min(box[0], px), std::min(box[1], py), std::max(box[2], px),
             std::max(box[3], py)};
    }
    for (int y = std::max(0, box[1] - 3); y <= std::min(35, box[3] + 3); ++y) {
      for (int x = std::max(0, box[0] - 3); x <= std::min(63, box[2] + 3); ++x)
        near[y * 64 + x] = 1;
    }
  }
  int near_pixels = 0, changed_near = 0, changed_far = 0;
  for (int i = 0; i < 64 * 36; ++i) {
    near_pixels += near[i];
    const raytrace::Color d = blurred.beauty[i] - sharp.beauty[i];
    const bool changed = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > 0;
    (near[i] ? changed_near : changed_far) += changed;
  }
  RecordProperty("near_pixels", near_pixels);
  RecordProperty("changed_near", changed_near);
  RecordProperty("changed_far", changed_far);
  // The moving part is a part of the crop, it streaks, and nothing else changes. Measured on two
  // versions of the solver's motion: 1166 and 1214 of the 2304 pixels near (708 of the latter
  // changed), 0 changed elsewhere (a few are allowed, for shadows beyond the 3 px margin).
  const int far_pixels = 64 * 36 - near_pixels;
  EXPECT_LT(near_pixels, 64 * 36 * 3 / 4);
  EXPECT_GT(changed_near, 20);
  EXPECT_LE(changed_far, far_pixels / 100);
  RecordProperty("fast_t_s", std::to_string(fast.t_s));
  RecordProperty("moving_keys", moving_keys);
}

}  // namespace
}  // namespace ph::scene
