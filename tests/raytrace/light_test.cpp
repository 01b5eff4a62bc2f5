// Lights: each Sample's pdf matches Pdf, pdfs integrate to one, and maps sample bright spots.
#include "raytrace/light.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "raytrace/bsdf.h"

namespace ph::raytrace {
namespace {

// Monte Carlo ∫ Pdf dω over the sphere with uniform directions.
double PdfIntegral(const Light& light, const Vec3& p, int n) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> uni(0, 1);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 w = SampleUniformSphere({uni(rng), uni(rng)});
    LightHit hit;
    if (auto h = light.Intersect(p, w, 1e30f))
      hit = *h;
    else if (!light.IsInfinite())
      continue;
    sum += light.Pdf(p, w, hit) / UniformSpherePdf();
  }
  return sum / n;
}

void CheckConsistent(const Light& light, const Vec3& p) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> uni(0, 1);
  for (int i = 0; i < 200; ++i) {
    const auto s = light.Sample(p, {uni(rng), uni(rng)});
    ASSERT_TRUE(s);
    LightHit hit;
    if (!light.IsInfinite()) {
      const auto h = light.Intersect(p, s->wi, 1e30f);
      ASSERT_TRUE(h);
      EXPECT_NEAR(h->t, s->distance, 1e-4f * s->distance);
      hit = *h;
    }
    EXPECT_NEAR(light.Pdf(p, s->wi, hit), s->pdf, 2e-3f * s->pdf);
    EXPECT_EQ(light.Le(s->wi * -1.0f, hit).x, 0) << "one-sided";
  }
}

TEST(Lights, AreaLightPdfsMatchAndIntegrateToOne) {
  const Vec3 p(0.2f, 0, 0.1f);
  const auto rect = MakeRectLight({-0.5f, 1, -0.5f}, {1, 0, 0}, {0, 0, 1}, Color(1));
  const auto disc = MakeDiscLight({0, 1.5f, 0}, {0.2f, -1, 0}, 0.4f, Color(1));
  CheckConsistent(*rect, p);
  CheckConsistent(*disc, p);
  EXPECT_NEAR(PdfIntegral(*rect, p, 400000), 1, 0.03);
  EXPECT_NEAR(PdfIntegral(*disc, p, 400000), 1, 0.03);
}

TEST(Lights, EnvironmentMapPdfMatchesAndFindsTheSun) {
  // A dim map with one bright texel: most samples must land on it.
  const int w = 64, h = 32;
  std::vector<Color> rgb(w * h, Color(0.1f));
  rgb[10 * w + 40] = Color(5000);
  const auto env = MakeEnvironmentMap(w, h, rgb);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(0, 1);
  int on_sun = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto s = env->Sample(Vec3(0), {uni(rng), uni(rng)});
    ASSERT_TRUE(s);
    EXPECT_NEAR(env->Pdf(Vec3(0), s->wi, {}), s->pdf, 2e-3f * s->pdf);
    const Vec2 uv = DirectionToEquirect(s->wi);
    if (std::abs(uv.x * w - 40.5f) < 1.6f && std::abs(uv.y * h - 10.5f) < 1.6f) ++on_sun;
  }
  EXPECT_GT(on_sun, 900);
  EXPECT_NEAR(PdfIntegral(*env, Vec3(0), 400000), 1, 0.05);
  const auto sky = MakeGradientEnvironment(Color(0.2f, 0.3f, 1), Color(1), Color(0.1f));
  EXPECT_NEAR(PdfIntegral(*sky, Vec3(0), 200000), 1, 0.02);
  EXPECT_GT(sky->Le({0, 1, 0}, {}).z, sky->Le({0, -1, 0}, {}).z);
}

// The gradient is sampled by height alone: the pdf matches Pdf and follows the radiance's
// luminance to within the table's bins.
TEST(Lights, GradientEnvironmentSamplesInProportionToItsRadiance) {
  const auto sky = MakeGradientEnvironment(Color(0.2f, 0.3f, 1), Color(1), Color(0.1f));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(0, 1);
  // ∫ luminance dω, by uniform directions.
  double power = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const Vec3 w = SampleUniformSphere({uni(rng), uni(rng)});
    power += Luminance(sky->Le(w, {})) / UniformSpherePdf() / n;
  }
  for (int i = 0; i < 2000; ++i) {
    const auto s = sky->Sample(Vec3(0), {uni(rng), uni(rng)});
    ASSERT_TRUE(s);
    EXPECT_NEAR(Length(s->wi), 1, 1e-5f);
    EXPECT_NEAR(sky->Pdf(Vec3(0), s->wi, {}), s->pdf, 1e-5f * s->pdf);
    const double ratio = s->pdf * power / Luminance(s->L);
    EXPECT_GT(ratio, 0.8);
    EXPECT_LT(ratio, 1.25) << s->wi.y;
  }
}

