// The denoiser on synthetic films with known answers: noise goes, edges and highlights stay.
#include "raytrace/denoiser.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>

#include "core/error.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "raytrace/sampler.h"
#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

constexpr int kSize = 64;

// Uniform noise of standard deviation sigma, from the renderer's own hash.
float Noise(uint32_t i, uint32_t c, float sigma) {
  const float u = (HashCombine(Hash32(i), c) >> 8) * 0x1p-24f;
  return (u - 0.5f) * sigma * std::sqrt(12.0f);
}

// A film seen head-on at depth 2 m whose true beauty is truth(x, y) and whose samples carry
// noise of standard deviation sigma; albedo(x, y) and normal(x, y) are the AOVs.
struct Synthetic {
  Film film{kSize, kSize};
  std::vector<Color> truth;
};

// With `halves`, the film also has the two half buffers the renderer writes (each with √2
// times the noise, the beauty their mean), and the denoiser takes its regression path.
Synthetic Make(const std::function<Color(int, int)>& albedo,
               const std::function<Color(int, int)>& irradiance,
               const std::function<Vec3(int, int)>& normal, float sigma, bool halves = false) {
  Synthetic s;
  const size_t n = s.film.beauty.size();
  s.truth.resize(n);
  if (halves) {
    s.film.beauty_even.resize(n);
    s.film.beauty_odd.resize(n);
  }
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const size_t i = s.film.Index(x, y);
      s.film.albedo[i] = albedo(x, y);
      s.film.normal[i] = normal(x, y);
      s.film.depth[i] = 2;
      s.film.coverage[i] = 1;
      s.truth[i] = albedo(x, y) * irradiance(x, y);
      const uint32_t id = static_cast<uint32_t>(i);
      Color noisy, even, odd;
      for (int c = 0; c < 3; ++c) {
        if (halves) {
          even[c] = s.truth[i][c] + Noise(id, c, sigma * std::sqrt(2.0f));
          odd[c] = s.truth[i][c] + Noise(id, c + 3, sigma * std::sqrt(2.0f));
          noisy[c] = 0.5f * (even[c] + odd[c]);
        } else {
          noisy[c] = s.truth[i][c] + Noise(id, c, sigma);
        }
      }
      s.film.beauty[i] = noisy;
      if (halves) {
        s.film.beauty_even[i] = even;
        s.film.beauty_odd[i] = odd;
      }
      s.film.variance[i] = Color(sigma * sigma);
    }
  }
  return s;
}

double Mse(const std::vector<Color>& a, const std::vector<Color>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      s += (a[i][c] - b[i][c]) * (a[i][c] - b[i][c]);
  }
  return s / (3 * a.size());
}

const auto kUp = [](int, int) { return Vec3(0, 0, 1); };

// The paths of the denoiser: the à-trous passes on the beauty alone, and the à-trous +
// regression blend on the two half buffers.
constexpr bool kPaths[] = {false, true};

TEST(Denoiser, RemovesNoiseOnAFlatSurface) {
  for (const bool halves : kPaths) {
    SCOPED_TRACE(halves ? "half buffers" : "beauty alone");
    const Synthetic s = Make([](int, int) { return Color(0.6f); },
                             [](int, int) { return Color(0.8f, 0.7f, 0.5f); }, kUp, 0.1f, halves);
    const auto out = Denoise(s.film);
    const double before = Mse(s.film.beauty, s.truth), after = Mse(out, s.truth);
    EXPECT_NEAR(before, 0.01, 0.001);
    // The à-trous footprint of 125 pixels averages hundreds of pixels, the regression's
    // windows (11 px, a centre every 2) 121 pixels for 11 unknowns, several windows a
    // pixel: a factor of 50 (30 from the regression) is a loose bound of both.
    EXPECT_LT(after, before / (halves ? 30 : 50)) << before << " -> " << after;
  }
}

TEST(Denoiser, AFewSamplesTakeTheirVarianceFromTheNeighbourhood) {
  // Two samples a pixel that happened to agree: each pixel's own variance is 0, though the
  // pixels scatter by 0.1. Read as noiseless, the luminance stops every tap; the variance of
  // the 7×7 neighbourhood lets the passes average.
  Synthetic s = Make([](int, int) { return Color(0.6f); },
                     [](int, int) { return Color(0.8f, 0.7f, 0.5f); }, kUp, 0.1f);
  for (size_t i = 0; i < s.film.beauty.size(); ++i) {
    s.film.variance[i] = Color(0);
    s.film.sample_count[i] = 2;
  }
  DenoiseOptions own;
  own.spatial_variance_below_spp = 0;
  const double before = Mse(s.film.beauty, s.truth);
  const double with_own = Mse(Denoise(s.film, own), s.truth);
  const double spatial = Mse(Denoise(s.film), s.truth);
  EXPECT_GT(with_own, before / 2) << before << " -> " << with_own;
  EXPECT_LT(spatial, before / 50) << before << " -> " << spatial;
  // From 8 samples on the pixel's own variance stands.
  for (float& n : s.film.sample_count)
    n = 8;
  const auto eight = Denoise(s.film);
  EXPECT_GT(Mse(eight, s.truth), before / 2);
}

