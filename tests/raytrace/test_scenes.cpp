// Builders for the raytrace test scenes.
#include "tests/raytrace/test_scenes.h"

#include <chrono>
#include <ctime>
#include <random>
#include <thread>

#include "core/error.h"
#include "raytrace/bsdf.h"
#include "raytrace/obj_loader.h"
#include "tests/test_util.h"

namespace ph::raytrace::testing {

TriangleMesh MakeSphere(const Vec3& center, float radius, int nu, int nv, int material) {
  TriangleMesh m;
  m.material = material;
  for (int i = 0; i <= nv; ++i) {
    const float th = kPi * i / nv;
    for (int j = 0; j <= nu; ++j) {
      const float ph = 2 * kPi * j / nu;
      const Vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(center + radius * n);
      m.normals.push_back(n);
      m.uvs.push_back({static_cast<float>(j) / nu, 1 - static_cast<float>(i) / nv});
    }
  }
  auto v = [&](int i, int j) { return static_cast<uint32_t>(i * (nu + 1) + j); };
  for (int i = 0; i < nv; ++i) {
    for (int j = 0; j < nu; ++j) {
      // Counter-clockwise seen from outside.
      if (i != 0) m.indices.insert(m.indices.end(), {v(i, j), v(i, j + 1), v(i + 1, j)});
      if (i != nv - 1) {
        m.indices.insert(m.indices.end(), {v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)});
      }
    }
  }
  return m;
}

TriangleMesh MakeBox(const Vec3& lo, const Vec3& hi, int material) {
  TriangleMesh m;
  m.material = material;
  for (int i = 0; i < 8; ++i) {
    m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  }
  // Two triangles a face, wound so the normals point outwards.
  m.indices = {0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4,
               2, 6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6};
  return m;
}

TriangleMesh MakeFloor(float size, float height, int material) {
  TriangleMesh m;
  m.material = material;
  const float s = size / 2;
  m.positions = {{-s, height, -s}, {s, height, -s}, {s, height, s}, {-s, height, s}};
  m.normals.assign(4, Vec3(0, 1, 0));
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  return m;
}

void LoadCornellBox(Scene* scene) {
  const auto path = ph::testing::SourceDir() / "tests/raytrace/data/cornell_box.obj";
  AddToScene(LoadObj(path.string()), scene);
}

CameraParams CornellCamera() {
  CameraParams c;
  c.eye = {0.5f, 0.5f, 1.4f};
  c.look_at = {0.5f, 0.5f, 0};
  c.fov_y_deg = 42;
  return c;
}

void BuildMaterialSpheres(Scene* scene) {
  const int wood = scene->AddMaterial(Material(Wood(Vec3(0, -0.3f, 0))));
  scene->AddMesh(MakeFloor(6, 0, wood));
  MaterialParams gold;
  gold.name = "gold";
  gold.kind = MaterialKind::kConductor;
  gold.roughness = 0.3f;
  MaterialParams glass;
  glass.name = "glass";
  glass.kind = MaterialKind::kDielectric;
  glass.roughness = 0;
  MaterialParams frosted = glass;
  frosted.roughness = 0.3f;
  MaterialParams sheet;
  sheet.name = "sheet";
  sheet.kind = MaterialKind::kThinDielectric;
  const MaterialParams kinds[] = {gold,
                                  glass,
                                  frosted,
                                  PianoLacquer(),
                                  IvoryKey(),
                                  EbonyKey(),
                                  GlossyPlastic({0.7f, 0.1f, 0.1f}),
                                  Skin({0.75f, 0.5f, 0.4f})};
  int i = 0;
  for (const MaterialParams& p : kinds) {
    const int id = scene->AddMaterial(Material(p));
    const float x = -1.05f + 0.7f * (i % 4), z = -0.4f + 0.8f * (i / 4);
    scene->AddMesh(MakeSphere({x, 0.3f, z}, 0.3f, 32, 16, id));
    ++i;
  }
  scene->AddLight(MakeRectLight({-1, 2.5f, 1}, {2, 0, 0}, {0, 0, -1.2f}, Color(6, 6, 5.5f)));
  scene->AddLight(MakeDiscLight({2.5f, 1.5f, 2}, Vec3(-1, -0.4f, -0.8f), 0.3f, Color(20)));
  scene->AddLight(
      MakeGradientEnvironment({0.2f, 0.25f, 0.4f}, {0.5f, 0.5f, 0.5f}, {0.1f, 0.09f, 0.08f}));
  scene->AddLight(MakeDistantLight({0.4f, 1, 0.3f}, 0.03f, Color(0.8f, 0.7f, 0.5f)));
}

