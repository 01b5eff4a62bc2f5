// Material validation, per-hit lobes and the presets for piano and studio surfaces.
#include "raytrace/material.h"

#include <algorithm>
#include <cmath>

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
  if (p.kind == MaterialKind::kSkin) {
    const SubsurfaceParams& ss = p.subsurface;
    if (!(ss.g > -1 && ss.g < 1)) Bad(p, "subsurface anisotropy must lie in (-1, 1)");
    if (ss.mode == SubsurfaceParams::Mode::kMeasured &&
        !(IsFinite(ss.sigma_a) && IsFinite(ss.sigma_s) && MinComponent(ss.sigma_a) >= 0 &&
          MinComponent(ss.sigma_s) >= 0 && MinComponent(ss.sigma_a + ss.sigma_s) > 0)) {
      Bad(p, "subsurface coefficients must be finite, non-negative, with positive extinction");
    }
    if (ss.mode == SubsurfaceParams::Mode::kArtist &&
        !(IsFinite(ss.radius_m) && MinComponent(ss.radius_m) > 0)) {
      Bad(p, "subsurface radii must be positive (m)");
    }
  }
  if (p.bump && !(std::isfinite(p.bump_scale) && p.bump_step_m > 0 && p.bump_step_m < 0.01f)) {
    Bad(p, "bump needs a finite scale and a difference step in (0, 0.01) m");
  }
  constant_base_ = !params_.base;
  if (!params_.base) params_.base = MakeConstantTexture(p.base_color);
  alpha_ = p.roughness * p.roughness;
  fbar_internal_ = InternalFresnelAverage(p.ior);
}

Lobe Material::MakeLobe(const TextureContext& ctx) const {
  float alpha = alpha_;
  if (params_.roughness_map) {
    const float r = std::clamp(params_.roughness_map->Eval(ctx).x, 0.0f, 1.0f);
    alpha = r * r;
  }
  const TrowbridgeReitz distrib(alpha, alpha);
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
    case MaterialKind::kSkin:
      // The oily surface layer: GGX reflection with the dielectric Fresnel (k = 0); what it
      // transmits enters the medium (raytrace/subsurface.h).
      if (HasSubsurface()) return ConductorLobe{distrib, Color(params_.ior), Color(0)};
      [[fallthrough]];
    case MaterialKind::kCoated: {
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
  p.subsurface.mode = SubsurfaceParams::Mode::kArtist;
  return p;
}

MaterialParams MeasuredSkin() {
  MaterialParams p = Skin(Color(0.63f, 0.38f, 0.24f));
  p.name = "measured skin";
  p.subsurface.mode = SubsurfaceParams::Mode::kMeasured;
  return p;
}

Color SingleScatteringAlbedo(const Color& a, float g) {
  Color alpha;
  for (int c = 0; c < 3; ++c) {
    const float x = std::clamp(a[c], 0.0f, 0.999f);
    const float s = 4.09712f + 4.20863f * x - std::sqrt(9.59217f + 41.6808f * x + 17.7126f * x * x);
    alpha[c] = std::min((1 - s * s) / (1 - g * s * s), 0.999999f);
  }
  return alpha;
}

Color MultipleScatteringAlbedo(const Color& alpha, float g) {
  Color a;
  for (int c = 0; c < 3; ++c) {
    // The inverse of the mapping above: s = √((1 − α) / (1 − g α)).
    const float al = std::clamp(alpha[c], 0.0f, 1.0f);
    const float s = std::sqrt((1 - al) / (1 - g * al));
    a[c] = (1 - s) * (1 - 0.139f * s) / (1 + 1.17f * s);
  }
  return a;
}

SubsurfaceMedium Material::Medium(const TextureContext& ctx) const {
  const SubsurfaceParams& ss = params_.subsurface;
  if (ss.mode == SubsurfaceParams::Mode::kArtist) {
    const Color sigma_t = Color(1) / ss.radius_m;
    return {SingleScatteringAlbedo(Base(ctx), ss.g) * sigma_t, sigma_t, ss.g};
  }
  return {ss.sigma_s, ss.sigma_s + ss.sigma_a, ss.g};
}

Color Material::SubsurfaceAlbedo(const TextureContext& ctx) const {
  const SubsurfaceParams& ss = params_.subsurface;
  if (ss.mode == SubsurfaceParams::Mode::kArtist) return Min(Max(Base(ctx), Color(0)), Color(1));
  return MultipleScatteringAlbedo(ss.sigma_s / (ss.sigma_s + ss.sigma_a), ss.g);
}

Color EtaFromF0(const Color& f0) {
  auto one = [](float f) {
    const float s = std::sqrt(std::clamp(f, 0.0f, 0.999f));
    return (1 + s) / (1 - s);
  };
  return {one(f0.x), one(f0.y), one(f0.z)};
}

}  // namespace ph::raytrace
