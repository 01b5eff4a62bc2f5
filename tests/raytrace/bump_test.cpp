// Bump mapping: the surface gradient through a triangle's rest-to-world map, the tilt's
// direction on a ramp, flat heights and bump-less renders left bit for bit, thread-count
// determinism, and no NaN from degenerate triangles.
#include "raytrace/bump.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "raytrace/render.h"
#include "raytrace/texture.h"
#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

// h(p_rest) = c0 + k · p_rest + q |p_rest|², in metres, as a texture (x channel).
class QuadraticHeight : public Texture {
 public:
  QuadraticHeight(float c0, const Vec3& k, float q) : c0_(c0), k_(k), q_(q) {}
  Color Eval(const TextureContext& ctx) const override {
    return Color(c0_ + Dot(k_, ctx.p_rest) + q_ * LengthSquared(ctx.p_rest));
  }
  Vec3 Analytic(const Vec3& p) const { return k_ + 2 * q_ * p; }

 private:
  float c0_;
  Vec3 k_;
  float q_;
};

// Bumpy ripples: a height with many small features, for renders.
class Ripples : public Texture {
 public:
  Color Eval(const TextureContext& ctx) const override {
    return Color(4e-3f * std::sin(60 * ctx.p_rest.x) * std::cos(50 * ctx.p_rest.z));
  }
};

void ExpectNear(const Vec3& a, const Vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Bump, CentralDifferenceGradientMatchesTheAnalyticOne) {
  const QuadraticHeight h(1e-4f, {0.02f, -0.03f, 0.01f}, 0.5f);
  for (const Vec3 p : {Vec3(0), Vec3(0.01f, -0.02f, 0.005f), Vec3(-0.05f, 0.03f, 0.02f)}) {
    TextureContext ctx;
    ctx.p_rest = p;
    // A quadratic's central difference is exact up to rounding.
    ExpectNear(h.RestGradient(ctx, 2e-5f), h.Analytic(p), 2e-3f);
  }
}

TEST(Bump, SurfaceGradientIsTheProjectedGradientCarriedThroughTheTriangle) {
  // A triangle in the plane y = 0: rest = world gives the gradient projected onto the plane.
  const Vec3 rest[2] = {{1, 0, 0}, {0, 0, 1}};
  ExpectNear(SurfaceGradient({0.3f, 0.7f, -0.2f}, rest, rest), {0.3f, 0, -0.2f}, 1e-6f);
  // Stretched twice along x in W: the height climbs half as fast per world metre along x.
  const Vec3 stretched[2] = {{2, 0, 0}, {0, 0, 1}};
  ExpectNear(SurfaceGradient({0.3f, 0.7f, -0.2f}, rest, stretched), {0.15f, 0, -0.2f}, 1e-6f);
  // Rotated 90° about z in W (rest x → world y): the gradient turns with it.
  const Vec3 rotated[2] = {{0, 1, 0}, {0, 0, 1}};
  ExpectNear(SurfaceGradient({0.3f, 0.7f, -0.2f}, rest, rotated), {0, 0.3f, -0.2f}, 1e-6f);
  // Sheared edges: G · e_k must equal ∇h · r_k whatever the edges.
  const Vec3 r[2] = {{0.3f, 0.1f, 0.2f}, {-0.1f, 0.4f, 0.05f}};
  const Vec3 e[2] = {{0.5f, 0.2f, -0.1f}, {0.1f, -0.3f, 0.6f}};
  const Vec3 grad(0.8f, -0.4f, 0.25f);
  const Vec3 g = SurfaceGradient(grad, r, e);
  EXPECT_NEAR(Dot(g, e[0]), Dot(grad, r[0]), 1e-5f);
  EXPECT_NEAR(Dot(g, e[1]), Dot(grad, r[1]), 1e-5f);
  EXPECT_NEAR(Dot(g, Cross(e[0], e[1])), 0, 1e-5f);
}

TEST(Bump, DegenerateTrianglesGiveNoNaN) {
  const Vec3 good[2] = {{1, 0, 0}, {0, 0, 1}};
  const Vec3 line[2] = {{1, 0, 0}, {2, 0, 0}};
  const Vec3 point[2] = {Vec3(0), Vec3(0)};
  const Vec3 grad(0.5f, 0.1f, -0.3f);
  for (const Vec3* rest : {good, line, point}) {
    for (const Vec3* world : {good, line, point}) {
      const Vec3 g = SurfaceGradient(grad, rest, world);
      EXPECT_TRUE(IsFinite(g));
      const Vec3 n = BumpNormal({0, 1, 0}, g, {0, 1, 0}, Normalize(Vec3(0.3f, 1, 0)));
      EXPECT_TRUE(IsFinite(n));
      EXPECT_NEAR(Length(n), 1, 1e-5f);
    }
  }
  // A collapsed world triangle leaves the normal as it is.
  EXPECT_EQ(LengthSquared(SurfaceGradient(grad, good, point)), 0);
  EXPECT_EQ(LengthSquared(SurfaceGradient(grad, good, line)), 0);
}

