// Whole renders with known answers: white furnaces, analytic lighting, 1-pixel radiance and
// byte-exact determinism across runs and thread counts.
#include "raytrace/render.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "raytrace/microfacet.h"
#include "raytrace/sampler.h"
#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

using testing::MakeFloor;
using testing::MakeSphere;

struct Mean {
  double mean = 0, stderr_ = 0;
};

// Mean and standard error of one channel over the film's pixels (independent estimates).
Mean PixelMean(const Film& film, int channel) {
  double s = 0, s2 = 0;
  const size_t n = film.beauty.size();
  for (const Color& c : film.beauty) {
    s += c[channel];
    s2 += static_cast<double>(c[channel]) * c[channel];
  }
  const double m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / (n - 1))};
}

CameraParams LookingAtOrigin(float distance, float fov_deg) {
  CameraParams c;
  c.eye = {0, 0, distance};
  c.look_at = {0, 0, 0};
  c.fov_y_deg = fov_deg;
  return c;
}

RenderOptions Small(int size, int spp) {
  RenderOptions o;
  o.width = o.height = size;
  o.spp = spp;
  o.threads = 2;
  o.path.max_depth = 64;
  return o;
}

// A sphere filling the view inside a uniform environment of radiance 0.5: a white diffuse
// or a lossless (smooth) dielectric sphere returns exactly the environment's radiance.
void Furnace(const MaterialParams& p, std::unique_ptr<Light> env, float expected) {
  Scene scene;
  const int m = scene.AddMaterial(Material(p));
  TriangleMesh sphere = MakeSphere({0, 0, 0}, 1, 96, 48, m);
  scene.AddMesh(std::move(sphere));
  scene.AddLight(std::move(env));
  scene.Commit();
  const Camera camera(LookingAtOrigin(3, 25), 12, 12);
  RenderStats stats;
  const Film film = Render(scene, camera, Small(12, 64), &stats);
  EXPECT_EQ(stats.non_finite, 0u);
  for (int c = 0; c < 3; ++c) {
    const Mean mean = PixelMean(film, c);
    EXPECT_NEAR(mean.mean, expected, 4 * mean.stderr_ + 2e-3) << p.name << " channel " << c;
  }
}

TEST(Furnace, WhiteDiffuseSphereReturnsTheEnvironment) {
  MaterialParams white;
  white.name = "white";
  white.base_color = Color(1);
  Furnace(white, MakeUniformEnvironment(Color(0.5f)), 0.5f);
}

TEST(Furnace, LosslessDielectricSphereReturnsTheEnvironment) {
  MaterialParams glass;
  glass.name = "glass";
  glass.kind = MaterialKind::kDielectric;
  glass.roughness = 0;
  Furnace(glass, MakeUniformEnvironment(Color(0.5f)), 0.5f);
}

TEST(Furnace, WhiteSubsurfaceSphereReturnsTheEnvironment) {
  // A smooth surface over a medium that scatters and never absorbs: what the surface does not
  // reflect, the walk brings back out (a mean free path of a quarter of the radius).
  MaterialParams skin = MeasuredSkin();
  skin.name = "white skin";
  skin.roughness = 0;
  skin.subsurface.sigma_a = Color(0);
  skin.subsurface.sigma_s = Color(4);
  skin.subsurface.g = 0.5f;
  Furnace(skin, MakeUniformEnvironment(Color(0.5f)), 0.5f);
}

TEST(Furnace, ImportanceSampledMapOfConstantRadiance) {
  // The tabulated environment path (sampling by the 2-D distribution) on a constant map.
  MaterialParams white;
  white.name = "white";
  white.base_color = Color(1);
  Furnace(white, MakeEnvironmentMap(16, 8, std::vector<Color>(128, Color(0.5f))), 0.5f);
}