// Folded onto a hemisphere, an infinite light's samples lie in it, their pdf matches
// PdfHemisphere, and that pdf integrates to one over the hemisphere (zero below it). Area
// lights are not folded.
TEST(Lights, SamplesFoldedOntoAHemisphereMatchTheirPdf) {
  const auto sky = MakeGradientEnvironment(Color(0.2f, 0.3f, 1), Color(1), Color(0.1f));
  const int w = 64, h = 32;
  std::vector<Color> rgb(w * h, Color(0.1f));
  rgb[20 * w + 40] = Color(50);  // below the horizon
  const auto map = MakeEnvironmentMap(w, h, rgb);
  const auto cone = MakeDistantLight(Normalize(Vec3(0.3f, -1, 0.2f)), 0.2f, Color(2));
  const auto rect = MakeRectLight({-0.5f, 1, -0.5f}, {1, 0, 0}, {0, 0, 1}, Color(1));
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> uni(0, 1);
  const Vec3 p(0.1f, 0, 0);
  for (const Vec3& n : {Vec3(0, 1, 0), Normalize(Vec3(0.5f, -0.2f, 0.8f)), Vec3(0, -1, 0)}) {
    for (const Light* light : {sky.get(), map.get(), cone.get()}) {
      for (int i = 0; i < 500; ++i) {
        const auto s = light->SampleHemisphere(p, n, {uni(rng), uni(rng)});
        ASSERT_TRUE(s);
        EXPECT_GE(Dot(s->wi, n), 0);
        EXPECT_NEAR(light->PdfHemisphere(p, n, s->wi, {}), s->pdf, 2e-3f * s->pdf);
        EXPECT_EQ(light->Le(s->wi, {}).x, s->L.x);
      }
      double sum = 0;
      const int m = 200000;
      for (int i = 0; i < m; ++i) {
        const Vec3 d = SampleUniformSphere({uni(rng), uni(rng)});
        const float pdf = light->PdfHemisphere(p, n, d, {});
        if (Dot(d, n) < 0) {
          EXPECT_EQ(pdf, 0);
        }
        sum += pdf / UniformSpherePdf() / m;
      }
      EXPECT_NEAR(sum, 1, light == cone.get() ? 0.1 : 0.03);
    }
    // An area light's samples and pdf are its own.
    const auto a = rect->Sample(p, {0.3f, 0.6f}), b = rect->SampleHemisphere(p, n, {0.3f, 0.6f});
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->pdf, b->pdf);
    EXPECT_EQ(a->wi.x, b->wi.x);
  }
  // No normal: the light's own Sample.
  const auto a = sky->Sample(p, {0.3f, 0.6f}), b = sky->SampleHemisphere(p, Vec3(0), {0.3f, 0.6f});
  EXPECT_EQ(a->pdf, b->pdf);
  EXPECT_EQ(a->wi.y, b->wi.y);
}

TEST(Lights, EquirectMappingRoundTrips) {
  for (const Vec3& d : {Vec3(0, 0, -1), Vec3(1, 0, 0), Normalize(Vec3(0.3f, 0.5f, 0.8f))}) {
    const Vec3 back = EquirectToDirection(DirectionToEquirect(d));
    EXPECT_NEAR(Length(back - d), 0, 1e-5);
  }
  EXPECT_NEAR(DirectionToEquirect({0, 0, -1}).x, 0.5f, 1e-6);
}

TEST(Lights, DistantLightCone) {
  const auto sun = MakeDistantLight({0, 1, 0}, 0.05f, Color(2));
  CheckConsistent(*sun, Vec3(0));
  EXPECT_NEAR(PdfIntegral(*sun, Vec3(0), 4000000), 1, 0.05);
  const auto delta = MakeDistantLight({0, 1, 0}, 0, Color(2));
  const auto s = delta->Sample(Vec3(0), {0.3f, 0.3f});
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->delta);
  EXPECT_FLOAT_EQ(s->L.x, 2);
}

TEST(Lights, MeshLightSamplesByAreaOnItsFrontSide) {
  // Two triangles facing down (−y) at y = 1: areas 0.5 and 1.5 m².
  const std::vector<Vec3> p = {{0, 1, 0}, {0, 1, 1}, {1, 1, 0}, {2, 1, 0}, {2, 1, 1}, {5, 1, 0}};
  const auto light = MakeMeshLight(p, {}, {0, 2, 1, 3, 5, 4}, Color(1));
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> uni(0, 1);
  int in_big = 0;
  const int n = 20000;
  const Vec3 from(1, 0, 0.3f);
  for (int i = 0; i < n; ++i) {
    const auto s = light->Sample(from, {uni(rng), uni(rng)});
    ASSERT_TRUE(s);
    const Vec3 q = from + s->wi * s->distance;
    EXPECT_NEAR(q.y, 1, 1e-5);
    in_big += q.x > 1.5f;
    const LightHit hit{s->distance, q, Vec3(0, -1, 0)};
    EXPECT_NEAR(light->Pdf(from, s->wi, hit), s->pdf, 1e-3f * s->pdf);
    EXPECT_GT(light->Le(s->wi, hit).x, 0);
  }
  EXPECT_NEAR(static_cast<double>(in_big) / n, 0.75, 0.01);
  // Nothing from above: the back side is dark and cannot be sampled.
  EXPECT_FALSE(light->Sample({1, 2, 0.3f}, {0.5f, 0.5f}));
  EXPECT_EQ(light->Le({0, -1, 0}, LightHit{1, {1, 1, 0}, {0, -1, 0}}).x, 0);
}

TEST(Lights, BadParametersThrow) {
  EXPECT_THROW(MakeRectLight({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, Color(1)), Error);
  EXPECT_THROW(MakeDiscLight({0, 0, 0}, {0, 1, 0}, -1, Color(1)), Error);
  EXPECT_THROW(MakeDistantLight({0, 1, 0}, 2, Color(1)), Error);
  EXPECT_THROW(MakeUniformEnvironment(Color(-1)), Error);
  EXPECT_THROW(LoadEnvironmentMap("no/such/map.exr"), Error);
}

}  // namespace
}  // namespace ph::raytrace