TEST(Denoiser, TheFewSampleOptionsKeepKeyEdges) {
  // The preview's parameters, on a black key beside a white one at two samples a pixel.
  Synthetic s = Make([](int x, int) { return Color(x < kSize / 2 ? 0.05f : 0.8f); },
                     [](int, int) { return Color(1); }, kUp, 0.05f);
  for (float& n : s.film.sample_count)
    n = 2;
  const auto out = Denoise(s.film, FewSampleDenoiseOptions());
  for (int y = 0; y < kSize; ++y) {
    for (const int x : {kSize / 2 - 1, kSize / 2}) {
      const size_t i = s.film.Index(x, y);
      EXPECT_NEAR(out[i].y, s.truth[i].y, 0.05) << x << ", " << y;
    }
  }
  EXPECT_LT(Mse(out, s.truth), Mse(s.film.beauty, s.truth) / 20);
}

TEST(Denoiser, KeepsAlbedoEdgesSharp) {
  // A black key beside a white one: albedo 0.05 | 0.8 at x = 32, the same light on both.
  for (const bool halves : kPaths) {
    SCOPED_TRACE(halves ? "half buffers" : "beauty alone");
    const Synthetic s = Make([](int x, int) { return Color(x < kSize / 2 ? 0.05f : 0.8f); },
                             [](int, int) { return Color(1); }, kUp, 0.05f, halves);
    const auto out = Denoise(s.film);
    for (int y = 0; y < kSize; ++y) {
      for (const int x : {kSize / 2 - 1, kSize / 2}) {
        const size_t i = s.film.Index(x, y);
        EXPECT_NEAR(out[i].y, s.truth[i].y, 0.03) << x << ", " << y;
      }
    }
  }
}

TEST(Denoiser, KeepsIrradianceEdgesAtNormalChanges) {
  // A fold: the left half faces the light (irradiance 1), the right half does not (0.1).
  for (const bool halves : kPaths) {
    SCOPED_TRACE(halves ? "half buffers" : "beauty alone");
    const Synthetic s = Make(
        [](int, int) { return Color(0.5f); },
        [](int x, int) { return Color(x < kSize / 2 ? 1.0f : 0.1f); },
        [](int x, int) { return x < kSize / 2 ? Vec3(0, 0, 1) : Vec3(1, 0, 0); }, 0.05f, halves);
    const auto out = Denoise(s.film);
    for (int y = 0; y < kSize; ++y) {
      for (const int x : {kSize / 2 - 1, kSize / 2}) {
        const size_t i = s.film.Index(x, y);
        EXPECT_NEAR(out[i].x, s.truth[i].x, 0.03) << x << ", " << y;
      }
    }
  }
}

TEST(Denoiser, KeepsAHighlightThatTheNoiseCannotExplain) {
  // A 2×2 specular highlight 20 noise deviations above the surface around it.
  auto bright = [](int x, int y) { return x / 2 == 16 && y / 2 == 16; };
  for (const bool halves : kPaths) {
    SCOPED_TRACE(halves ? "half buffers" : "beauty alone");
    const Synthetic s =
        Make([](int, int) { return Color(0.5f); },
             [&](int x, int y) { return Color(bright(x, y) ? 2.0f : 0.2f); }, kUp, 0.05f, halves);
    const auto out = Denoise(s.film);
    const size_t i = s.film.Index(32, 32), j = s.film.Index(36, 32);
    EXPECT_NEAR(out[i].x, s.truth[i].x, 0.1 * s.truth[i].x);
    EXPECT_NEAR(out[j].x, s.truth[j].x, 0.02);
  }
}

TEST(Denoiser, ANoiselessImageIsUnchanged) {
  for (const bool halves : kPaths) {
    SCOPED_TRACE(halves ? "half buffers" : "beauty alone");
    const Synthetic s = Make(
        [](int x, int) { return Color(0.2f + 0.01f * x); },
        [](int x, int y) { return Color(((x / 8 + y / 8) % 2) ? 1.0f : 0.3f); }, kUp, 0, halves);
    const auto out = Denoise(s.film);
    EXPECT_LT(Mse(out, s.truth), 1e-12);
  }
}

