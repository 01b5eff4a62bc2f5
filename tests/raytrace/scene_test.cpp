// Scenes on Embree: hits and normals, instances, refitting deforming meshes, robust ray
// offsets, Embree errors as ph::Error.
#include "raytrace/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"
#include "raytrace/camera.h"
#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

using testing::MakeBox;
using testing::MakeFloor;

int Diffuse(Scene* scene) {
  MaterialParams p;
  p.name = "grey";
  return scene->AddMaterial(Material(p));
}

TEST(Scene, RayHitsAMeshWithItsNormalAndUv) {
  Scene scene;
  scene.AddMesh(MakeFloor(2, 0.5f, Diffuse(&scene)));
  scene.Commit();
  const auto hit = scene.Intersect(Ray{{0.5f, 3, 0.5f}, {0, -1, 0}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.5f, 1e-5);
  EXPECT_NEAR(hit->p.y, 0.5f, 1e-6);
  EXPECT_NEAR(hit->ng.y, 1, 1e-6);
  EXPECT_NEAR(hit->ns.y, 1, 1e-6);
  EXPECT_NEAR(hit->uv.x, 0.75f, 1e-5);
  EXPECT_NEAR(hit->uv.y, 0.75f, 1e-5);
  EXPECT_FALSE(scene.Intersect(Ray{{0.5f, 3, 0.5f}, {0, 1, 0}}));
  EXPECT_TRUE(scene.Occluded(Ray{{0, 3, 0}, {0, -1, 0}, 10}));
  EXPECT_FALSE(scene.Occluded(Ray{{0, 3, 0}, {0, -1, 0}, 2}));
}

TEST(Scene, InstancesPlaceOnePrototypeManyTimes) {
  Scene scene;
  const int proto =
      scene.AddPrototype(MakeBox({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, Diffuse(&scene)));
  // Two keys: one moved 3 m along x, one rotated 90° and scaled 2× then moved along −x.
  scene.AddInstance(proto, Transform::Translate({3, 0, 0}));
  const int second = scene.AddInstance(proto, Transform::Translate({-3, 0, 0}) *
                                                  Transform::Rotate({0, 1, 0}, kPi / 2) *
                                                  Transform::Scale({2, 1, 1}));
  scene.Commit();
  EXPECT_EQ(scene.TriangleCount(), 24u);
  const auto a = scene.Intersect(Ray{{3, 5, 0}, {0, -1, 0}});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->t, 4.5f, 1e-5);
  EXPECT_NEAR(a->ng.y, 1, 1e-5);
  // The scaled x axis now lies along −z: the box is 2 m deep in z, 1 m in x.
  const auto b = scene.Intersect(Ray{{-3, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->t, 4, 1e-5);
  EXPECT_NEAR(b->ng.z, 1, 1e-5);
  EXPECT_NE(a->object, b->object);
  const auto side = scene.Intersect(Ray{{-6, 0, 0}, {1, 0, 0}});
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->t, 2.5f, 1e-5);
  // Moving an instance moves its hits.
  scene.SetInstanceTransform(second, Transform::Translate({-3, 1, 0}));
  scene.Commit();
  const auto moved = scene.Intersect(Ray{{-3, 5, 0}, {0, -1, 0}});
  ASSERT_TRUE(moved);
  EXPECT_NEAR(moved->t, 3.5f, 1e-5);
}

TEST(Scene, DeformingMeshIsRefitted) {
  Scene scene;
  TriangleMesh floor = MakeFloor(2, 0, Diffuse(&scene));
  floor.deformable = true;
  std::vector<Vec3> raised = floor.positions;
  const int id = scene.AddMesh(std::move(floor));
  scene.Commit();
  EXPECT_NEAR(scene.Intersect(Ray{{0, 3, 0}, {0, -1, 0}})->t, 3, 1e-5);
  for (Vec3& p : raised)
    p.y += 1;
  scene.UpdateMesh(id, raised);
  scene.Commit();
  EXPECT_NEAR(scene.Intersect(Ray{{0, 3, 0}, {0, -1, 0}})->t, 2, 1e-5);
  EXPECT_THROW(scene.UpdateMesh(id, {}), Error);
}

TEST(Scene, BadMeshesAreErrors) {
  Scene scene;
  const int m = Diffuse(&scene);
  TriangleMesh bad = MakeFloor(1, 0, m);
  bad.indices.push_back(0);
  EXPECT_THROW(scene.AddMesh(bad), Error);
  bad = MakeFloor(1, 0, m);
  bad.indices[2] = 99;
  EXPECT_THROW(scene.AddMesh(bad), Error);
  bad = MakeFloor(1, 0, m + 1);
  EXPECT_THROW(scene.AddMesh(bad), Error);
  EXPECT_THROW(scene.AddInstance(0, Transform{}), Error);
}

TEST(EmbreeDevice, ErrorsBecomePhErrors) {
  // A device Embree refuses to create.
  DeviceOptions bad;
  bad.max_isa = "avx2,threads=many";
  EXPECT_THROW(EmbreeDevice device(bad), Error);
  // An operation Embree reports through its error callback: a transform on a triangle mesh.
  const EmbreeDevice device;
  EmbreeScene bvh(device);
  const uint32_t g =
      bvh.AddTriangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}, BuildQuality::kMedium);
  try {
    bvh.SetInstanceTransform(g, Transform{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not supported"), std::string::npos) << e.what();
  }
  // The error was taken: the device works on.
  EXPECT_NO_THROW(bvh.Commit());
}

// Rays leaving a surface never hit it again, and rays into it never pass through, at any
// scale: thin sheets 1 mm apart at 1 km from the origin.
TEST(RayOffset, NoSelfIntersectionAndNoLeaks) {
  Scene scene;
  const int m = Diffuse(&scene);
  for (float y : {0.0f, 0.001f}) {
    TriangleMesh sheet = MakeFloor(10, y, m);
    for (Vec3& p : sheet.positions)
      p += Vec3(1000, 0, 1000);
    scene.AddMesh(sheet);
  }
  scene.Commit();
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uni(-4, 4);
  int self_hits = 0, leaks = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 o(1000 + uni(rng) / 2, 5, 1000 + uni(rng) / 2);
    const Vec3 d = Normalize(Vec3(uni(rng) * 0.05f, -1, uni(rng) * 0.05f));
    const auto top = scene.Intersect(Ray{o, d});
    ASSERT_TRUE(top);
    // Reflect upward from the top sheet: nothing above.
    const Vec3 up = Normalize(Vec3(d.x, -d.y, d.z));
    if (scene.Intersect(Ray{OffsetRayOrigin(top->p, top->ng, up), up})) ++self_hits;
    // Continue downward from the top sheet: must hit the lower sheet, 1 mm below.
    const auto below = scene.Intersect(Ray{OffsetRayOrigin(top->p, top->ng, d), d});
    if (!below || below->p.y > 0.0005f) ++leaks;
  }
  EXPECT_EQ(self_hits, 0);
  EXPECT_EQ(leaks, 0);
}

TEST(Camera, CentreRayLooksAtTheTargetAndThinLensFocuses) {
  CameraParams p;
  p.eye = {1, 2, 3};
  p.look_at = {1, 2, 0};
  const Camera pinhole(p, 64, 32);
  const Ray r = pinhole.GenerateRay({32, 16}, {0.5f, 0.5f});
  EXPECT_NEAR(r.d.z, -1, 1e-6);
  EXPECT_NEAR(pinhole.ViewDepth({5, 5, -1}), 4, 1e-5);
  // Top-left pixel looks up and left: vertical half-angle is fov/2.
  const Ray corner = pinhole.GenerateRay({32, 0}, {0.5f, 0.5f});
  EXPECT_NEAR(std::atan2(corner.d.y, -corner.d.z), 20 * kPi / 180, 1e-5);
  p.aperture_radius_m = 0.05f;
  p.focus_distance_m = 2;
  const Camera lens(p, 64, 32);
  const Ray a = lens.GenerateRay({10, 7}, {0.1f, 0.2f}),
            b = lens.GenerateRay({10, 7}, {0.9f, 0.6f});
  EXPECT_GT(Length(a.o - b.o), 0.01f);
  // Both rays reach the plane z = 1 (2 m in front) at the same point.
  const Vec3 pa = a.o + a.d * ((1 - a.o.z) / a.d.z), pb = b.o + b.d * ((1 - b.o.z) / b.d.z);
  EXPECT_LT(Length(pa - pb), 1e-5f);
  p.fov_y_deg = 0;
  EXPECT_THROW(Camera(p, 4, 4), Error);
}

// The benchmark's incoherent rays (testing::DiffuseRays) are what they say: each starts on a
// surface the camera sees (the camera's ray towards it stops there), leaves it on the camera's
// side, and is cosine-distributed about its normal: E[cos θ] = 2/3, E[cos² θ] = 1/2.
TEST(DiffuseRays, StartOnVisibleSurfacesCosineDistributed) {
  Scene scene;
  testing::LoadCornellBox(&scene);
  scene.Commit();
  const CameraParams params = testing::CornellCamera();
  const Camera camera(params, 64, 64);
  constexpr int kRays = 20000;
  const std::vector<RawRay> rays = testing::DiffuseRays(scene, camera, kRays, 3);
  ASSERT_EQ(rays.size(), static_cast<size_t>(kRays));
  EXPECT_EQ(testing::DiffuseRays(scene, camera, 100, 3)[99].dir.x, rays[99].dir.x);
  double sum_cos = 0, sum_cos2 = 0;
  int counted = 0, other_wall = 0;
  for (const RawRay& r : rays) {
    EXPECT_NEAR(Length(r.dir), 1, 1e-5);
    const Vec3 to = r.org - params.eye;
    const auto hit = scene.Intersect(Ray{params.eye, Normalize(to)});
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, Length(to), 1e-3);
    const Vec3 n = Dot(hit->ng, to) < 0 ? hit->ng : -hit->ng;
    const double c = Dot(r.dir, n);
    // In a corner the ray from the eye may find the other wall, within the origin's offset.
    if (c < 0) {
      ++other_wall;
      continue;
    }
    ++counted;
    sum_cos += c;
    sum_cos2 += c * c;
  }
  EXPECT_LT(other_wall, kRays / 1000);
  // Var cos θ = 1/2 − 4/9 = 1/18, Var cos² θ = 1/3 − 1/4 = 1/12: five standard errors.
  EXPECT_NEAR(sum_cos / counted, 2.0 / 3, 5 * std::sqrt(1.0 / 18 / counted));
  EXPECT_NEAR(sum_cos2 / counted, 0.5, 5 * std::sqrt(1.0 / 12 / counted));
}

// A camera that sees no geometry has no diffuse rays to give: an error, not a hang.
TEST(DiffuseRays, ACameraSeeingNothingIsAnError) {
  Scene scene;
  testing::LoadCornellBox(&scene);
  scene.Commit();
  CameraParams away = testing::CornellCamera();
  away.look_at = away.eye + (away.eye - away.look_at);
  EXPECT_THROW(testing::DiffuseRays(scene, Camera(away, 8, 8), 10, 1), Error);
}

}  // namespace
}  // namespace ph::raytrace
