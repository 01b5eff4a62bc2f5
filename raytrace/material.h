// Materials: validated parameter sets that make a BSDF lobe at each hit.
#pragma once

#include <memory>
#include <string>

#include "raytrace/bsdf.h"
#include "raytrace/texture.h"

namespace ph::raytrace {

enum class MaterialKind {
  kDiffuse,         // Lambertian, albedo from `base`
  kConductor,       // GGX metal with complex IOR conductor_eta + i conductor_k
  kDielectric,      // GGX glass/water interface of IOR `ior`
  kThinDielectric,  // a thin sheet of IOR `ior` (windows, film)
  kCoated,          // GGX clear coat of IOR `ior` over a diffuse `base` (lacquer, plastic)
  kSkin,            // slot for skin: a coated base for now; subsurface comes later
};

// What a material is made from. Roughness is the perceptual one in [0, 1]; GGX alpha is its
// square. Colours are linear Rec.709; emission is radiance, W/(m²·sr) per channel.
struct MaterialParams {
  std::string name;
  MaterialKind kind = MaterialKind::kDiffuse;
  std::shared_ptr<const Texture> base;  // null means a constant `base_color`
  Color base_color{0.8f, 0.8f, 0.8f};
  float roughness = 0.5f;
  float ior = 1.5f;
  Color conductor_eta{0.143f, 0.374f, 1.442f};  // gold (pbrt-v4's metal-Au-eta/k at R, G, B)
  Color conductor_k{3.983f, 2.385f, 1.603f};
  Color emission{0, 0, 0};
};

class Material {
 public:
  // Validates the parameters; throws ph::Error naming the material and the bad value.
  explicit Material(const MaterialParams& params);

  Lobe MakeLobe(const TextureContext& ctx) const;
  const Color& emission() const { return params_.emission; }
  bool IsEmissive() const { return !IsBlack(params_.emission); }
  const MaterialParams& params() const { return params_; }

 private:
  // The base colour of the lobe: the texture's value, or base_color when there is no texture
  // (looked up without the virtual call, a profile hot spot at one hit per path vertex).
  Color Base(const TextureContext& ctx) const {
    return constant_base_ ? params_.base_color : params_.base->Eval(ctx);
  }

  MaterialParams params_;
  bool constant_base_ = false;
  float alpha_ = 0;
  float fbar_internal_ = 0;
};

// Presets for the piano and the studio.
MaterialParams PianoLacquer();            // black high-gloss polyester over a near-black base
MaterialParams IvoryKey();                // white key: smooth coat over a warm, faintly noisy white
MaterialParams EbonyKey();                // black key: satin coat over dark grained wood
MaterialParams Wood(const Vec3& center);  // varnished wood grain
MaterialParams GlossyPlastic(const Color& c);
MaterialParams Skin(const Color& c);

// Metal IOR from a normal-incidence reflectance F0 (k = 0 dielectric-style approximation).
Color EtaFromF0(const Color& f0);

}  // namespace ph::raytrace