CameraParams MaterialSpheresCamera() {
  CameraParams c;
  c.eye = {0, 1.6f, 3.2f};
  c.look_at = {0, 0.25f, 0};
  c.fov_y_deg = 36;
  c.aperture_radius_m = 0.01f;
  return c;
}

void BuildDenoiseScene(Scene* scene) {
  MaterialParams floor;
  floor.name = "textured floor";
  floor.base = MakeNoiseTexture({0.15f, 0.35f, 0.5f}, {0.75f, 0.7f, 0.6f}, 6, 4);
  scene->AddMesh(MakeFloor(8, 0, scene->AddMaterial(Material(floor))));
  MaterialParams white;
  white.name = "white";
  scene->AddMesh(MakeSphere({-0.7f, 0.35f, 0}, 0.35f, 64, 32, scene->AddMaterial(Material(white))));
  const int glossy = scene->AddMaterial(Material(GlossyPlastic({0.6f, 0.08f, 0.05f})));
  scene->AddMesh(MakeSphere({0.05f, 0.4f, -0.2f}, 0.4f, 64, 32, glossy));
  const int skin = scene->AddMaterial(Material(Skin({0.75f, 0.5f, 0.4f})));
  scene->AddMesh(MakeSphere({0.75f, 0.25f, 0.3f}, 0.25f, 64, 32, skin));
  scene->AddLight(MakeRectLight({-1.2f, 2.2f, 0.4f}, {0.8f, 0, 0}, {0, 0, 0.6f}, Color(12)));
  scene->AddLight(
      MakeGradientEnvironment({0.1f, 0.12f, 0.2f}, {0.2f, 0.2f, 0.2f}, {0.05f, 0.045f, 0.04f}));
}

CameraParams DenoiseSceneCamera() {
  CameraParams c;
  c.eye = {0, 1.2f, 2.6f};
  c.look_at = {0, 0.3f, 0};
  c.fov_y_deg = 38;
  return c;
}

std::vector<RawRay> DiffuseRays(const Scene& scene, const Camera& camera, size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(0, 1);
  std::vector<RawRay> rays;
  rays.reserve(n);
  // A camera that sees nothing would loop for ever: give up after this many misses in a row.
  constexpr int kMaxMisses = 1000;
  int misses = 0;
  while (rays.size() < n) {
    const Ray primary = camera.GenerateRay({uni(rng) * static_cast<float>(camera.width()),
                                            uni(rng) * static_cast<float>(camera.height())},
                                           {0.5f, 0.5f});
    const std::optional<SurfaceHit> hit = scene.Intersect(primary);
    if (!hit) {
      if (++misses > kMaxMisses) throw Error("DiffuseRays: the camera sees no geometry");
      continue;
    }
    misses = 0;
    const Vec3 n_facing = Dot(hit->ng, primary.d) < 0 ? hit->ng : -hit->ng;
    const Vec3 d = Frame::FromZ(n_facing).ToWorld(SampleCosineHemisphere({uni(rng), uni(rng)}));
    rays.push_back({OffsetRayOrigin(hit->p, hit->ng, d), d});
  }
  return rays;
}

double CpuSeconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double RawRayRate(const Scene& scene, const std::vector<RawRay>& rays, int threads, int repeats,
                  double* per_cpu_s) {
  const double cpu0 = CpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int k = 0; k < repeats; ++k)
        scene.bvh().IntersectRaw(rays);
    });
  }
  for (std::thread& th : pool)
    th.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double total = static_cast<double>(rays.size()) * repeats * threads;
  if (per_cpu_s) *per_cpu_s = total / (CpuSeconds() - cpu0);
  return total / s;
}

}  // namespace ph::raytrace::testing