TEST(Bump, TheNormalNeverTurnsAwayFromTheEye) {
  // A steep gradient toward a grazing viewer: the tilt is held back until wo stays above.
  const Vec3 ns(0, 1, 0), wo = Normalize(Vec3(1, 0.08f, 0));
  const Vec3 n = BumpNormal(ns, {3, 0, 0}, ns, wo);
  EXPECT_GE(Dot(n, wo), std::min(Dot(ns, wo), 0.05f));
  EXPECT_GT(n.y, 0);
  EXPECT_LT(n.x, 0);  // still tilted against the ramp, only less
  // Seen from above the same tilt is taken in full.
  const Vec3 full = BumpNormal(ns, {3, 0, 0}, ns, {0, 1, 0});
  ExpectNear(full, Normalize(Vec3(-3, 1, 0)), 1e-6f);
}

// A 1 m floor at y = 0 with rest positions `rest_scale` times its world positions.
std::unique_ptr<Scene> FloorScene(std::shared_ptr<const Texture> bump, bool rest,
                                  float rest_scale = 1) {
  auto owned = std::make_unique<Scene>();
  Scene& scene = *owned;
  MaterialParams p;
  p.name = "bumped";
  p.bump = std::move(bump);
  TriangleMesh floor = testing::MakeFloor(1, 0, scene.AddMaterial(Material(p)));
  if (rest) {
    for (const Vec3& v : floor.positions)
      floor.rest_positions.push_back(rest_scale * v);
  }
  scene.AddMesh(std::move(floor));
  scene.Commit();
  return owned;
}

TEST(Bump, ARampTiltsTheNormalAgainstIt) {
  // h = k x: the surface rises toward +x, so its normal leans toward −x: (−k, 1, 0) / √(1 + k²).
  const float k = 0.2f;
  const auto owned = FloorScene(std::make_shared<QuadraticHeight>(0, Vec3(k, 0, 0), 0), true);
  const Scene& scene = *owned;
  const Ray ray{{0.1f, 2, 0.05f}, {0, -1, 0}};
  auto hit = scene.Intersect(ray);
  ASSERT_TRUE(hit && hit->has_rest);
  ExpectNear(hit->p_rest, hit->p, 1e-6f);
  ApplyBump(scene, scene.material(hit->material), -ray.d, &*hit);
  // Within the central difference's rounding (k x in floats over a 4e-5 m step).
  ExpectNear(hit->ns, Vec3(-k, 1, 0) / std::sqrt(1 + k * k), 1e-4f);
  // Rest positions at half the world's size: the same height climbs half as fast in W.
  const auto half_owned =
      FloorScene(std::make_shared<QuadraticHeight>(0, Vec3(k, 0, 0), 0), true, 0.5f);
  const Scene& half = *half_owned;
  auto h2 = half.Intersect(ray);
  ASSERT_TRUE(h2);
  ApplyBump(half, half.material(h2->material), -ray.d, &*h2);
  ExpectNear(h2->ns, Vec3(-k / 2, 1, 0) / std::sqrt(1 + k * k / 4), 1e-4f);
}

// Scene::Edges recomputes the hit triangle's edges: in the rest frame and in W, through an
// instance's transform too.
TEST(Bump, EdgesAreTheHitTrianglesInTheRestFrameAndInTheWorld) {
  const auto owned = FloorScene(std::make_shared<Ripples>(), true, 2);
  const Ray ray{{0.1f, 2, 0.05f}, {0, -1, 0}};
  const auto hit = owned->Intersect(ray);
  ASSERT_TRUE(hit && hit->has_rest);
  const HitEdges e = owned->Edges(*hit);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(LengthSquared(e.edge[k]), 0.01f);
    EXPECT_EQ(e.edge[k].y, 0);  // in the floor's plane
    // Doubling is exact in floats.
    EXPECT_EQ(e.rest_edge[k].x, 2 * e.edge[k].x);
    EXPECT_EQ(e.rest_edge[k].z, 2 * e.edge[k].z);
  }
  // The same floor as a prototype, drawn three times its size: world edges triple, rest
  // edges stay.
  Scene scene;
  MaterialParams p;
  p.name = "bumped";
  p.bump = std::make_shared<Ripples>();
  TriangleMesh floor = testing::MakeFloor(1, 0, scene.AddMaterial(Material(p)));
  floor.rest_positions = floor.positions;
  scene.AddInstance(scene.AddPrototype(floor), Transform::Scale({3, 3, 3}));
  scene.Commit();
  const auto seen = scene.Intersect({{0.3f, 2, 0.15f}, {0, -1, 0}});
  ASSERT_TRUE(seen && seen->has_rest);
  const HitEdges f = scene.Edges(*seen);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(LengthSquared(f.rest_edge[k]), 0.01f);
    EXPECT_NEAR(f.edge[k].x, 3 * f.rest_edge[k].x, 1e-6f);
    EXPECT_NEAR(f.edge[k].z, 3 * f.rest_edge[k].z, 1e-6f);
  }
}