TEST(Analytic, DiffusePlaneUnderADistantLight) {
  // L = ρ E cos θ / π for a Lambertian plane lit by irradiance E from angle θ; a cone light
  // not cut by the horizon gives exactly E cos θ as well.
  for (float half_angle : {0.0f, 0.1f}) {
    Scene scene;
    MaterialParams grey;
    grey.name = "grey";
    grey.base_color = Color(0.5f);
    scene.AddMesh(MakeFloor(100, 0, scene.AddMaterial(Material(grey))));
    const float theta = 0.6f;
    scene.AddLight(
        MakeDistantLight({std::sin(theta), std::cos(theta), 0}, half_angle, Color(3, 2, 1)));
    scene.Commit();
    CameraParams cp;
    cp.eye = {0, 2, 0.01f};
    cp.look_at = {0, 0, 0};
    const Camera camera(cp, 8, 8);
    RenderOptions o = Small(8, 16);
    o.path.max_depth = 2;
    const Film film = Render(scene, camera, o);
    const float e[3] = {3, 2, 1};
    for (int c = 0; c < 3; ++c) {
      const Mean m = PixelMean(film, c);
      const double expected = 0.5 * e[c] * std::cos(theta) / kPi;
      EXPECT_NEAR(m.mean, expected, 4 * m.stderr_ + 1e-4 * expected) << half_angle;
    }
  }
}

// The visibility AOV of a grey floor under a distant cone light straight above (half-angle
// 0.1 rad), seen from 0.5 m above the point (x, 0, 0) through a 1° field of view, with a
// slab at height 1 m over x < 0 when `blocked`.
Film FloorVisibility(bool blocked, float x) {
  Scene scene;
  MaterialParams grey;
  grey.name = "grey";
  grey.base_color = Color(0.5f);
  const int m = scene.AddMaterial(Material(grey));
  scene.AddMesh(MakeFloor(100, 0, m));
  if (blocked) scene.AddMesh(testing::MakeBox({-50, 1, -50}, {0, 1.01f, 50}, m));
  scene.AddLight(MakeDistantLight({0, 1, 0}, 0.1f, Color(1)));
  scene.Commit();
  CameraParams cp;
  cp.eye = {x, 0.5f, 1e-3f};
  cp.look_at = {x, 0, 0};
  cp.fov_y_deg = 1;
  RenderOptions o = Small(4, 256);
  o.path.max_depth = 2;
  RenderStats stats;
  const Film film = Render(scene, Camera(cp, 4, 4), o, &stats);
  EXPECT_EQ(stats.non_finite, 0u);
  return film;
}

double MeanVisibility(const Film& film) {
  double s = 0;
  for (const float v : film.visibility) {
    EXPECT_TRUE(v >= 0 && v <= 1) << v;
    s += v;
  }
  return s / film.visibility.size();
}

TEST(Visibility, OneOnAnUnshadowedPlane) {
  const Film film = FloorVisibility(false, 0);
  for (const float v : film.visibility)
    EXPECT_EQ(v, 1);
}

TEST(Visibility, TheFractionOfTheLightsConeAHalfPlaneLeaves) {
  // A point at distance d beside the slab's edge, 1 m below it, sees the directions of the
  // cone (uniform in solid angle) with tan θ cos φ > −d unblocked: all of them at d ≥ tan
  // 0.1, half at d = 0. The view spans ±4 mm about the point, where the fraction is linear.
  auto expected = [](double d) {
    // ∫ over the cone of [tan θ cos φ > −d] dω / ∫ dω, by the midpoint rule in cos θ and φ.
    constexpr int kN = 2000;
    const double cos_max = std::cos(0.1);
    int seen = 0;
    for (int i = 0; i < kN; ++i) {
      const double c = 1 - (i + 0.5) / kN * (1 - cos_max);
      const double t = std::sqrt(1 - c * c) / c;
      for (int j = 0; j < kN; ++j)
        seen += t * std::cos(2 * kPi * (j + 0.5) / kN) > -d;
    }
    return static_cast<double>(seen) / (static_cast<double>(kN) * kN);
  };
  EXPECT_NEAR(expected(0), 0.5, 1e-3);
  for (const float x : {0.0f, 0.03f, 0.06f, -0.03f}) {
    const Film film = FloorVisibility(true, x);
    // 4096 binary samples: a standard error of at most 0.008.
    EXPECT_NEAR(MeanVisibility(film), expected(x), 0.03) << x;
  }
  // Deep in the shadow, nothing.
  EXPECT_EQ(MeanVisibility(FloorVisibility(true, -0.2f)), 0);
}

