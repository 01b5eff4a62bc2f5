// Tests of the scene look loader: the bundled default.toml equals the defaults in code, the
// writer's output reads back to the same options, and bad files fail at their line and column.
#include "config/scene_config.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "tests/test_util.h"

namespace ph::config {
namespace {

std::filesystem::path DefaultFile() {
  return testing::SourceDir() / "config" / "scene" / "default.toml";
}

// The error's location and message of parsing `text` (fails the test when it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParseSceneOptions(text, "look.toml", ".");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(SceneConfig, BundledDefaultEqualsTheDefaultsInCode) {
  const scene::SceneOptions file = LoadSceneOptions(DefaultFile());
  EXPECT_EQ(SceneOptionsToToml(file), SceneOptionsToToml(DefaultSceneOptions()));
  // Spot checks that the comparison is of real values.
  EXPECT_EQ(file.piano.white_bevel_m, 0.001);
  EXPECT_EQ(file.piano.ivory.kind, raytrace::MaterialKind::kCoated);
  EXPECT_EQ(file.cameras.closeup_right.azimuth_deg,
            DefaultSceneOptions().cameras.closeup_right.azimuth_deg);
}

TEST(SceneConfig, WrittenOptionsReadBackTheSame) {
  scene::SceneOptions o = DefaultSceneOptions();
  o.piano.white_bevel_m = 0.0007;
  o.piano.felt.base_color = {0.1f, 0.2f, 0.3f};
  o.piano.ebony.texture.kind = scene::TextureSpec::Kind::kNoise;
  o.studio.key.radiance = {12.5f, 11, 10};
  o.studio.rim.enabled = false;
  o.studio.environment.zenith = {0.1f, 0.1f, 0.2f};
  o.cameras.side.elevation_deg = 21.5;
  o.cameras.margin_semitones = 5;
  o.skin.base_color = {0.5f, 0.3f, 0.2f};
  const std::string text = SceneOptionsToToml(o);
  const scene::SceneOptions back = ParseSceneOptions(text, "written.toml", ".");
  EXPECT_EQ(SceneOptionsToToml(back), text);
  EXPECT_EQ(back.piano.white_bevel_m, 0.0007);
  EXPECT_EQ(back.piano.felt.base_color.y, 0.2f);
  EXPECT_EQ(back.piano.ebony.texture.kind, scene::TextureSpec::Kind::kNoise);
  EXPECT_FALSE(back.studio.rim.enabled);
  EXPECT_EQ(back.studio.key.radiance.x, 12.5f);
  EXPECT_EQ(back.cameras.side.elevation_deg, 21.5);
  EXPECT_EQ(back.cameras.margin_semitones, 5);
  EXPECT_EQ(back.skin.base_color.x, 0.5f);
}

TEST(SceneConfig, MissingKeysKeepTheDefaults) {
  const scene::SceneOptions o = ParseSceneOptions(
      "[piano.felt]\nbase_color = [0.5, 0.0, 0.1]\n[cameras.player]\nfov_y_deg = 50\n",
      "small.toml", ".");
  EXPECT_EQ(o.piano.felt.base_color.x, 0.5f);
  EXPECT_EQ(o.cameras.player.fov_y_deg, 50);
  scene::SceneOptions expected = DefaultSceneOptions();
  expected.piano.felt.base_color = {0.5f, 0.0f, 0.1f};
  expected.cameras.player.fov_y_deg = 50;
  EXPECT_EQ(SceneOptionsToToml(o), SceneOptionsToToml(expected));
}

TEST(SceneConfig, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ErrorOf("[piano]\nwhite_bevel = 0.001\n")
                .rfind("look.toml:2:1: unknown key 'piano.white_bevel'", 0),
            0u)
      << ErrorOf("[piano]\nwhite_bevel = 0.001\n");
  EXPECT_EQ(ErrorOf("[piano]\n  white_bevel_m = \"big\"\n").rfind("look.toml:2:19:", 0), 0u);
  EXPECT_EQ(ErrorOf("[piano.ivory]\nroughness = 2\n").rfind("look.toml:2:13:", 0), 0u);
  EXPECT_EQ(ErrorOf("[piano.ivory]\nkind = \"metal\"\n").rfind("look.toml:2:8:", 0), 0u);
  EXPECT_EQ(ErrorOf("[piano.ivory]\nbase_color = [1, 2]\n").rfind("look.toml:2:14:", 0), 0u);
  EXPECT_EQ(
      ErrorOf("[studio.key]\ncentre_m = [0, 1, 0]\naim_m = [0, 1, 0]\n").rfind("look.toml:1:1:", 0),
      0u);
  EXPECT_EQ(ErrorOf("[cameras.side]\nelevation_deg = 95\n").rfind("look.toml:2:17:", 0), 0u);
  EXPECT_EQ(ErrorOf("[cameras.top]\nfov_y_deg = 30\n").rfind("look.toml:1:10:", 0), 0u);
  EXPECT_EQ(ErrorOf("[piano\n").rfind("look.toml:1:", 0), 0u);
  EXPECT_EQ(ErrorOf("[piano.ivory.texture]\nkind = \"image\"\npath = \"missing.png\"\n")
                .rfind("look.toml:1:1:", 0),
            0u);
  EXPECT_THROW(LoadSceneOptions(testing::SourceDir() / "config" / "scene" / "absent.toml"), Error);
}

TEST(SceneConfig, RelativePathsAreTakenFromTheFilesFolder) {
  const scene::SceneOptions o = ParseSceneOptions(
      "[studio.environment]\nmap = \"maps/studio.exr\"\n", "look.toml", "some/dir");
  EXPECT_EQ(o.studio.environment.map,
            (std::filesystem::path("some/dir") / "maps/studio.exr").string());
}

}  // namespace
}  // namespace ph::config
