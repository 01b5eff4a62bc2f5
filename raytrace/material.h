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
  kSkin,            // skin: a GGX dielectric surface over a subsurface-scattering medium
};

// The medium under a kSkin surface, per channel: scattering and extinction coefficients
// (1/m) and the Henyey–Greenstein anisotropy.
struct SubsurfaceMedium {
  Color sigma_s, sigma_t;
  float g = 0;
};

// Subsurface scattering of kSkin: a random walk (raytrace/subsurface.h) through a homogeneous
// medium under the dielectric surface of `ior` and `roughness`. Scene units are metres.
struct SubsurfaceParams {
  enum class Mode {
    kMeasured,  // sigma_a and sigma_s as given: Jensen et al. 2001 "Skin1" by default
    kArtist,    // the colour (base texture or base_color) and radius_m, as in Cycles
    kNone,      // no subsurface: the coated diffuse base of the other materials
  };
  Mode mode = Mode::kMeasured;
  // Measured: absorption and scattering (σs = σ′s/(1 − g); Skin1's σ′s at g = 0), 1/m.
  Color sigma_a{32, 170, 480};
  Color sigma_s{740, 880, 1010};
  // Artist: the mean free path 1/σt per channel (m); the colour is the multiple-scattering
  // albedo, inverted to the single-scattering one by van de Hulst's mapping. Skin1's radii.
  Color radius_m{1.30e-3f, 0.95e-3f, 0.67e-3f};
  float g = 0;  // in (−1, 1)
};

// What a material is made from. Roughness is the perceptual one in [0, 1]; GGX alpha is its
// square. Colours are linear Rec.709; emission is radiance, W/(m²·sr) per channel.
struct MaterialParams {
  std::string name;
  MaterialKind kind = MaterialKind::kDiffuse;
  std::shared_ptr<const Texture> base;  // null means a constant `base_color`
  Color base_color{0.8f, 0.8f, 0.8f};
  float roughness = 0.5f;
  // When set, the perceptual roughness at a hit is this texture's x (clamped to [0, 1]) instead
  // of `roughness` (skin that is drier on the knuckles than on the pads).
  std::shared_ptr<const Texture> roughness_map;
  float ior = 1.5f;
  Color conductor_eta{0.143f, 0.374f, 1.442f};  // gold (pbrt-v4's metal-Au-eta/k at R, G, B)
  Color conductor_k{3.983f, 2.385f, 1.603f};
  Color emission{0, 0, 0};
  SubsurfaceParams subsurface;  // kSkin only
  // Bump mapping (raytrace/bump.h): when set, the shading normal is tilted by the gradient of
  // bump_scale times this texture's x, a height in metres along the outward normal looked up at
  // the hit's rest position (TextureContext::p_rest), for every lobe and the skin's walk exit.
  // Its gradient is Texture::RestGradient at bump_step_m (m). Meshes without rest positions are
  // not bumped.
  std::shared_ptr<const Texture> bump;
  float bump_scale = 1;
  float bump_step_m = 2e-5f;
};

class Material {
 public:
  // Validates the parameters; throws ph::Error naming the material and the bad value.
  explicit Material(const MaterialParams& params);

  Lobe MakeLobe(const TextureContext& ctx) const;
  const Color& emission() const { return params_.emission; }
  bool IsEmissive() const { return !IsBlack(params_.emission); }
  const MaterialParams& params() const { return params_; }
  bool HasBump() const { return params_.bump != nullptr; }
  // True for kSkin with a subsurface mode: MakeLobe then gives the surface's specular
  // reflection only, and the light it transmits takes a random walk through Medium().
  bool HasSubsurface() const {
    return params_.kind == MaterialKind::kSkin &&
           params_.subsurface.mode != SubsurfaceParams::Mode::kNone;
  }
  SubsurfaceMedium Medium(const TextureContext& ctx) const;
  // The medium's diffuse reflectance (the multiple-scattering albedo), for the albedo AOV.
  Color SubsurfaceAlbedo(const TextureContext& ctx) const;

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
// Skin of colour c (artist mode, Skin1's radii): c = (0.63, 0.38, 0.24) is about Skin1.
MaterialParams Skin(const Color& c);
// Jensen et al. 2001 "Skin1", measured coefficients.
MaterialParams MeasuredSkin();

// Van de Hulst's mapping between the multiple-scattering albedo A of a semi-infinite medium
// and its single-scattering albedo α (d'Eon, "A Hitchhiker's Guide to Multiple Scattering",
// eq. 53.7, as Cycles uses it), per channel, for anisotropy g.
Color SingleScatteringAlbedo(const Color& multiple, float g);
Color MultipleScatteringAlbedo(const Color& single, float g);

// Metal IOR from a normal-incidence reflectance F0 (k = 0 dielectric-style approximation).
Color EtaFromF0(const Color& f0);

}  // namespace ph::raytrace
