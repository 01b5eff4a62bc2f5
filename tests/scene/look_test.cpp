// Tests of the look's baked skin and nail detail: the coordinates a skin texture reads peak at
// the knuckles and fingertips and on the palm's side, the textures map them to the documented
// colours and roughness, and bad values in the TOML fail at their line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config/scene_config.h"
#include "core/error.h"
#include "raytrace/material.h"
#include "raytrace/texture.h"
#include "scene/look.h"

namespace ph::scene {
namespace {

using raytrace::Color;
using raytrace::Vec2;
using raytrace::Vec3;

void ExpectColor(const Color& got, const Color& want, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, 1e-6f) << what;
  EXPECT_NEAR(got.y, want.y, 1e-6f) << what;
  EXPECT_NEAR(got.z, want.z, 1e-6f) << what;
}

// Bones far from the origin, except the index finger's PIP knuckle (joint 13) and the little
// finger's tip (the tail of joint 26).
std::array<BoneSegment, kNumBones> Bones() {
  std::array<BoneSegment, kNumBones> bones;
  for (BoneSegment& b : bones) {
    b.head = Eigen::Vector3d(5, 5, 5);
    b.tail = Eigen::Vector3d(5, 5, 6);
  }
  bones[13].head = Eigen::Vector3d(0, 0, 0);
  bones[26].tail = Eigen::Vector3d(1, 0, 0);
  return bones;
}

TEST(SkinDetail, FlushPeaksAtKnucklesAndTipsAndThePalmIsPale) {
  TextureSpec t = SkinSpec().texture;
  t.mottle = 0;
  t.palm = 0.8f;
  BodyMesh mesh;
  const float r = t.knuckle_radius_m;
  // On the knuckle facing up; one radius from it facing up; facing down (the palm's side) at
  // the knuckle; on the fingertip; far from everything facing sideways.
  mesh.positions = {Vec3(0, 0, 0), Vec3(r, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5f, 0, 0)};
  mesh.normals = {Vec3(0, 1, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(1, 0, 0), Vec3(1, 0, 0)};
  const std::vector<Vec2> uv = SkinDetailCoordinates(mesh, Bones(), t);
  ASSERT_EQ(uv.size(), 5u);
  EXPECT_NEAR(uv[0].x, 1, 1e-6);
  EXPECT_NEAR(uv[1].x, std::exp(-0.5f), 1e-5);  // a Gaussian of radius r
  EXPECT_NEAR(uv[2].x, 0.4, 1e-5);              // the palm's side flushes less
  EXPECT_NEAR(uv[3].x, 1, 1e-6);
  EXPECT_NEAR(uv[4].x, 0, 1e-6);
  EXPECT_NEAR(uv[0].y, 0, 1e-6);
  EXPECT_NEAR(uv[2].y, 0.8, 1e-6);
  EXPECT_NEAR(uv[4].y, 0, 1e-6);
  // Mottling adds up to `mottle`, and stays in [0, 1].
  t.mottle = 0.5f;
  const std::vector<Vec2> mottled = SkinDetailCoordinates(mesh, Bones(), t);
  EXPECT_GE(mottled[4].x, 0);
  EXPECT_LE(mottled[4].x, 0.5);
  EXPECT_EQ(mottled[0].x, 1);
  // Another texture kind bakes nothing.
  t.kind = TextureSpec::Kind::kNoise;
  EXPECT_TRUE(SkinDetailCoordinates(mesh, Bones(), t).empty());
}

TEST(SkinDetail, NailCoordinatesRunFromCuticleToFreeEdge) {
  BodyMesh nail;
  nail.positions = {Vec3(0.2f, 0.1f, 0), Vec3(0.2f, 0.6f, 0.3f), Vec3(0.2f, 0.35f, -0.1f)};
  BoneSegment bone;
  bone.head = Eigen::Vector3d(0, 0, 0);
  bone.tail = Eigen::Vector3d(0, 2, 0);
  const std::vector<Vec2> uv = NailCoordinates(nail, bone);
  ASSERT_EQ(uv.size(), 3u);
  EXPECT_NEAR(uv[0].x, 0, 1e-6);
  EXPECT_NEAR(uv[1].x, 1, 1e-6);
  EXPECT_NEAR(uv[2].x, 0.5, 1e-6);
}

TEST(SkinDetail, TexturesGiveTheDocumentedColoursAndRoughness) {
  const MaterialSpec skin = SkinSpec();
  const raytrace::MaterialParams p = MakeMaterialParams(skin);
  ASSERT_TRUE(p.base && p.roughness_map);
  EXPECT_EQ(p.subsurface.mode, raytrace::SubsurfaceParams::Mode::kArtist);
  auto at = [](float u, float v) { return raytrace::TextureContext{Vec3(0), Vec2{u, v}}; };
  ExpectColor(p.base->Eval(at(0, 0)), skin.base_color, "base");
  ExpectColor(p.base->Eval(at(1, 0)), skin.texture.a, "flushed");
  ExpectColor(p.base->Eval(at(0, 1)), skin.texture.b, "pale");
  ExpectColor(p.base->Eval(at(0.5f, 0)), 0.5f * (skin.base_color + skin.texture.a), "half");
  const float rv = skin.texture.roughness_variation;
  EXPECT_NEAR(p.roughness_map->Eval(at(0.5f, 0)).x, skin.roughness, 1e-6);
  EXPECT_NEAR(p.roughness_map->Eval(at(1, 0)).x, skin.roughness * (1 + rv), 1e-6);
  EXPECT_NEAR(p.roughness_map->Eval(at(0, 0)).x, skin.roughness * (1 - rv), 1e-6);
  // The walk's albedo is the texture's colour; the surface preview keeps the texture.
  const raytrace::Material walk(p);
  ExpectColor(walk.SubsurfaceAlbedo(at(1, 0)), skin.texture.a, "albedo");
  const MaterialSpec surface = SurfaceSkin(skin);
  EXPECT_EQ(surface.kind, raytrace::MaterialKind::kCoated);
  EXPECT_EQ(surface.texture.kind, TextureSpec::Kind::kSkin);

  const MaterialSpec nail = NailSpec();
  const raytrace::MaterialParams n = MakeMaterialParams(nail);
  ASSERT_TRUE(n.base);
  ExpectColor(n.base->Eval(at(0, 0)), nail.texture.b, "lunula");
  ExpectColor(n.base->Eval(at(0.5f, 0)), nail.base_color, "bed");
  ExpectColor(n.base->Eval(at(1, 0)), nail.texture.a, "free edge");
}

std::string ErrorOf(const std::string& text) {
  try {
    config::ParseSceneOptions(text, "look.toml", ".");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(SkinDetail, BadValuesFailAtTheirLineAndColumn) {
  EXPECT_EQ(ErrorOf("[player.skin.texture]\nkind = \"skin\"\nmottle = 1.5\n")
                .rfind("look.toml:3:10: player.skin.texture.mottle must lie in", 0),
            0u)
      << ErrorOf("[player.skin.texture]\nkind = \"skin\"\nmottle = 1.5\n");
  EXPECT_EQ(ErrorOf("[player.nail.texture]\nkind = \"nail\"\nlunula_end = 0.9\n")
                .rfind("look.toml:1:1: player.nail: material \"nail\": a nail texture", 0),
            0u)
      << ErrorOf("[player.nail.texture]\nkind = \"nail\"\nlunula_end = 0.9\n");
  EXPECT_EQ(ErrorOf("[piano]\ntail_width_m = 0.05\n").rfind("look.toml:1:1: piano: the grand", 0),
            0u)
      << ErrorOf("[piano]\ntail_width_m = 0.05\n");
}

}  // namespace
}  // namespace ph::scene
