// Tests of the render presets loader: the bundled config/render/presets.toml equals the presets
// in code, a user's file changes only what it names, bad files fail at their line and column,
// and the preview's surface skin keeps the walk's colour.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config/scene_config.h"
#include "core/error.h"
#include "raytrace/material.h"
#include "scene/look.h"
#include "tests/test_util.h"

namespace ph::config {
namespace {

using Skin = RenderPreset::Skin;

// The message of parsing `text` as presets.toml (fails the test when it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParseRenderPresets(text, "presets.toml");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(RenderPresets, BundledFileEqualsThePresetsInCode) {
  const RenderPresets file =
      LoadRenderPresets(testing::SourceDir() / "config" / "render" / "presets.toml");
  EXPECT_EQ(RenderPresetsToToml(file), RenderPresetsToToml(DefaultRenderPresets()));
  ASSERT_EQ(file.size(), 4u);
  // Spot checks that the comparison is of real values.
  const RenderPreset& preview = file.at("preview");
  EXPECT_EQ(preview.width, 480);
  EXPECT_EQ(preview.height, 270);
  EXPECT_EQ(preview.spp, 2);
  EXPECT_TRUE(preview.denoise);
  EXPECT_EQ(preview.skin, Skin::kSurface);
  EXPECT_EQ(file.at("film").spp, 24);
  EXPECT_TRUE(file.at("film").denoise);
  EXPECT_EQ(file.at("film").shutter_deg, 180.0);
  EXPECT_EQ(file.at("preview").shutter_deg, 0.0);
  EXPECT_EQ(file.at("film").skin, Skin::kSubsurface);
  EXPECT_EQ(file.at("test").fps, 10.0);
  const RenderPreset& adaptive = file.at("film-adaptive");
  EXPECT_TRUE(adaptive.adaptive.enabled);
  EXPECT_EQ(adaptive.adaptive.mean_spp, 42.0f);
  EXPECT_EQ(adaptive.adaptive_error, RenderPreset::AdaptiveError::kDenoised);
}

TEST(RenderPresets, AFileChangesOnlyTheKeysItNamesAndNewPresetsStartFromPreview) {
  const RenderPresets p = ParseRenderPresets(
      "[film]\nspp = 64\n[film.adaptive]\nenabled = true\n"
      "[draft]\nwidth = 320\nheight = 180\nskin = \"subsurface\"\n",
      "mine.toml");
  const RenderPresets bundled = DefaultRenderPresets();
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p.at("film").spp, 64);
  EXPECT_TRUE(p.at("film").adaptive.enabled);
  EXPECT_EQ(p.at("film").adaptive.min_spp, bundled.at("film").adaptive.min_spp);
  EXPECT_EQ(p.at("film").width, 1920);
  EXPECT_EQ(p.at("film").max_depth, 8);
  const RenderPreset& draft = p.at("draft");
  EXPECT_EQ(draft.width, 320);
  EXPECT_EQ(draft.height, 180);
  EXPECT_EQ(draft.skin, Skin::kSubsurface);
  EXPECT_EQ(draft.spp, bundled.at("preview").spp);
  EXPECT_EQ(draft.denoise, bundled.at("preview").denoise);
  EXPECT_EQ(RenderPresetsToToml({{"preview", p.at("preview")}}),
            RenderPresetsToToml({{"preview", bundled.at("preview")}}));
}

TEST(RenderPresets, WrittenPresetsReadBackTheSame) {
  RenderPresets p = DefaultRenderPresets();
  p["preview"].spp = 8;
  p["preview"].adaptive = {true, 4, 0.05f, 0.01f};
  p["film"].adaptive = {true, 16, 0.02f, 0.1f, 20};
  p["film"].adaptive_error = RenderPreset::AdaptiveError::kDenoised;
  p["test"].skin = Skin::kSurface;
  p["wide"] = p["film"];
  p["wide"].width = 2560;
  const std::string text = RenderPresetsToToml(p);
  const RenderPresets back = ParseRenderPresets(text, "written.toml");
  EXPECT_EQ(RenderPresetsToToml(back), text);
  EXPECT_EQ(back.at("preview").spp, 8);
  EXPECT_EQ(back.at("preview").adaptive.min_spp, 4);
  EXPECT_EQ(back.at("preview").adaptive.target_relative_error, 0.05f);
  EXPECT_EQ(back.at("film").adaptive.mean_spp, 20);
  EXPECT_EQ(back.at("film").adaptive_error, RenderPreset::AdaptiveError::kDenoised);
  EXPECT_EQ(back.at("preview").adaptive_error, RenderPreset::AdaptiveError::kBeauty);
  EXPECT_EQ(back.at("test").skin, Skin::kSurface);
  EXPECT_EQ(back.at("wide").width, 2560);
  EXPECT_EQ(back.at("wide").spp, 24);
}