TEST(Denoiser, TheRegressionRecoversAHalfCoveredSilhouette) {
  // A bright object (albedo 0.8, irradiance 1) in front of a dark one (albedo 0.2,
  // irradiance 0.5) whose edge column x = 32 is half covered: its albedo, coverage and
  // beauty are the means of the two sides. The regression models the mixed pixel as a linear
  // function of the features, so the denoised edge stays within the noise's 1/4 of truth.
  Synthetic s = Make([](int x, int) { return Color(x < 32    ? 0.8f
                                                   : x == 32 ? 0.5f
                                                             : 0.2f); },
                     [](int x, int) {
                       return Color(x < 32 ? 1.0f : x == 32 ? 0.65f : 0.5f);
                     },
                     kUp, 0.05f, true);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 32; x < kSize; ++x)
      s.film.depth[s.film.Index(x, y)] = x == 32 ? 2.5f : 3;
  }
  const auto out = Denoise(s.film);
  double before = 0, after = 0;
  for (int y = 0; y < kSize; ++y) {
    const size_t i = s.film.Index(32, y);
    before += (s.film.beauty[i].x - s.truth[i].x) * (s.film.beauty[i].x - s.truth[i].x);
    after += (out[i].x - s.truth[i].x) * (out[i].x - s.truth[i].x);
  }
  EXPECT_LT(after, before / 4) << before / kSize << " -> " << after / kSize;
}

TEST(Denoiser, TheVisibilityFeatureKeepsAThinShadow) {
  // A shadow 2 pixels wide across a flat plane (the shadow of a thin rod): light 1, 0.5 in
  // the shadow, where the visibility AOV is 0.5. Albedo, normal and depth do not see it.
  auto shadow = [](int x, int) { return x == 31 || x == 32; };
  // No sample counts: the feature is taken as exact, and the prefilter keeps its step.
  Synthetic s =
      Make([](int, int) { return Color(0.5f); },
           [&](int x, int y) { return Color(shadow(x, y) ? 0.5f : 1.0f); }, kUp, 0.05f, true);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x)
      s.film.visibility[s.film.Index(x, y)] = shadow(x, y) ? 0.5f : 1.0f;
  }
  auto shadow_error = [&](const std::vector<Color>& img) {
    double e = 0;
    for (int y = 0; y < kSize; ++y) {
      for (const int x : {31, 32}) {
        const size_t i = s.film.Index(x, y);
        e += (img[i].x - s.truth[i].x) * (img[i].x - s.truth[i].x);
      }
    }
    return e / (2 * kSize);
  };
  DenoiseOptions without;
  without.visibility_feature = false;
  const double before = shadow_error(s.film.beauty);
  const double with = shadow_error(Denoise(s.film)), no = shadow_error(Denoise(s.film, without));
  std::printf("shadow MSE: noisy %.3g, without the feature %.3g, with it %.3g\n", before, no, with);
  // Measured: 0.00214 noisy, 0.00181 without the feature, 0.00026 with it (0.00060 and 0.00036
  // with the regression tolerance 0.2 of before: 0.4 lets the fit blur a step that no feature
  // explains more).
  EXPECT_LT(with, 0.7 * no);
  EXPECT_LT(with, before / 5);
}

TEST(Denoiser, SameBytesAtAnyThreadCountAndNoNaN) {
  for (const bool halves : kPaths) {
    SCOPED_TRACE(halves ? "half buffers" : "beauty alone");
    Synthetic s = Make([](int, int) { return Color(0.5f); }, [](int, int) { return Color(1); }, kUp,
                       0.2f, halves);
    // Background (nothing hit), a NaN sample and a black albedo must not poison anything.
    for (int x = 0; x < kSize; ++x) {
      const size_t i = s.film.Index(x, 0);
      s.film.depth[i] = 0;
      s.film.normal[i] = Vec3(0);
      s.film.albedo[i] = Color(0);
      s.film.coverage[i] = 0;
    }
    s.film.beauty[s.film.Index(5, 5)] = Color(std::nanf(""));
    if (halves) {
      s.film.beauty_even[s.film.Index(5, 5)] = Color(std::nanf(""));
      s.film.beauty_odd[s.film.Index(7, 5)] = Color(std::numeric_limits<float>::infinity());
      s.film.variance[s.film.Index(7, 5)] = Color(std::nanf(""));
    }
    s.film.albedo[s.film.Index(9, 9)] = Color(0);
    for (size_t i = 0; i < s.film.visibility.size(); ++i)
      s.film.visibility[i] = static_cast<float>(i % 7) / 6;
    DenoiseOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const auto a = Denoise(s.film, one), b = Denoise(s.film, two), again = Denoise(s.film, two);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Color)), 0);
    EXPECT_EQ(std::memcmp(b.data(), again.data(), b.size() * sizeof(Color)), 0);
    for (const Color& c : a)
      ASSERT_TRUE(IsFinite(c));
  }
}

