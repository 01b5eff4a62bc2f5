// Tests of the studio: the softboxes face their aim points with their radiance, none of them
// stands in the view of a preset camera (a softbox's back is black), and the options switch
// the lights and the floor.
#include "scene/studio.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/camera_rig.h"

namespace ph::scene {
namespace {

using raytrace::Transform;
using raytrace::Vec3;

Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

TEST(Studio, SoftboxesShineOnTheirAimPointsAndNotBehind) {
  const StudioOptions options;
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const Transform X_WK = Transform::Translate({0.5f, 0.2f, -1}) * Transform::Rotate({0, 1, 0}, 1);
  raytrace::Scene scene;
  StudioOptions lights_only = options;
  lights_only.floor_enabled = false;
  AddStudio(lights_only, keyboard, X_WK, &scene);
  // Three rectangles, then the environment.
  ASSERT_EQ(scene.lights().size(), 4u);
  EXPECT_TRUE(scene.lights()[3]->IsInfinite());
  const Vec3 centre_K = ToVec3(KeyboardCentre(keyboard));
  int i = 0;
  for (const SoftboxOptions* box : {&options.key, &options.fill, &options.rim}) {
    const raytrace::Light& light = *scene.lights()[i++];
    ASSERT_TRUE(light.IsAnalytic());
    const Vec3 aim_W = X_WK.Point(centre_K + box->aim_m);
    const Vec3 c_W = X_WK.Point(centre_K + box->centre_m);
    const Vec3 to_box = raytrace::Normalize(c_W - aim_W);
    // From the aim point the box's centre is hit, and it sends its radiance back.
    const auto hit = light.Intersect(aim_W, to_box, 1e30f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->t, raytrace::Length(c_W - aim_W), 1e-4f);
    const raytrace::Color L = light.Le(to_box, *hit);
    EXPECT_EQ(L.x, box->radiance.x);
    EXPECT_EQ(L.z, box->radiance.z);
    // From behind it is dark.
    const Vec3 behind = c_W + 0.5f * to_box;
    const auto back = light.Intersect(behind, -to_box, 1e30f);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(raytrace::Luminance(light.Le(-to_box, *back)), 0);
  }
}

TEST(Studio, OptionsSwitchLightsFloorAndEnvironment) {
  StudioOptions options;
  options.rim.enabled = false;
  raytrace::Scene scene;
  AddStudio(options, Transform(), &scene);
  EXPECT_EQ(scene.lights().size(), 3u);
  scene.Commit();
  EXPECT_EQ(scene.TriangleCount(), 12u);  // the floor: one box
  // A ray straight down meets the floor at its height.
  const auto hit = scene.Intersect({{0.6f, 0.5f, 0}, {0, -1, 0}});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->p.y, options.floor_y_m, 1e-5);

  StudioOptions bad;
  bad.environment.map = "no/such/map.exr";
  raytrace::Scene other;
  EXPECT_THROW(AddStudio(bad, Transform(), &other), Error);
  StudioOptions flat;
  flat.key.width_m = 0;
  EXPECT_THROW(AddStudio(flat, Transform(), &other), Error);
}

// A softbox seen by a camera would hide the piano behind its black back: with the default rig,
// no point of any box projects into the image of any preset, for the whole keyboard, a
// typical piece's range and one octave.
TEST(Studio, NoSoftboxInViewOfAPresetCamera) {
  const StudioOptions studio;
  const CameraRigOptions cameras;
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const Vec3 centre_K = ToVec3(KeyboardCentre(keyboard));
  for (CameraPreset preset : {CameraPreset::kOverhead, CameraPreset::kPlayer, CameraPreset::kSide,
                              CameraPreset::kCloseupRight}) {
    for (auto [lo, hi] : {std::pair{21, 108}, {45, 88}, {60, 72}}) {
      const raytrace::Camera camera(
          FrameCamera(preset, cameras, keyboard, Transform(), lo, hi, 16.0 / 9), 1600, 900);
      float m[16];
      camera.WorldToNdc(m);
      for (const SoftboxOptions* box : {&studio.key, &studio.fill, &studio.rim}) {
        const Vec3 c = centre_K + box->centre_m;
        const Vec3 n = raytrace::Normalize(centre_K + box->aim_m - c);
        const Vec3 u = raytrace::Normalize(raytrace::Cross({0, 1, 0}, n));
        const Vec3 v = raytrace::Cross(n, u);
        for (int a = 0; a <= 10; ++a) {
          for (int b = 0; b <= 10; ++b) {
            const Vec3 q =
                c + (a / 10.0f - 0.5f) * box->width_m * u + (b / 10.0f - 0.5f) * box->height_m * v;
            float clip[4];
            for (int r = 0; r < 4; ++r)
              clip[r] = m[4 * r] * q.x + m[4 * r + 1] * q.y + m[4 * r + 2] * q.z + m[4 * r + 3];
            const bool in_view =
                clip[3] > 0 && std::abs(clip[0]) < clip[3] && std::abs(clip[1]) < clip[3];
            EXPECT_FALSE(in_view) << CameraPresetName(preset) << " " << lo << ".." << hi;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace ph::scene