TEST(Visibility, RecordingTheAovsLeavesTheRadianceBitForBit) {
  // The first hit's AOVs (visibility among them) only read the path: traced with and without
  // a FirstHit, every camera ray of the Cornell box returns the same bits and the same rays.
  Scene scene;
  testing::LoadCornellBox(&scene);
  scene.Commit();
  const Camera camera(testing::CornellCamera(), 16, 16);
  int seen = 0;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      Color l[2];
      RayCounts counts[2];
      FirstHit first;
      for (int with = 0; with < 2; ++with) {
        Sampler sampler(3, 0);
        sampler.StartPixelSample(x, y, 0);
        const Ray ray = camera.GenerateRay({x + 0.5f, y + 0.5f}, {0.5f, 0.5f});
        l[with] =
            TracePath(scene, ray, sampler, PathOptions{}, with ? &first : nullptr, &counts[with]);
      }
      EXPECT_EQ(std::memcmp(&l[0], &l[1], sizeof(Color)), 0) << x << ", " << y;
      EXPECT_EQ(counts[0].shadow, counts[1].shadow);
      EXPECT_EQ(counts[0].extension, counts[1].extension);
      seen += first.visibility > 0;
    }
  }
  EXPECT_GT(seen, 0);  // and the light was seen from some first hits
}

// Irradiance from a uniformly bright polygon at a point with normal n (Lambert's formula).
double PolygonIrradiance(const std::vector<Vec3>& verts, const Vec3& p, const Vec3& n,
                         double radiance) {
  double sum = 0;
  for (size_t i = 0; i < verts.size(); ++i) {
    const Vec3 a = Normalize(verts[i] - p), b = Normalize(verts[(i + 1) % verts.size()] - p);
    const double gamma = std::acos(std::clamp(Dot(a, b), -1.0f, 1.0f));
    sum += gamma * Dot(n, Normalize(Cross(a, b)));
  }
  return radiance * std::abs(sum) / 2;
}

TEST(Analytic, OnePixelOnADiffusePlaneUnderASoftbox) {
  // NEE + MIS of an area light against the closed form, through a 1-pixel camera.
  Scene scene;
  MaterialParams grey;
  grey.name = "grey";
  grey.base_color = Color(0.6f);
  scene.AddMesh(MakeFloor(100, 0, scene.AddMaterial(Material(grey))));
  const Vec3 c(-0.3f, 1, -0.2f), u(0.8f, 0, 0), v(0, 0, 0.5f);
  scene.AddLight(MakeRectLight(c, u, v, Color(4)));
  scene.Commit();
  CameraParams cp;
  cp.eye = {0, 0.5f, 0.5f};
  cp.look_at = {0, 0, 0};
  cp.fov_y_deg = 0.01f;
  const Camera camera(cp, 1, 1);
  RenderOptions o = Small(1, 4096);
  o.path.max_depth = 2;
  Film film = Render(scene, camera, o);
  const double e = PolygonIrradiance({c, c + u, c + u + v, c + v}, Vec3(0), Vec3(0, 1, 0), 4);
  EXPECT_NEAR(film.beauty[0].x, 0.6 * e / kPi, 0.01 * 0.6 * e / kPi);
}

TEST(Analytic, OnePixelCameraSeesAKnownRadiance) {
  Scene scene;
  scene.AddLight(MakeRectLight({-1, -1, -2}, {2, 0, 0}, {0, 2, 0}, Color(1.5f, 2.5f, 3.5f)));
  scene.AddLight(MakeUniformEnvironment(Color(0.25f)));
  scene.Commit();
  const Camera camera(LookingAtOrigin(1, 5), 1, 1);
  const Film film = Render(scene, camera, Small(1, 8));
  EXPECT_FLOAT_EQ(film.beauty[0].x, 1.5f);
  EXPECT_FLOAT_EQ(film.beauty[0].z, 3.5f);
  // Looking away from the light: only the environment.
  CameraParams away = LookingAtOrigin(1, 5);
  away.look_at = {0, 0, 2};
  const Film film2 = Render(scene, Camera(away, 1, 1), Small(1, 8));
  EXPECT_FLOAT_EQ(film2.beauty[0].y, 0.25f);
}

