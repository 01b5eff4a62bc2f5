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

// The cloth texture: without heather and weave every point is the yarns' mean; with a full
// weave a thread's crown keeps the yarn's colour and its edges go black; a 2/2 twill repeats one
// thread over and one up (its diagonal), and the threads on top alternate every two along a row.
TEST(ClothTexture, WeaveAndHeatherAsDocumented) {
  const Color light(0.2f, 0.3f, 0.4f), dark(0.1f, 0.1f, 0.2f);
  const float pitch = 0.001f;
  auto at = [](float u, float v) { return raytrace::TextureContext{Vec3(0), Vec2{u, v}}; };
  const auto flat = raytrace::MakeClothTexture(light, dark, pitch, 0, 0, 150, 3);
  for (float u : {0.0f, 0.00037f, 0.0123f})
    ExpectColor(flat->Eval(at(u, 0.0071f)), 0.5f * (light + dark), "flat");
  const auto weave = raytrace::MakeClothTexture(light, dark, pitch, 1, 0, 150, 3);
  const Color mean = 0.5f * (light + dark);
  // Cell (0, 0): the warp (along v) is on top; across it (u) its crown is at half a pitch.
  ExpectColor(weave->Eval(at(0.5f * pitch, 0.3f * pitch)), mean, "warp crown");
  EXPECT_LT(raytrace::MaxComponent(weave->Eval(at(0.001f * pitch, 0.3f * pitch))), 0.05f);
  // Cell (2, 0): the weft (along u) is on top; its crown is at half a pitch along v.
  ExpectColor(weave->Eval(at(2.3f * pitch, 0.5f * pitch)), mean, "weft crown");
  EXPECT_LT(raytrace::MaxComponent(weave->Eval(at(2.3f * pitch, 0.001f * pitch))), 0.05f);
  // The twill's diagonal, and the two-by-two rhythm.
  for (float u : {0.2f, 0.7f, 1.4f, 2.9f, 3.6f}) {
    for (float v : {0.1f, 0.45f, 0.8f}) {
      const Color c = weave->Eval(at(u * pitch, v * pitch));
      const Color diagonal = weave->Eval(at((u + 1) * pitch, (v + 1) * pitch));
      ExpectColor(diagonal, c, "diagonal");
      const Color period = weave->Eval(at((u + 4) * pitch, v * pitch));
      ExpectColor(period, c, "period");
    }
  }
  // Heather moves the yarn within [dark, light].
  const auto heathered = raytrace::MakeClothTexture(light, dark, pitch, 0, 1, 150, 3);
  float lo = 1, hi = 0;
  for (int i = 0; i < 400; ++i) {
    const Color c = heathered->Eval(at(0.00137f * i, 0.0021f * (i % 37)));
    EXPECT_GE(c.x, dark.x - 1e-6f);
    EXPECT_LE(c.x, light.x + 1e-6f);
    lo = std::min(lo, c.x);
    hi = std::max(hi, c.x);
  }
  EXPECT_GT(hi - lo, 0.3f * (light.x - dark.x));  // it does vary
  EXPECT_THROW(raytrace::MakeClothTexture(light, dark, 0, 0.5f, 0.5f, 150, 3), Error);
  EXPECT_THROW(raytrace::MakeClothTexture(light, dark, pitch, 1.5f, 0.5f, 150, 3), Error);
}

