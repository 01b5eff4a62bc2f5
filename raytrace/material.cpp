// Material validation, per-hit lobes and the presets for piano and studio surfaces.
#include "raytrace/material.h"

#include "core/error.h"

namespace ph::raytrace {
namespace {

bool InUnit(float v) {
  return v >= 0 && v <= 1;
}
bool ColorInUnit(const Color& c) {
  return InUnit(c.x) && InUnit(c.y) && InUnit(c.z);
}

[[noreturn]] void Bad(const MaterialParams& p, const std::string& what) {
  throw Error("material \"" + p.name + "\": " + what);
}

}  // namespace

Material::Material(const MaterialParams& params) : params_(params) {
  const MaterialParams& p = params_;
  if (!ColorInUnit(p.base_color)) Bad(p, "base colour must lie in [0, 1]");
  if (!InUnit(p.roughness)) Bad(p, "roughness must lie in [0, 1]");
  if (!(p.ior >= 1 && p.ior <= 4)) Bad(p, "IOR must lie in [1, 4]");
  if (!IsFinite(p.emission) || MinComponent(p.emission) < 0) {
    Bad(p, "emission must be finite and non-negative");
  }
  if (p.kind == MaterialKind::kConductor &&
      (MinComponent(p.conductor_eta) <= 0 || MinComponent(p.conductor_k) < 0 ||
       !IsFinite(p.conductor_eta) || !IsFinite(p.conductor_k))) {
    Bad(p, "conductor eta must be positive and k non-negative");
  }
  constant_base_ = !params_.base;
  if (!params_.base) params_.base = MakeConstantTexture(p.base_color);
  alpha_ = p.roughness * p.roughness;
  fbar_internal_ = InternalFresnelAverage(p.ior);
}

Lobe Material::MakeLobe(const TextureContext& ctx) const {
  const TrowbridgeReitz distrib(alpha_, alpha_);
  switch (params_.kind) {
    case MaterialKind::kDiffuse: {
      return DiffuseLobe{Base(ctx)};
    }
    case MaterialKind::kConductor: {
      return ConductorLobe{distrib, params_.conductor_eta, params_.conductor_k};
    }
    case MaterialKind::kDielectric: {
      return DielectricLobe{distrib, params_.ior};
    }
    case MaterialKind::kThinDielectric: {
      return ThinDielectricLobe{params_.ior};
    }
    case MaterialKind::kCoated:
    case MaterialKind::kSkin: {
      // Textures may exceed [0, 1] (HDR files); keep the base physically plausible.
      const Color base = Min(Max(Base(ctx), Color(0)), Color(1));
      return CoatedLobe{distrib, params_.ior, base, fbar_internal_};
    }
  }
  return DiffuseLobe{Color(0.5f)};
}

MaterialParams PianoLacquer() {
  MaterialParams p;
  p.name = "piano lacquer";
  p.kind = MaterialKind::kCoated;
  p.base_color = {0.01f, 0.01f, 0.012f};
  p.roughness = 0.05f;
  p.ior = 1.55f;
  return p;
}

MaterialParams IvoryKey() {
  MaterialParams p;
  p.name = "ivory key";
  p.kind = MaterialKind::kCoated;
  p.base = MakeNoiseTexture({0.80f, 0.77f, 0.68f}, {0.86f, 0.84f, 0.77f}, 300, 3);
  p.roughness = 0.15f;
  p.ior = 1.5f;
  return p;
}

MaterialParams EbonyKey() {
  MaterialParams p;
  p.name = "ebony key";
  p.kind = MaterialKind::kCoated;
  p.base = MakeWoodTexture({0.035f, 0.03f, 0.028f}, {0.012f, 0.01f, 0.01f}, Vec3(0), 0.0015f);
  p.roughness = 0.3f;
  p.ior = 1.5f;
  return p;
}

MaterialParams Wood(const Vec3& center) {
  MaterialParams p;
  p.name = "wood";
  p.kind = MaterialKind::kCoated;
  p.base = MakeWoodTexture({0.45f, 0.27f, 0.13f}, {0.22f, 0.11f, 0.05f}, center, 0.02f);
  p.roughness = 0.2f;
  p.ior = 1.5f;
  return p;
}

MaterialParams GlossyPlastic(const Color& c) {
  MaterialParams p;
  p.name = "glossy plastic";
  p.kind = MaterialKind::kCoated;
  p.base_color = c;
  p.roughness = 0.1f;
  p.ior = 1.49f;
  return p;
}

MaterialParams Skin(const Color& c) {
  MaterialParams p;
  p.name = "skin";
  p.kind = MaterialKind::kSkin;
  p.base_color = c;
  p.roughness = 0.55f;
  p.ior = 1.4f;
  return p;
}

Color EtaFromF0(const Color& f0) {
  auto one = [](float f) {
    const float s = std::sqrt(std::clamp(f, 0.0f, 0.999f));
    return (1 + s) / (1 - s);
  };
  return {one(f0.x), one(f0.y), one(f0.z)};
}

}  // namespace ph::raytrace