// A diffuse floor and a glossy sphere under a softbox and a sky: two lights that next-event
// estimation can sample one at a time or both at every vertex.
Film TwoLightFilm(bool all_lights, uint32_t seed) {
  Scene scene;
  MaterialParams grey;
  grey.name = "grey";
  grey.base_color = Color(0.6f);
  scene.AddMesh(MakeFloor(8, 0, scene.AddMaterial(Material(grey))));
  scene.AddMesh(MakeSphere({0, 0.4f, 0}, 0.4f, 48, 24,
                           scene.AddMaterial(Material(GlossyPlastic({0.7f, 0.3f, 0.2f})))));
  scene.AddLight(MakeRectLight({-0.5f, 1.6f, -0.5f}, {1, 0, 0}, {0, 0, 1}, Color(5)));
  scene.AddLight(MakeGradientEnvironment({0.3f, 0.35f, 0.5f}, Color(0.4f), Color(0.1f)));
  scene.Commit();
  RenderOptions o = Small(32, 16);
  o.path.max_depth = 4;
  o.path.sample_all_lights = all_lights;
  o.seed = seed;
  CameraParams cp = LookingAtOrigin(2.5f, 50);
  cp.eye = {0, 1.2f, 2.2f};
  cp.look_at = {0, 0.3f, 0};
  return Render(scene, Camera(cp, o.width, o.height), o);
}

TEST(Render, OneLightAndAllLightsAgreeInTheMean) {
  // Both estimators are unbiased: the per-pixel differences of two independent renders have
  // mean zero (a t-test over the pixels; the scene's content cancels in the difference).
  const Film one = TwoLightFilm(false, 1), all = TwoLightFilm(true, 2);
  for (int c = 0; c < 3; ++c) {
    double s = 0, s2 = 0, mean_one = 0;
    const size_t n = one.beauty.size();
    for (size_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(one.beauty[i][c]) - all.beauty[i][c];
      s += d;
      s2 += d * d;
      mean_one += one.beauty[i][c] / n;
    }
    const double m = s / n, se = std::sqrt(std::max(0.0, s2 / n - m * m) / (n - 1));
    EXPECT_GT(mean_one, 0.05) << "channel " << c;
    EXPECT_LT(std::abs(m), 4 * se) << "channel " << c << ": mean difference " << m;
  }
  // The visibility AOV (one light reached or not, or the fraction of both reached) too.
  double s = 0, s2 = 0, mean_one = 0;
  const size_t n = one.visibility.size();
  for (size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(one.visibility[i]) - all.visibility[i];
    s += d;
    s2 += d * d;
    mean_one += one.visibility[i] / n;
  }
  const double m = s / n, se = std::sqrt(std::max(0.0, s2 / n - m * m) / (n - 1));
  EXPECT_GT(mean_one, 0.2);
  EXPECT_LT(std::abs(m), 4 * se) << "visibility: mean difference " << m;
}

Film CornellFilm(int threads, uint32_t seed) {
  Scene scene;
  testing::LoadCornellBox(&scene);
  scene.Commit();
  RenderOptions o;
  o.width = 24;
  o.height = 20;
  o.spp = 4;
  o.threads = threads;
  o.seed = seed;
  o.tile_px = 7;
  return Render(scene, Camera(testing::CornellCamera(), o.width, o.height), o);
}

bool SameBytes(const Film& a, const Film& b) {
  return std::memcmp(a.beauty.data(), b.beauty.data(), a.beauty.size() * sizeof(Color)) == 0 &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0 &&
         std::memcmp(a.normal.data(), b.normal.data(), a.normal.size() * sizeof(Color)) == 0 &&
         std::memcmp(a.visibility.data(), b.visibility.data(),
                     a.visibility.size() * sizeof(float)) == 0;
}

TEST(Determinism, SameBytesAcrossRunsAndThreadCounts) {
  const Film one = CornellFilm(1, 5), two = CornellFilm(2, 5), again = CornellFilm(2, 5);
  EXPECT_TRUE(SameBytes(one, two));
  EXPECT_TRUE(SameBytes(two, again));
  EXPECT_FALSE(SameBytes(one, CornellFilm(1, 6)));
  // And the box is lit: the light reaches the floor.
  double sum = 0;
  for (const Color& c : one.beauty)
    sum += Luminance(c);
  EXPECT_GT(sum / one.beauty.size(), 0.05);
}