// The path of the film preset's adaptive renders (16..64 spp, target 0.05, shutter open,
// regression denoiser) on two threads with tiles that do not divide the image, a crop, and
// the denoiser on the renderer's film: under the CI's ASan + UBSan build this checks the
// adaptive passes' and the denoiser's indexing; everywhere, that the bytes do not depend on
// the thread count and that nothing non-finite comes out.
TEST(Denoiser, AnAdaptiveBlurredCroppedRenderDenoisesTheSameAtAnyThreadCount) {
  Scene scene;
  testing::BuildDenoiseScene(&scene);
  scene.Commit();
  const Camera camera(testing::DenoiseSceneCamera(), 80, 60);
  RenderOptions o;
  o.width = 37;
  o.height = 29;
  o.crop_x = 21;
  o.crop_y = 17;
  o.spp = 64;
  o.tile_px = 7;
  o.path.max_depth = 4;
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 16;
  o.adaptive.target_relative_error = 0.05f;
  o.shutter.enabled = true;
  std::vector<Color> out[2];
  for (const int threads : {1, 2}) {
    o.threads = threads;
    RenderStats stats;
    const Film film = Render(scene, camera, o, &stats);
    EXPECT_GT(stats.passes, 1);
    EXPECT_GT(stats.mean_spp, 16);
    EXPECT_LT(stats.mean_spp, 64);
    DenoiseOptions d;
    d.threads = threads;
    out[threads - 1] = Denoise(film, d);
    ASSERT_EQ(out[threads - 1].size(), film.beauty.size());
    for (const Color& c : out[threads - 1])
      ASSERT_TRUE(IsFinite(c));
  }
  EXPECT_EQ(std::memcmp(out[0].data(), out[1].data(), out[0].size() * sizeof(Color)), 0);
  // The crop's pixels are those of the whole image.
  RenderOptions whole = o;
  whole.width = 80;
  whole.height = 60;
  whole.crop_x = whole.crop_y = 0;
  whole.adaptive.enabled = false;
  whole.spp = 4;
  RenderOptions part = whole;
  part.width = o.width;
  part.height = o.height;
  part.crop_x = o.crop_x;
  part.crop_y = o.crop_y;
  const Film a = Render(scene, camera, whole), b = Render(scene, camera, part);
  for (int y = 0; y < part.height; ++y) {
    for (int x = 0; x < part.width; ++x) {
      ASSERT_EQ(std::memcmp(&a.beauty[a.Index(x + part.crop_x, y + part.crop_y)],
                            &b.beauty[b.Index(x, y)], sizeof(Color)),
                0)
          << x << ", " << y;
    }
  }
}

// The denoised error of a noiseless film is 0 (both halves denoise to the same image); that
// of a noisy flat one is, in the mean, the denoised output's own error within a factor of 2.
TEST(Denoiser, TheDenoisedErrorIsZeroWithoutNoiseAndTracksTheNoise) {
  const auto albedo = [](int, int) { return Color(0.5f); };
  const auto light = [](int, int) { return Color(1); };
  const Synthetic clean = Make(albedo, light, kUp, 0, true);
  for (const float e : DenoisedRelativeErrors(clean.film, {}, 0.02f))
    ASSERT_EQ(e, 0);
  const Synthetic noisy = Make(albedo, light, kUp, 0.1f, true);
  const std::vector<float> e = DenoisedRelativeErrors(noisy.film, {}, 0);
  const std::vector<Color> out = Denoise(noisy.film);
  double estimated = 0, actual = 0;
  for (size_t i = 0; i < e.size(); ++i) {
    ASSERT_TRUE(std::isfinite(e[i]));
    const double l = Luminance(out[i]), d = l - Luminance(noisy.truth[i]);
    estimated += e[i] * l * e[i] * l;
    actual += d * d;
  }
  EXPECT_GT(estimated, 0);
  EXPECT_GT(estimated, actual / 2) << estimated << " vs " << actual;
  EXPECT_LT(estimated, actual * 2) << estimated << " vs " << actual;
  // Without the half buffers there is nothing to compare.
  const Synthetic single = Make(albedo, light, kUp, 0.1f, false);
  EXPECT_THROW(DenoisedRelativeErrors(single.film, {}, 0.02f), Error);
}

