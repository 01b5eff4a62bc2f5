// Material presets of the piano and the player, and the spec → MaterialParams mapping.
#include "scene/look.h"

#include "core/error.h"
#include "raytrace/texture.h"

namespace ph::scene {

using raytrace::MaterialKind;

raytrace::MaterialParams MakeMaterialParams(const MaterialSpec& spec) {
  raytrace::MaterialParams p;
  p.name = spec.name;
  p.kind = spec.kind;
  p.base_color = spec.base_color;
  p.roughness = spec.roughness;
  p.ior = spec.ior;
  p.emission = spec.emission;
  const TextureSpec& t = spec.texture;
  switch (t.kind) {
    case TextureSpec::Kind::kNone:
      break;
    case TextureSpec::Kind::kNoise:
      if (!(t.frequency_per_m > 0) || t.octaves < 1 || t.octaves > 12) {
        throw Error("material \"" + spec.name +
                    "\": a noise texture needs frequency_per_m > 0 and 1..12 octaves");
      }
      p.base = raytrace::MakeNoiseTexture(t.a, t.b, t.frequency_per_m, t.octaves);
      break;
    case TextureSpec::Kind::kWood:
      if (!(t.ring_spacing_m > 0)) {
        throw Error("material \"" + spec.name + "\": a wood texture needs ring_spacing_m > 0");
      }
      p.base = raytrace::MakeWoodTexture(t.a, t.b, t.center, t.ring_spacing_m);
      break;
    case TextureSpec::Kind::kImage:
      p.base = raytrace::LoadImageTexture(t.path);
      break;
  }
  return p;
}

MaterialSpec::operator raytrace::MaterialParams() const {
  return MakeMaterialParams(*this);
}

MaterialSpec SurfaceSkin(const MaterialSpec& skin) {
  if (skin.kind != MaterialKind::kSkin) return skin;
  const raytrace::Material walk(MakeMaterialParams(skin));
  MaterialSpec s = skin;
  s.kind = MaterialKind::kCoated;
  // MakeMaterialParams gives the walk measured coefficients, which ignore the base colour
  // and texture: its reflectance is one colour.
  s.base_color = walk.SubsurfaceAlbedo(raytrace::TextureContext{});
  s.texture = TextureSpec{};
  return s;
}

// The key tops: a thin clear coat over a warm white, mottled at the scale of a few mm (aged
// acrylic "ivory"); a bit rougher than the raytrace preset so that the softboxes spread.
MaterialSpec IvorySpec() {
  MaterialSpec s;
  s.name = "ivory";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.80f, 0.77f, 0.68f};
  s.texture.kind = TextureSpec::Kind::kNoise;
  s.texture.a = {0.79f, 0.76f, 0.67f};
  s.texture.b = {0.83f, 0.80f, 0.72f};
  s.texture.frequency_per_m = 150;
  s.texture.octaves = 3;
  s.roughness = 0.22f;
  s.ior = 1.5f;
  return s;
}

MaterialSpec EbonySpec() {
  MaterialSpec s;
  s.name = "ebony";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.02f, 0.018f, 0.017f};
  s.texture.kind = TextureSpec::Kind::kWood;
  s.texture.a = {0.035f, 0.03f, 0.028f};
  s.texture.b = {0.012f, 0.01f, 0.01f};
  s.texture.ring_spacing_m = 0.0015f;
  s.roughness = 0.14f;
  s.ior = 1.5f;
  return s;
}

MaterialSpec LacquerSpec() {
  MaterialSpec s;
  s.name = "lacquer";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.008f, 0.008f, 0.009f};
  s.roughness = 0.05f;
  s.ior = 1.55f;
  return s;
}

MaterialSpec FeltSpec() {
  MaterialSpec s;
  s.name = "felt";
  s.kind = MaterialKind::kDiffuse;
  s.base_color = {0.19f, 0.014f, 0.02f};
  s.roughness = 1;
  return s;
}

MaterialSpec KeyBedSpec() {
  MaterialSpec s;
  s.name = "key bed";
  s.kind = MaterialKind::kDiffuse;
  s.base_color = {0.025f, 0.02f, 0.018f};
  s.roughness = 1;
  return s;
}

MaterialSpec SkinSpec() {
  MaterialSpec s;
  s.name = "skin";
  s.kind = MaterialKind::kSkin;
  s.base_color = {0.62f, 0.42f, 0.33f};
  s.roughness = 0.55f;
  s.ior = 1.4f;
  return s;
}

MaterialSpec NailSpec() {
  MaterialSpec s;
  s.name = "nail";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.72f, 0.52f, 0.47f};
  s.roughness = 0.25f;
  s.ior = 1.5f;
  return s;
}

MaterialSpec SleeveSpec() {
  MaterialSpec s;
  s.name = "sleeve";
  s.kind = MaterialKind::kDiffuse;
  s.base_color = {0.035f, 0.045f, 0.075f};
  s.roughness = 1;
  return s;
}

MaterialSpec FloorSpec() {
  MaterialSpec s;
  s.name = "floor";
  s.kind = MaterialKind::kDiffuse;
  s.base_color = {0.02f, 0.019f, 0.018f};
  s.roughness = 1;
  return s;
}

}  // namespace ph::scene