Film AdaptiveCornellFilm(int threads) {
  Scene scene;
  testing::LoadCornellBox(&scene);
  scene.Commit();
  RenderOptions o;
  o.width = 24;
  o.height = 20;
  o.spp = 64;
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 4;
  o.adaptive.target_relative_error = 0.1f;
  o.threads = threads;
  o.tile_px = 5;
  return Render(scene, Camera(testing::CornellCamera(), o.width, o.height), o);
}

TEST(Determinism, AdaptiveSamplingGivesTheSameBytesAtAnyThreadCount) {
  const Film one = AdaptiveCornellFilm(1), two = AdaptiveCornellFilm(2);
  EXPECT_TRUE(SameBytes(one, two));
  EXPECT_EQ(std::memcmp(one.sample_count.data(), two.sample_count.data(),
                        one.sample_count.size() * sizeof(float)),
            0);
  // The allocation did adapt: counts between min and max, not all alike.
  const auto [lo, hi] = std::minmax_element(one.sample_count.begin(), one.sample_count.end());
  EXPECT_GE(*lo, 4);
  EXPECT_LE(*hi, 64);
  EXPECT_LT(*lo, *hi);
}

// A white diffuse sphere under a softbox, against a uniform (noiseless) background.
Film SphereOnBackground(const RenderOptions& o, RenderStats* stats) {
  Scene scene;
  MaterialParams white;
  white.name = "white";
  const int m = scene.AddMaterial(Material(white));
  scene.AddMesh(MakeSphere({0, 0, 0}, 0.5f, 48, 24, m));
  scene.AddLight(MakeRectLight({-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, Color(3)));
  scene.AddLight(MakeUniformEnvironment(Color(0.2f)));
  scene.Commit();
  return Render(scene, Camera(LookingAtOrigin(3, 30), o.width, o.height), o, stats);
}

TEST(Adaptive, FlatBackgroundStopsEarlyAndTheObjectGetsTheSamples) {
  RenderOptions o = Small(32, 256);
  o.path.max_depth = 8;
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 8;
  o.adaptive.target_relative_error = 0.01f;
  RenderStats stats;
  const Film film = SphereOnBackground(o, &stats);
  EXPECT_EQ(film.sample_count[film.Index(0, 0)], 8);      // background corner
  EXPECT_EQ(film.sample_count[film.Index(16, 16)], 256);  // the sphere's centre
  EXPECT_GT(stats.passes, 2);
  EXPECT_LT(stats.mean_spp, 256);
  EXPECT_GT(stats.mean_spp, 8);
  // The relative error target is met wherever the budget allowed it: a pixel stops only when
  // its 3×3 neighbourhood, itself included, is at or under the target, by the planner's
  // measure (the luminance's variance with the channels taken as independent, Σ w_c² σ_c²).
  const Color w(0.2126f, 0.7152f, 0.0722f);
  for (size_t i = 0; i < film.beauty.size(); ++i) {
    if (film.sample_count[i] >= 256) continue;
    const float err = std::sqrt(Dot(w * w, film.variance[i])) /
                      (Luminance(film.beauty[i]) + o.adaptive.dark_floor);
    EXPECT_LE(err, 1.0001f * o.adaptive.target_relative_error) << i;
  }
}

// The film's samples, all pixels together.
double TotalSamples(const Film& film) {
  double t = 0;
  for (const float n : film.sample_count)
    t += n;
  return t;
}

TEST(Adaptive, ABudgetIsSpentExactlyAndTheObjectGetsMostOfIt) {
  RenderOptions o = Small(32, 256);
  o.path.max_depth = 8;
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 8;
  o.adaptive.mean_spp = 37.3f;
  RenderStats stats;
  const Film film = SphereOnBackground(o, &stats);
  // Exactly the budget, rounded to a whole sample: no pass overshoots it.
  EXPECT_EQ(TotalSamples(film), std::round(37.3 * 32 * 32));
  EXPECT_NEAR(stats.mean_spp, 37.3, 1e-3);
  // Each pass takes the film's total to 1.5 times what it was: 8, 12, 18, 27 a pixel, then
  // the rest.
  EXPECT_EQ(stats.passes, 5);
  const auto [lo, hi] = std::minmax_element(film.sample_count.begin(), film.sample_count.end());
  EXPECT_GE(*lo, 8);
  EXPECT_LE(*hi, 256);
  // The noiseless background keeps its first pass (or close: it takes a share only of what
  // the sphere cannot), and the lit sphere takes more than the average.
  EXPECT_LE(film.sample_count[film.Index(0, 0)], 9);
  EXPECT_GT(film.sample_count[film.Index(16, 16)], 1.5 * 37.3);
  // And the same bytes at any thread count.
  o.threads = 1;
  const Film one = SphereOnBackground(o, nullptr);
  EXPECT_EQ(std::memcmp(one.sample_count.data(), film.sample_count.data(),
                        film.sample_count.size() * sizeof(float)),
            0);
  EXPECT_EQ(std::memcmp(one.beauty.data(), film.beauty.data(), film.beauty.size() * sizeof(Color)),
            0);
}

TEST(Adaptive, ABudgetGoesToPixelsInProportionToTheirPerSampleError) {
  // An error estimate of a standard error's form, c / √n, with c twice as large on the left
  // half: the sum of c² / n over the film is least for its total when n ∝ c, so the left
  // half should end with twice the samples of the right (the 3×3 smoothing of the estimate
  // blurs the columns beside the middle). The threshold rule, which makes the errors equal,
  // would give it four times as many (n ∝ c²).
  RenderOptions o = Small(32, 1024);
  o.path.max_depth = 2;
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 4;
  o.adaptive.mean_spp = 48;
  o.adaptive_errors = [](const Film& f) {
    std::vector<float> e(f.beauty.size());
    for (int y = 0; y < f.height; ++y) {
      for (int x = 0; x < f.width; ++x) {
        const size_t i = f.Index(x, y);
        e[i] = (x < f.width / 2 ? 0.2f : 0.1f) / std::sqrt(f.sample_count[i]);
      }
    }
    return e;
  };
  const Film film = SphereOnBackground(o, nullptr);
  EXPECT_EQ(TotalSamples(film), 48.0 * 32 * 32);
  // Columns 0..13 and 18..31, away from the middle.
  double left = 0, right = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 14; ++x)
      left += film.sample_count[film.Index(x, y)];
    for (int x = 18; x < 32; ++x)
      right += film.sample_count[film.Index(x, y)];
  }
  EXPECT_NEAR(left / right, 2.0, 0.02);
}