// A straight arm along −z: v is the distance along it from the shoulder, u the radius times
// the angle from the arm's side, the same on both sides of the top (mirrored, no seam).
TEST(ClothTexture, SleeveCoordinatesAreMetresOfCloth) {
  std::array<BoneSegment, kNumBones> bones;
  bones[2].head = Eigen::Vector3d(0, 0, 0);
  bones[2].tail = Eigen::Vector3d(0, 0, -0.3);
  bones[4].head = bones[2].tail;
  bones[4].tail = Eigen::Vector3d(0, 0, -0.55);
  BodyMesh sleeve;
  const float r = 0.05f;
  // On the side (+x, the arm's side for an axis along −z is axis × up = +x), on the top, on
  // the bottom, and on the top at −x's side mirrored: at 0.1 and at 0.4 along the arm.
  sleeve.positions = {Vec3(r, 0, -0.1f),
                      Vec3(0, r, -0.1f),
                      Vec3(0, -r, -0.4f),
                      Vec3(-r, 0, -0.4f),
                      Vec3(r * 0.6f, r * 0.8f, -0.2f),
                      Vec3(r * 0.6f, -r * 0.8f, -0.2f)};
  sleeve.normals.assign(sleeve.positions.size(), Vec3(0, 1, 0));
  TextureSpec t = SleeveSpec().texture;
  ASSERT_EQ(t.kind, TextureSpec::Kind::kCloth);
  const std::vector<Vec2> uv = SleeveCoordinates(sleeve, bones, t);
  ASSERT_EQ(uv.size(), 6u);
  const float kPi = static_cast<float>(M_PI);
  EXPECT_NEAR(uv[0].x, 0, 1e-6);
  EXPECT_NEAR(uv[0].y, 0.1, 1e-6);
  EXPECT_NEAR(uv[1].x, r * kPi / 2, 1e-6);
  EXPECT_NEAR(uv[2].x, r * kPi / 2, 1e-6);
  EXPECT_NEAR(uv[2].y, 0.4, 1e-6);
  EXPECT_NEAR(uv[3].x, r * kPi, 1e-6);
  EXPECT_NEAR(uv[4].x, uv[5].x, 1e-6);
  EXPECT_NEAR(uv[4].x, r * std::atan2(0.8f, 0.6f), 1e-6);
  t.kind = TextureSpec::Kind::kNone;
  EXPECT_TRUE(SleeveCoordinates(sleeve, bones, t).empty());
}

// A conductor's base colour is its reflectance head-on: the IOR EtaFromF0 makes of it.
TEST(ClothTexture, ConductorSpecsReflectTheirBaseColourHeadOn) {
  for (const MaterialSpec& spec : {SteelSpec(), CopperSpec()}) {
    const raytrace::MaterialParams p = MakeMaterialParams(spec);
    EXPECT_EQ(p.kind, raytrace::MaterialKind::kConductor);
    for (int c = 0; c < 3; ++c) {
      const float eta = p.conductor_eta[c];
      EXPECT_NEAR((eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1)), spec.base_color[c], 1e-5);
      EXPECT_EQ(p.conductor_k[c], 0);
    }
  }
}

TEST(ClothTexture, BadValuesFailAtTheirLineAndColumn) {
  EXPECT_EQ(ErrorOf("[player.sleeve.texture]\nkind = \"cloth\"\nweave_depth = 2\n")
                .rfind("look.toml:3:15: player.sleeve.texture.weave_depth must lie in", 0),
            0u)
      << ErrorOf("[player.sleeve.texture]\nkind = \"cloth\"\nweave_depth = 2\n");
  EXPECT_EQ(ErrorOf("[player.sleeve.texture]\nkind = \"cloth\"\nthread_pitch_m = 0\n")
                .rfind("look.toml:3:18: player.sleeve.texture.thread_pitch_m must lie in", 0),
            0u);
  EXPECT_EQ(ErrorOf("[piano]\nlowest_bichord_pitch = 60\n")
                .rfind("look.toml:1:1: piano: the strings need", 0),
            0u)
      << ErrorOf("[piano]\nlowest_bichord_pitch = 60\n");
  EXPECT_EQ(ErrorOf("[piano]\nhighest_damped_pitch = 120\n").rfind("look.toml:2:24:", 0), 0u);
  EXPECT_EQ(ErrorOf("[cameras.side]\nreach_behind_m = -1\n").rfind("look.toml:2:18:", 0), 0u);
}

}  // namespace
}  // namespace ph::scene