TEST(Bump, AFlatHeightOrNoRestPositionsLeaveTheNormalExactly) {
  const Ray ray{{0.1f, 2, 0.05f}, {0.1f, -1, 0.2f}};
  const Vec3 wo = -Normalize(ray.d);
  for (const bool rest : {true, false}) {
    const auto flat = FloorScene(MakeConstantTexture(Color(3e-4f)), rest);
    const auto ramp = FloorScene(std::make_shared<QuadraticHeight>(0, Vec3(1, 0, 0), 0), rest);
    for (const Scene* s : {flat.get(), ramp.get()}) {
      auto hit = s->Intersect(Ray{ray.o, Normalize(ray.d)});
      ASSERT_TRUE(hit);
      const Vec3 before = hit->ns;
      ApplyBump(*s, s->material(hit->material), wo, &*hit);
      if (s == ramp.get() && rest) {
        EXPECT_LT(hit->ns.x, -0.1f);
      } else {
        EXPECT_EQ(std::memcmp(&before, &hit->ns, sizeof(Vec3)), 0);
      }
    }
  }
}

// Two spheres, one skin and one diffuse, on a floor under a softbox: every lobe and the walk.
Film Spheres(std::shared_ptr<const Texture> bump, bool rest, int threads) {
  Scene scene;
  MaterialParams skin = Skin(Color(0.63f, 0.38f, 0.24f));
  skin.bump = bump;
  MaterialParams grey;
  grey.name = "grey";
  grey.bump = bump;
  const int skin_id = scene.AddMaterial(Material(skin));
  const int grey_id = scene.AddMaterial(Material(grey));
  for (auto [center, m] :
       {std::pair{Vec3(-0.55f, 0.5f, 0), skin_id}, {Vec3(0.55f, 0.5f, 0), grey_id}}) {
    TriangleMesh s = testing::MakeSphere(center, 0.5f, 48, 24, m);
    if (rest) s.rest_positions = s.positions;
    scene.AddMesh(std::move(s));
  }
  scene.AddMesh(testing::MakeFloor(6, 0, grey_id));
  scene.AddLight(MakeRectLight({-0.5f, 3, 0.5f}, {1, 0, 0}, {0, 0, 1}, Color(8)));
  scene.AddLight(MakeUniformEnvironment(Color(0.2f)));
  scene.Commit();
  RenderOptions o;
  o.width = 32;
  o.height = 20;
  o.spp = 4;
  o.threads = threads;
  o.tile_px = 8;
  CameraParams c;
  c.eye = {0, 1.2f, 3.5f};
  c.look_at = {0, 0.4f, 0};
  c.fov_y_deg = 30;
  return Render(scene, Camera(c, o.width, o.height), o);
}

bool SameBytes(const Film& a, const Film& b) {
  return a.beauty.size() == b.beauty.size() &&
         std::memcmp(a.beauty.data(), b.beauty.data(), a.beauty.size() * sizeof(Color)) == 0 &&
         std::memcmp(a.normal.data(), b.normal.data(), a.normal.size() * sizeof(Color)) == 0;
}

TEST(Bump, WithoutABumpTheRenderIsBitForBitTheSame) {
  const Film plain = Spheres(nullptr, false, 2);
  // Rest positions alone, a flat height, or a bump on meshes without rest positions change
  // nothing.
  EXPECT_TRUE(SameBytes(plain, Spheres(nullptr, true, 2)));
  EXPECT_TRUE(SameBytes(plain, Spheres(MakeConstantTexture(Color(1e-3f)), true, 2)));
  EXPECT_TRUE(SameBytes(plain, Spheres(std::make_shared<Ripples>(), false, 2)));
  // A real bump does change the picture and its normal AOV.
  const Film bumped = Spheres(std::make_shared<Ripples>(), true, 2);
  EXPECT_FALSE(SameBytes(plain, bumped));
  double moved = 0;
  for (size_t i = 0; i < plain.normal.size(); ++i)
    moved += Length(plain.normal[i] - bumped.normal[i]);
  EXPECT_GT(moved / plain.normal.size(), 0.01);
  for (const Color& c : bumped.beauty)
    ASSERT_TRUE(IsFinite(c));
}

TEST(Bump, SameBytesAtOneAndTwoThreads) {
  const auto bump = std::make_shared<Ripples>();
  EXPECT_TRUE(SameBytes(Spheres(bump, true, 1), Spheres(bump, true, 2)));
}

}  // namespace
}  // namespace ph::raytrace