TEST(Adaptive, ABudgetOutsideMinAndMaxIsAnError) {
  Scene scene;
  scene.Commit();
  RenderOptions o = Small(4, 64);
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 8;
  for (const float budget : {4.0f, 65.0f, -1.0f}) {
    o.adaptive.mean_spp = budget;
    EXPECT_THROW(Render(scene, Camera(LookingAtOrigin(1, 40), 4, 4), o), Error) << budget;
  }
  o.adaptive.mean_spp = 64;  // the most: every pixel at spp
  EXPECT_EQ(TotalSamples(Render(scene, Camera(LookingAtOrigin(1, 40), 4, 4), o)), 64.0 * 16);
}

// A white plane under a uniform sky seen from above, size × size pixels at spp: every pixel
// has the same expected radiance.
Film RenderWhitePlaneUnderSky(int size, int spp) {
  Scene scene;
  MaterialParams white;
  white.name = "white";
  const int m = scene.AddMaterial(Material(white));
  scene.AddMesh(MakeFloor(100, -1, m));
  scene.AddLight(MakeUniformEnvironment(Color(1)));
  scene.Commit();
  CameraParams cp;
  cp.eye = {0, 1, 0};
  cp.look_at = {0, -1, 0};
  cp.up = {0, 0, -1};
  cp.fov_y_deg = 20;
  RenderOptions o = Small(size, spp);
  o.path.max_depth = 2;
  return Render(scene, Camera(cp, size, size), o);
}

TEST(Render, VarianceEstimatesTheSpreadOfThePixelMeans) {
  // A white plane under a uniform sky: every pixel has the same expected radiance, so the
  // spread of the pixel values across the film is the variance of one pixel's estimate.
  // Stratified samples make the true variance smaller than s²/n, never larger.
  const Film film = RenderWhitePlaneUnderSky(48, 16);
  const Mean mean = PixelMean(film, 1);
  const double spread = mean.stderr_ * mean.stderr_ * (film.beauty.size() - 1);
  double predicted = 0;
  for (const Color& v : film.variance)
    predicted += v.y;
  predicted /= film.variance.size();
  EXPECT_GT(predicted, 0);
  EXPECT_LT(spread, 1.1 * predicted);
  EXPECT_GT(spread, 0.1 * predicted);
  for (const float n : film.sample_count)
    ASSERT_EQ(n, 16);
}