// RenderOptions::adaptive_errors replaces the beauty's error between passes: a pixel goes on
// while an error of its 3×3 neighbourhood is above the target, so errors above it in the
// columns x < 8 alone give spp to the columns x < 9 and min_spp to the rest, in one pass more.
TEST(Denoiser, AdaptiveSamplingFollowsTheGivenErrors) {
  Scene scene;
  testing::BuildDenoiseScene(&scene);
  scene.Commit();
  const Camera camera(testing::DenoiseSceneCamera(), 24, 12);
  RenderOptions o;
  o.width = 24;
  o.height = 12;
  o.spp = 16;
  o.threads = 2;
  o.path.max_depth = 2;
  o.adaptive.enabled = true;
  o.adaptive.min_spp = 4;
  o.adaptive.target_relative_error = 0.5f;
  int calls = 0;
  o.adaptive_errors = [&calls](const Film& f) {
    ++calls;
    std::vector<float> e(f.beauty.size(), 0);
    for (int y = 0; y < f.height; ++y) {
      for (int x = 0; x < 8; ++x)
        e[f.Index(x, y)] = 1;
    }
    return e;
  };
  RenderStats stats;
  const Film film = Render(scene, camera, o, &stats);
  EXPECT_EQ(stats.passes, 3);  // 4, 8 and 16 samples
  EXPECT_EQ(calls, 3);
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x)
      ASSERT_EQ(film.sample_count[film.Index(x, y)], x < 9 ? 16 : 4) << x << ", " << y;
  }
  // The denoiser's own errors drive it without a crash and deterministically.
  const DenoiseOptions d;
  o.adaptive_errors = [&d](const Film& f) { return DenoisedRelativeErrors(f, d, 0.02f); };
  o.adaptive.target_relative_error = 0.05f;
  const Film a = Render(scene, camera, o);
  o.threads = 1;
  const Film b = Render(scene, camera, o);
  EXPECT_EQ(a.sample_count, b.sample_count);
  EXPECT_EQ(std::memcmp(a.beauty.data(), b.beauty.data(), a.beauty.size() * sizeof(Color)), 0);
}

TEST(Denoiser, BadOptionsAreErrors) {
  const Film film(4, 4);
  DenoiseOptions o;
  o.levels = -1;
  EXPECT_THROW(Denoise(film, o), Error);
  o = {};
  o.sigma_luminance = 0;
  EXPECT_THROW(Denoise(film, o), Error);
  o = {};
  o.regression_stride = o.regression_radius + 1;
  EXPECT_THROW(Denoise(film, o), Error);
  o = {};
  o.regression_ridge = 0;
  EXPECT_THROW(Denoise(film, o), Error);
  o = {};
  o.visibility_radius = -1;
  EXPECT_THROW(Denoise(film, o), Error);
  o = {};
  o.visibility_range = 0;
  EXPECT_THROW(Denoise(film, o), Error);
}

TEST(Denoiser, ExrKeepsTheRawBeautyBesideTheDenoisedOne) {
  Synthetic s =
      Make([](int, int) { return Color(0.5f); }, [](int, int) { return Color(1); }, kUp, 0.1f);
  s.film.denoised = Denoise(s.film);
  const auto path = std::filesystem::temp_directory_path() /
                    ("ph_denoiser_" + std::to_string(::getpid()) + ".exr");
  WriteExr(path.string(), s.film, ExrMetadata{});
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec spec = in->spec();
  std::vector<float> px(static_cast<size_t>(kSize) * kSize * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  in->close();
  std::filesystem::remove(path);
  const int r = spec.channelindex("R"), raw = spec.channelindex("raw.R"),
            var = spec.channelindex("variance.R");
  ASSERT_GE(r, 0);
  ASSERT_GE(raw, 0);
  ASSERT_GE(var, 0);
  EXPECT_EQ(spec.channelformat(raw), OIIO::TypeDesc::HALF);
  const size_t i = s.film.Index(7, 9);
  const float* p = &px[i * spec.nchannels];
  EXPECT_NEAR(p[r], s.film.denoised[i].x, 1e-3);
  EXPECT_NEAR(p[raw], s.film.beauty[i].x, 1e-3);
  EXPECT_NEAR(p[var], 0.01f, 1e-6);
  EXPECT_GT(std::abs(p[r] - p[raw]), 1e-3);
}

}  // namespace
}  // namespace ph::raytrace
