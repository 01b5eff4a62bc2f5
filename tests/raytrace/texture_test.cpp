// Textures: image files through OpenImageIO (sRGB decoding, bilinear lookups, wrapping),
// procedural noise and wood, and environment maps read from EXR files.
#include "raytrace/texture.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "core/error.h"
#include "raytrace/image_io.h"
#include "raytrace/light.h"

namespace ph::raytrace {
namespace {

namespace fs = std::filesystem;

TEST(Texture, ImageFileIsDecodedAndFilteredBilinearly) {
  const fs::path png =
      fs::temp_directory_path() / ("ph_texture_test_" + std::to_string(::getpid()) + ".png");
  // 2×1: white on the left, black on the right (sRGB 8-bit).
  WritePng(png.string(), 2, 1, {255, 255, 255, 0, 0, 0});
  const auto tex = LoadImageTexture(png.string());
  EXPECT_NEAR(tex->Eval({Vec3(0), {0.25f, 0.5f}}).x, 1, 1e-5);
  EXPECT_NEAR(tex->Eval({Vec3(0), {0.75f, 0.5f}}).x, 0, 1e-5);
  // Halfway between texel centres; and u repeats.
  EXPECT_NEAR(tex->Eval({Vec3(0), {0.5f, 0.5f}}).x, 0.5f, 1e-5);
  EXPECT_NEAR(tex->Eval({Vec3(0), {1.25f, 0.5f}}).x, 1, 1e-5);
  fs::remove(png);
  // sRGB 128 is linear 0.2158.
  WritePng(png.string(), 1, 1, {128, 128, 128});
  EXPECT_NEAR(LoadImageTexture(png.string())->Eval({Vec3(0), {0.5f, 0.5f}}).y, 0.2158f, 1e-3);
  fs::remove(png);
  EXPECT_THROW(LoadImageTexture("no/such/texture.png"), Error);
}

TEST(Texture, ProceduralTexturesStayBetweenTheirColours) {
  const auto noise = MakeNoiseTexture(Color(0.1f), Color(0.9f), 20, 4);
  const auto wood =
      MakeWoodTexture(Color(0.6f, 0.4f, 0.2f), Color(0.2f, 0.1f, 0.05f), Vec3(0), 0.01f);
  float lo = 1, hi = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(0.013f * i, 0.007f * i, -0.011f * i);
    const float n = noise->Eval({p, {}}).x;
    EXPECT_GE(n, 0.1f - 1e-6f);
    EXPECT_LE(n, 0.9f + 1e-6f);
    const Color w = wood->Eval({p, {}});
    EXPECT_GE(w.x, 0.2f - 1e-6f);
    EXPECT_LE(w.x, 0.6f + 1e-6f);
    lo = std::min(lo, n);
    hi = std::max(hi, n);
  }
  EXPECT_GT(hi - lo, 0.3f) << "noise must vary";
  // Deterministic: the same point gives the same value.
  EXPECT_EQ(noise->Eval({Vec3(0.3f), {}}).x, noise->Eval({Vec3(0.3f), {}}).x);
  EXPECT_THROW(MakeNoiseTexture(Color(0), Color(1), -1, 2), Error);
  EXPECT_THROW(MakeWoodTexture(Color(0), Color(1), Vec3(0), 0), Error);
}

TEST(Texture, EnvironmentMapFromAnExrFile) {
  const fs::path exr =
      fs::temp_directory_path() / ("ph_env_test_" + std::to_string(::getpid()) + ".exr");
  // 4×2 map: the upper row bright, the lower row dark.
  std::vector<Color> rgb(8, Color(0.1f));
  for (int x = 0; x < 4; ++x)
    rgb[x] = Color(2, 3, 4);
  WriteRgbExr(exr.string(), 4, 2, rgb);
  const auto env = LoadEnvironmentMap(exr.string(), 0.5f);
  EXPECT_NEAR(env->Le({0, 1, 0}, {}).z, 2, 1e-3);
  EXPECT_NEAR(env->Le({0, -1, 0}, {}).x, 0.05f, 1e-3);
  fs::remove(exr);
}

}  // namespace
}  // namespace ph::raytrace