TEST(Render, TheHalfBuffersAreIndependentEstimates) {
  // The denoiser cross-validates on the even and odd half buffers A and B, each the mean of
  // n/2 samples, and takes (A − B)² / 4 for the squared error of the full mean (A + B) / 2.
  // That holds when the halves are independent and unbiased: E[(A − B)²] / 4 = (Var A +
  // Var B) / 4 = Var((A + B) / 2), whatever the stratification within each half. Halves
  // taken from one stratified sequence are anti-correlated, and (A − B)² / 4 overstated the
  // error many times. A white plane under a uniform sky has the same expected radiance at
  // every pixel, so the spread of the pixel values across the film is the true variance of
  // the full mean (as in VarianceEstimatesTheSpreadOfThePixelMeans). Statistics: per pixel,
  // both (A − B)² / 4 and (full − mean)² are the variance times a χ²₁ (relative sd √2, about
  // 2 allowing for heavier tails); over 64 × 64 independent pixels each sum's relative sd is
  // at most 2 / 64 = 0.03, the ratio's at most 0.045, so [0.8, 1.25] is over 4.5 sd either side.
  const Film film = RenderWhitePlaneUnderSky(64, 16);
  const Mean mean = PixelMean(film, 1);
  const double n = static_cast<double>(film.beauty.size());
  const double spread = mean.stderr_ * mean.stderr_ * (n - 1);
  double half_spread = 0;
  for (size_t i = 0; i < film.beauty.size(); ++i) {
    ASSERT_EQ(film.sample_count[i], 16);
    const double d = film.beauty_even[i].y - film.beauty_odd[i].y;
    half_spread += d * d / 4;
    // Equal halves: the full mean is the mean of the two.
    EXPECT_NEAR(film.beauty[i].y, (film.beauty_even[i].y + film.beauty_odd[i].y) / 2,
                1e-5f * (1 + film.beauty[i].y));
  }
  half_spread /= n;
  ASSERT_GT(spread, 0);
  const double ratio = half_spread / spread;
  RecordProperty("half_spread_over_spread", std::to_string(ratio));
  EXPECT_GT(ratio, 0.8) << ratio;
  EXPECT_LT(ratio, 1.25) << ratio;
}

TEST(Render, AovsDescribeTheFirstHit) {
  Scene scene;
  MaterialParams red;
  red.name = "red";
  red.base_color = {0.8f, 0.1f, 0.1f};
  const int m = scene.AddMaterial(Material(red));
  scene.AddMesh(MakeFloor(10, -1, m));
  scene.AddLight(MakeUniformEnvironment(Color(1)));
  scene.Commit();
  CameraParams cp;
  cp.eye = {0, 1, 0};
  cp.look_at = {0, -1, 0};
  cp.up = {0, 0, -1};
  const Film film = Render(scene, Camera(cp, 4, 4), Small(4, 4));
  EXPECT_NEAR(film.albedo[5].x, 0.8f, 1e-6);
  EXPECT_NEAR(film.normal[5].y, 1, 1e-6);
  EXPECT_NEAR(film.depth[5], 2, 0.01);  // view-axis distance to the plane 2 m below
  EXPECT_EQ(film.object_id[5], 0);
  EXPECT_EQ(film.material_id[5], m);
}

