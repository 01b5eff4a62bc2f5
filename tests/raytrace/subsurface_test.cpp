// Subsurface scattering: the random walk against an independent analog simulation of a slab,
// the phase function's mean cosine, the albedo mappings and Skin1's published colour.
#include "raytrace/subsurface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

// A slab of thickness `depth_m` below y = 0 (100 m wide) and a walk entering it at the origin.
struct Slab {
  Scene scene;
  SurfaceHit entry;
  explicit Slab(float depth_m) {
    MaterialParams skin = MeasuredSkin();
    scene.AddMesh(
        testing::MakeBox({-50, -depth_m, -50}, {50, 0, 50}, scene.AddMaterial(Material(skin))));
    scene.Commit();
    entry = *scene.Intersect(Ray{{0, 1, 0}, {0, -1, 0}});
  }
};

struct Tally {
  double sum = 0, sum_sq = 0;
  int n = 0;
  void Add(double v) {
    sum += v;
    sum_sq += v * v;
  }
  double Mean() const { return sum / n; }
  double StdErr() const { return std::sqrt(std::max(0.0, sum_sq / n - Mean() * Mean()) / n); }
};

// The reference: an analog walk of one wavelength in the same slab, in z only, with its own
// random numbers. Light enters cosine-distributed, scatters with probability α, else dies.
// Returns the fraction that leaves through the top (reflectance) and the bottom.
void AnalogSlab(float sigma_s, float sigma_t, float g, float depth, int n, Tally* r, Tally* t) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  r->n = t->n = n;
  for (int i = 0; i < n; ++i) {
    double z = 0, mu = -std::sqrt(u(rng));
    int where = 0;  // 1 top, 2 bottom, 0 absorbed
    for (int step = 0; step < 100000; ++step) {
      z += mu * (-std::log(1 - u(rng)) / sigma_t);
      if (z > 0) {
        where = 1;
        break;
      }
      if (z < -depth) {
        where = 2;
        break;
      }
      if (u(rng) >= sigma_s / sigma_t) break;
      // Henyey–Greenstein cos θ about the flight, then the new direction cosine with z.
      double ct = 1 - 2 * u(rng);
      if (g != 0) {
        const double q = (1 - g * g) / (1 - g + 2 * g * u(rng));
        ct = (1 + g * g - q * q) / (2 * g);
      }
      const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
      const double phi = 2 * M_PI * u(rng);
      mu = mu * ct + std::sqrt(std::max(0.0, 1 - mu * mu)) * st * std::cos(phi);
    }
    r->Add(where == 1);
    t->Add(where == 2);
  }
}

TEST(Subsurface, SlabMatchesAnAnalogWalk) {
  // Chromatic, anisotropic and of a few mean free paths: every part of the walk matters.
  const float depth = 0.5f;
  Slab slab(depth);
  const SubsurfaceMedium m{Color(4, 2, 6), Color(4.5f, 2.1f, 8), 0.3f};
  constexpr int kWalks = 40000;
  Tally r[3], t[3];
  for (int c = 0; c < 3; ++c)
    r[c].n = t[c].n = kWalks;
  Sampler sampler(7, 0);
  for (int i = 0; i < kWalks; ++i) {
    sampler.StartPixelSample(0, 0, static_cast<uint32_t>(i));
    const auto exit = RandomWalk(slab.scene, slab.entry, m, sampler, nullptr);
    const bool top = exit && exit->hit.p.y > -depth / 2;
    for (int c = 0; c < 3; ++c) {
      r[c].Add(exit && top ? exit->weight[c] : 0.0);
      t[c].Add(exit && !top ? exit->weight[c] : 0.0);
    }
    if (exit) {
      ASSERT_GT(Dot(exit->hit.ng, top ? Vec3(0, 1, 0) : Vec3(0, -1, 0)), 0.99f);
    }
  }
  for (int c = 0; c < 3; ++c) {
    Tally rr, tr;
    AnalogSlab(m.sigma_s[c], m.sigma_t[c], m.g, depth, kWalks, &rr, &tr);
    const double tol_r = 4 * std::hypot(r[c].StdErr(), rr.StdErr());
    const double tol_t = 4 * std::hypot(t[c].StdErr(), tr.StdErr());
    EXPECT_NEAR(r[c].Mean(), rr.Mean(), tol_r) << "channel " << c;
    EXPECT_NEAR(t[c].Mean(), tr.Mean(), tol_t) << "channel " << c;
    // The tolerance is tight enough to mean something: a few per cent of the values.
    EXPECT_LT(tol_r, 0.03);
    EXPECT_GT(rr.Mean(), 0.1);
    EXPECT_GT(tr.Mean(), 0.05);
  }
}

TEST(Subsurface, HenyeyGreensteinHasMeanCosineG) {
  for (const float g : {-0.5f, 0.0f, 0.3f, 0.8f}) {
    const Vec3 fwd = Normalize(Vec3(1, 2, -0.5f));
    Sampler sampler(3, 1);
    Tally cos;
    cos.n = 20000;
    for (int i = 0; i < cos.n; ++i) {
      sampler.StartPixelSample(0, 0, static_cast<uint32_t>(i));
      const Vec3 d = SampleHenyeyGreenstein(fwd, g, sampler.Get2D());
      ASSERT_NEAR(Length(d), 1, 1e-4);
      cos.Add(Dot(d, fwd));
    }
    EXPECT_NEAR(cos.Mean(), g, 4 * cos.StdErr() + 1e-3) << g;
  }
  // The pdf integrates to 1 over the sphere (midpoint rule in cos θ).
  for (const float g : {-0.5f, 0.3f, 0.8f}) {
    double integral = 0;
    constexpr int kBins = 20000;
    for (int i = 0; i < kBins; ++i)
      integral += 2 * kPi * HenyeyGreensteinPdf(-1 + 2 * (i + 0.5f) / kBins, g) * 2.0 / kBins;
    EXPECT_NEAR(integral, 1, 1e-3) << g;
  }
}

TEST(Subsurface, AlbedoMappingsInvertEachOtherAndGiveSkin1sColour) {
  const Color a(0.63f, 0.38f, 0.24f);
  for (const float g : {0.0f, 0.5f}) {
    const Color back = MultipleScatteringAlbedo(SingleScatteringAlbedo(a, g), g);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(back[c], a[c], 2e-3) << c;
  }
  // anatomy.md §4.1: Skin1's α′ = (0.959, 0.838, 0.678) ↔ colour (0.63, 0.38, 0.24).
  const Material skin(MeasuredSkin());
  const Color skin1 = skin.SubsurfaceAlbedo({});
  EXPECT_NEAR(skin1.x, 0.63f, 0.01f);
  EXPECT_NEAR(skin1.y, 0.38f, 0.01f);
  EXPECT_NEAR(skin1.z, 0.24f, 0.01f);
  const SubsurfaceMedium m = skin.Medium({});
  EXPECT_NEAR(m.sigma_s.x / m.sigma_t.x, 0.959f, 1e-3);
  EXPECT_NEAR(1 / m.sigma_t.z, 0.67e-3f, 0.01e-3f);  // m: the blue mean free path
}

}  // namespace
}  // namespace ph::raytrace
