// Motion blur: a quad moving across the view during the shutter renders with the blur
// profile computed from its motion (the time average of each pixel's coverage).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/error.h"
#include "raytrace/render.h"

namespace ph::raytrace {
namespace {

constexpr int kWidth = 64, kHeight = 4;
constexpr float kDistance = 2, kFovDeg = 30;

// The quad's left and right edges (m, at z = 0) at shutter time t in [0, 1].
using Edges = std::function<std::pair<float, float>(float)>;

// The quad x in [left, right], y in [−1, 1], z = 0, facing the camera at z = 2.
TriangleMesh Quad(float left, float right, int material) {
  TriangleMesh m;
  m.material = material;
  m.positions = {{left, -1, 0}, {right, -1, 0}, {right, 1, 0}, {left, 1, 0}};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// White Lambertian under a distant light of irradiance π along the view: radiance 1, with no
// noise from the light; the background is black. So a pixel is its time-averaged coverage.
void AddLook(Scene* scene, int* material) {
  MaterialParams white;
  white.name = "white";
  white.base_color = Color(1);
  *material = scene->AddMaterial(Material(white));
  scene->AddLight(MakeDistantLight({0, 0, 1}, 0, Color(kPi)));
}

std::vector<float> Row(const Scene& scene, bool blur) {
  RenderOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.spp = 1024;
  o.threads = 2;
  o.path.max_depth = 2;
  o.filter.kind = FilterParams::Kind::kBox;
  o.filter.radius_px = 0.5f;
  o.shutter.enabled = blur;
  CameraParams c;
  c.eye = {0, 0, kDistance};
  c.fov_y_deg = kFovDeg;
  const Film film = Render(scene, Camera(c, kWidth, kHeight), o);
  std::vector<float> row(kWidth);
  for (int x = 0; x < kWidth; ++x)
    row[x] = film.beauty[film.Index(x, kHeight / 2)].y;
  return row;
}

// Pixel x (image coordinates) of world x on the plane z = 0.
float PixelX(float x_m) {
  const float half_width_m =
      kDistance * std::tan(kFovDeg / 2 * kPi / 180) * kWidth / static_cast<float>(kHeight);
  return (x_m / half_width_m + 1) * kWidth / 2;
}

// The expected profile: each pixel's overlap with the quad, averaged over the shutter.
std::vector<float> Expected(const Edges& edges, bool blur) {
  std::vector<double> row(kWidth, 0);
  const int steps = blur ? 20000 : 1;
  for (int i = 0; i < steps; ++i) {
    const auto [l, r] = edges(blur ? (i + 0.5f) / steps : 0.5f);
    const float a = PixelX(l), b = PixelX(r);
    for (int x = 0; x < kWidth; ++x)
      row[x] += std::max(0.0f, std::min(b, x + 1.0f) - std::max(a, static_cast<float>(x)));
  }
  std::vector<float> out(kWidth);
  for (int x = 0; x < kWidth; ++x)
    out[x] = static_cast<float>(row[x] / steps);
  return out;
}

// A blurred pixel is the mean of n = 1024 coverages of 0 or 1: its standard deviation is at
// most 0.5 / √n = 0.016 for independent samples (stratification makes it smaller, not
// reliably: over 24 seeds the worst pixel was 0.036 off), so the bound is 4 of those.
void ExpectProfile(const std::vector<float>& got, const std::vector<float>& want) {
  int blurred = 0;
  for (int x = 0; x < kWidth; ++x) {
    EXPECT_NEAR(got[x], want[x], 4 * 0.5 / 32) << "pixel " << x;
    blurred += want[x] > 0.05f && want[x] < 0.95f;
  }
  EXPECT_GT(blurred, 0);
}

// Moves right by 0.6 m over the first half of the shutter and rests over the second: two
// segments of Embree's multi-segment motion blur, three time steps.
const Edges kMotion = [](float t) {
  const float shift = 0.6f * std::min(1.0f, 2 * t);
  return std::pair{-0.5f + shift, 0.1f + shift};
};

TEST(MotionBlur, DeformingQuadHasTheExpectedProfile) {
  Scene scene;
  int material;
  AddLook(&scene, &material);
  TriangleMesh quad = Quad(-0.5f, 0.1f, material);
  quad.deformable = true;
  const int mesh = scene.AddMesh(quad);
  std::vector<std::vector<Vec3>> steps;
  for (const float t : {0.0f, 0.5f, 1.0f}) {
    const auto [l, r] = kMotion(t);
    steps.push_back(Quad(l, r, material).positions);
  }
  scene.UpdateMesh(mesh, steps, {});
  scene.Commit();
  ExpectProfile(Row(scene, true), Expected(kMotion, true));
  // Without the shutter, the quad is sharp where it is at mid-shutter.
  const auto sharp = Row(scene, false);
  const auto want = Expected(kMotion, false);
  for (int x = 0; x < kWidth; ++x)
    EXPECT_NEAR(sharp[x], want[x], 0.02) << "pixel " << x;
  // Back to one position: static again.
  scene.UpdateMesh(mesh, Quad(-0.5f, 0.1f, material).positions);
  scene.Commit();
  const auto still = Row(scene, true);
  const auto still_want = Expected([](float) { return std::pair{-0.5f, 0.1f}; }, false);
  for (int x = 0; x < kWidth; ++x)
    EXPECT_NEAR(still[x], still_want[x], 0.02) << "pixel " << x;
}

TEST(MotionBlur, MovingInstanceHasTheExpectedProfile) {
  Scene scene;
  int material;
  AddLook(&scene, &material);
  const int proto = scene.AddPrototype(Quad(-0.5f, 0.1f, material));
  const int inst = scene.AddInstance(proto, Transform{});
  std::vector<Transform> steps;
  for (const float t : {0.0f, 0.5f, 1.0f})
    steps.push_back(Transform::Translate({kMotion(t).first + 0.5f, 0, 0}));
  scene.SetInstanceTransform(inst, steps);
  scene.Commit();
  ExpectProfile(Row(scene, true), Expected(kMotion, true));
}

TEST(MotionBlur, BadStepsAreErrors) {
  Scene scene;
  int material;
  AddLook(&scene, &material);
  TriangleMesh quad = Quad(0, 1, material);
  quad.deformable = true;
  const int mesh = scene.AddMesh(quad);
  using Steps = std::vector<std::vector<Vec3>>;
  EXPECT_THROW(scene.UpdateMesh(mesh, Steps{quad.positions}, Steps{}), Error);  // one step
  EXPECT_THROW(scene.UpdateMesh(mesh, Steps{quad.positions, {Vec3(0)}}, Steps{}), Error);
  const int proto = scene.AddPrototype(Quad(0, 1, material));
  const int inst = scene.AddInstance(proto, Transform{});
  EXPECT_THROW(scene.SetInstanceTransform(inst, std::vector<Transform>(200)), Error);
  ShutterOptions s;
  EXPECT_DOUBLE_EQ(s.Open(1.0, 24), 1.0 - 0.25 / 24);  // 180°, centred
  EXPECT_DOUBLE_EQ(s.Close(1.0, 24), 1.0 + 0.25 / 24);
  s.centred = false;
  EXPECT_DOUBLE_EQ(s.Open(1.0, 24), 1.0);
}

}  // namespace
}  // namespace ph::raytrace