TEST(RenderPresets, BadFilesFailAtTheirLineAndColumn) {
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {"[preview]\nspp = 0\n", "presets.toml:2:7: preview.spp must be an integer in [1, 65536]"},
      {"[preview]\nwidth = 1.5\n", "presets.toml:2:9: preview.width must be an integer"},
      {"[film]\nsamples = 4\n",
       "presets.toml:2:1: unknown key 'film.samples'; see config/render/presets.toml"},
      {"[preview]\nskin = \"wax\"\n",
       "presets.toml:2:8: preview.skin must be one of \"subsurface\", \"surface\""},
      {"[preview]\ndenoise = 1\n", "presets.toml:2:11: preview.denoise must be true or false"},
      {"[preview.adaptive]\nenabled = true\nmin_spp = 8\n",
       "presets.toml:1:1: preview: adaptive.min_spp must not exceed spp"},
      {"[preview.adaptive]\ntarget_relative_error = 0\n",
       "presets.toml:2:25: preview.adaptive.target_relative_error must lie in"},
      {"[film.adaptive]\nenabled = true\nmean_spp = 8\n",
       "presets.toml:1:1: film: adaptive.mean_spp must be 0 or lie in [adaptive.min_spp, spp]"},
      {"[preview.adaptive]\nerror = \"variance\"\n",
       "presets.toml:2:9: preview.adaptive.error must be one of \"beauty\", \"denoised\", "
       "\"denoised_cv\""},
      {"[preview]\nspp = 64\n[preview.adaptive]\nenabled = true\nerror = \"denoised\"\n",
       "presets.toml:1:1: preview: adaptive.error \"denoised\" needs denoise and "
       "denoise_regression"},
      {"fps = 30\n", "presets.toml:1:7: 'fps' must be a table"},
      {"[preview\nspp = 2\n", "presets.toml:1:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string message = ErrorOf(c.text);
    EXPECT_EQ(message.substr(0, c.message.size()), c.message) << message;
  }
  try {
    LoadRenderPresets("no/such/presets.toml");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/presets.toml"), std::string::npos) << e.what();
  }
}

// The preview's skin: the coat of the skin slot over the diffuse reflectance of its walk, which
// the film render's albedo AOV shows on the hands as (0.625, 0.387, 0.243) (frame 300 of Für
// Elise); other materials pass unchanged.
TEST(RenderPresets, SurfaceSkinKeepsTheWalksColourAndTheCoat) {
  // The measured walk (no skin texture: the default's baked variation is kept as it is, see
  // tests/scene/look_test.cpp).
  scene::MaterialSpec walk = scene::SkinSpec();
  walk.texture = scene::TextureSpec{};
  const scene::MaterialSpec surface = scene::SurfaceSkin(walk);
  EXPECT_EQ(surface.kind, raytrace::MaterialKind::kCoated);
  EXPECT_EQ(surface.roughness, walk.roughness);
  EXPECT_EQ(surface.ior, walk.ior);
  EXPECT_EQ(surface.texture.kind, scene::TextureSpec::Kind::kNone);
  EXPECT_NEAR(surface.base_color.x, 0.625, 0.005);
  EXPECT_NEAR(surface.base_color.y, 0.387, 0.005);
  EXPECT_NEAR(surface.base_color.z, 0.243, 0.005);
  const raytrace::Material m(surface);
  EXPECT_FALSE(m.HasSubsurface());
  const scene::MaterialSpec nail = scene::SurfaceSkin(scene::NailSpec());
  EXPECT_EQ(nail.kind, scene::NailSpec().kind);
  EXPECT_EQ(nail.base_color.x, scene::NailSpec().base_color.x);
}

}  // namespace
}  // namespace ph::config