// A clear coat's albedo AOV is the sum of its layers' albedos (as OpenImageDenoise asks): its
// Fresnel reflectance at the view angle and the base seen through it. Head-on, an IOR of 1.5
// reflects ((1.5 − 1) / (1.5 + 1))² = 4%; at 60° from the normal, FrDielectric(0.5) = 8.9%.
TEST(Render, ACoatsAlbedoIsItsReflectancePlusTheBaseSeenThroughIt) {
  Scene scene;
  MaterialParams coat;
  coat.name = "coat";
  coat.kind = MaterialKind::kCoated;
  coat.base_color = {0.8f, 0.1f, 0.02f};
  coat.ior = 1.5f;
  coat.roughness = 0.1f;
  const int m = scene.AddMaterial(Material(coat));
  scene.AddMesh(MakeFloor(100, -1, m));
  scene.AddLight(MakeUniformEnvironment(Color(1)));
  scene.Commit();
  for (const float angle_deg : {0.0f, 60.0f}) {
    SCOPED_TRACE(angle_deg);
    const float a = angle_deg * kPi / 180;
    CameraParams cp;
    cp.eye = {0, 1, 0};
    cp.look_at = {std::sin(a), 1 - std::cos(a), 0};
    cp.up = angle_deg == 0 ? Vec3(0, 0, -1) : Vec3(0, 1, 0);
    cp.fov_y_deg = 1;  // every pixel sees the floor at nearly the same angle
    const Film film = Render(scene, Camera(cp, 4, 4), Small(4, 4));
    const float f = FrDielectric(std::cos(a), 1.5f);
    EXPECT_NEAR(f, angle_deg == 0 ? 0.04f : 0.089f, 1e-3);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(film.albedo[5][c], coat.base_color[c] * (1 - f) + f, 2e-3) << c;
  }
}

// Static meshes answer hits from per-triangle records, deformable ones through the index
// buffer: the same mesh both ways gives the same surface data, with and without normals and
// uvs, and a point on the sphere.
TEST(Render, StaticAndDeformableMeshesGiveTheSameHits) {
  for (const bool attributes : {true, false}) {
    Scene fixed, moving;
    TriangleMesh sphere = MakeSphere({0.1f, -0.2f, 0.3f}, 1, 24, 12, 0);
    if (!attributes) {
      sphere.normals.clear();
      sphere.uvs.clear();
    }
    MaterialParams grey;
    grey.name = "grey";
    for (Scene* s : {&fixed, &moving}) {
      s->AddMaterial(Material(grey));
      TriangleMesh m = sphere;
      m.deformable = s == &moving;
      s->AddMesh(std::move(m));
      s->Commit();
    }
    int hits = 0;
    for (int i = 0; i < 64; ++i) {
      // Rays from a ring 3 m out toward points scattered around the centre.
      const float a = 0.7f * i, b = 0.37f * i;
      const Vec3 o(3 * std::cos(a), 0.5f * std::sin(b), 3 * std::sin(a));
      const Vec3 target(0.1f + 0.6f * std::sin(b), -0.2f + 0.6f * std::cos(a), 0.3f);
      const Ray ray{o, Normalize(target - o)};
      const auto h1 = fixed.Intersect(ray), h2 = moving.Intersect(ray);
      ASSERT_EQ(h1.has_value(), h2.has_value());
      if (!h1) continue;
      ++hits;
      EXPECT_NEAR(Length(h1->p - Vec3(0.1f, -0.2f, 0.3f)), 1, 0.02);
      EXPECT_NEAR(Length(h1->p - h2->p), 0, 1e-5);
      EXPECT_NEAR(Dot(h1->ng, h2->ng), 1, 1e-5);
      EXPECT_NEAR(Dot(h1->ns, h2->ns), 1, 1e-5);
      EXPECT_NEAR(h1->uv.x, h2->uv.x, 1e-5);
      EXPECT_NEAR(h1->uv.y, h2->uv.y, 1e-5);
      EXPECT_NEAR(h1->t, h2->t, 1e-5);
      // The outward normal faces the ray's origin.
      EXPECT_LT(Dot(h1->ng, ray.d), 0);
    }
    EXPECT_GT(hits, 48);
  }
}

TEST(Render, BadOptionsAreErrors) {
  Scene scene;
  scene.Commit();
  RenderOptions o = Small(4, 0);
  EXPECT_THROW(Render(scene, Camera(LookingAtOrigin(1, 40), 4, 4), o), Error);
  o.spp = 1;
  o.path.max_depth = 0;
  EXPECT_THROW(Render(scene, Camera(LookingAtOrigin(1, 40), 4, 4), o), Error);
  o = Small(4, 8);
  o.adaptive.enabled = true;
  o.adaptive.target_relative_error = 0;
  EXPECT_THROW(Render(scene, Camera(LookingAtOrigin(1, 40), 4, 4), o), Error);
}

}  // namespace
}  // namespace ph::raytrace
