// Material presets of the piano and the player, and the spec → MaterialParams mapping.
#include "scene/look.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "raytrace/texture.h"

namespace ph::scene {
namespace {

bool InUnit(float v) {
  return v >= 0 && v <= 1;
}

}  // namespace

using raytrace::MaterialKind;

std::vector<raytrace::Vec2> SkinDetailCoordinates(const BodyMesh& rest,
                                                  const std::array<BoneSegment, kNumBones>& bones,
                                                  const TextureSpec& t) {
  if (t.kind != TextureSpec::Kind::kSkin) return {};
  using raytrace::Vec3;
  auto vec = [](const Eigen::Vector3d& v) {
    return Vec3(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
  };
  std::vector<Vec3> knuckles, tips;
  for (int finger = 1; finger <= solver::kNumFingers; ++finger) {
    const int first = solver::FingerFirstJoint(finger);
    // The thumb's MCP and IP (joints 9, 10); a finger's MCP, PIP and DIP flexion (first + 1..3).
    for (int j = finger == 1 ? first + 2 : first + 1; j <= first + 3; ++j)
      knuckles.push_back(vec(bones[j].head));
    tips.push_back(vec(bones[first + 3].tail));
  }
  const float k2 = 1 / (2 * t.knuckle_radius_m * t.knuckle_radius_m);
  const float t2 = 1 / (2 * t.fingertip_radius_m * t.fingertip_radius_m);
  std::vector<raytrace::Vec2> uv(rest.positions.size());
  for (size_t i = 0; i < uv.size(); ++i) {
    const Vec3& p = rest.positions[i];
    const Vec3& n = rest.normals[i];
    const float back = raytrace::Smoothstep(-0.3f, 0.5f, n.y);
    float flush = 0;
    for (const Vec3& k : knuckles)
      flush =
          std::max(flush, (0.4f + 0.6f * back) * std::exp(-k2 * raytrace::LengthSquared(p - k)));
    for (const Vec3& k : tips)
      flush = std::max(flush, std::exp(-t2 * raytrace::LengthSquared(p - k)));
    // Fractal value noise stays mostly within 0.5 ± 0.15: stretched so that blotches show.
    const float noise =
        raytrace::Smoothstep(0.35f, 0.65f, raytrace::Fbm(p * t.frequency_per_m, t.octaves));
    uv[i].x = std::clamp(flush + t.mottle * noise, 0.0f, 1.0f);
    uv[i].y = t.palm * raytrace::Smoothstep(0.0f, 0.7f, -n.y);
  }
  return uv;
}

std::vector<raytrace::Vec2> NailCoordinates(const BodyMesh& nail, const BoneSegment& bone) {
  const Eigen::Vector3d axis = (bone.tail - bone.head).normalized();
  std::vector<double> along(nail.positions.size());
  double lo = 1e30, hi = -1e30;
  for (size_t i = 0; i < along.size(); ++i) {
    const raytrace::Vec3& p = nail.positions[i];
    along[i] = (Eigen::Vector3d(p.x, p.y, p.z) - bone.head).dot(axis);
    lo = std::min(lo, along[i]);
    hi = std::max(hi, along[i]);
  }
  std::vector<raytrace::Vec2> uv(along.size());
  for (size_t i = 0; i < uv.size(); ++i)
    uv[i] = {static_cast<float>(hi > lo ? (along[i] - lo) / (hi - lo) : 0), 0};
  return uv;
}

std::vector<raytrace::Vec2> SleeveCoordinates(const BodyMesh& sleeve,
                                              const std::array<BoneSegment, kNumBones>& bones,
                                              const TextureSpec& texture) {
  if (texture.kind != TextureSpec::Kind::kCloth) return {};
  // The arm's line: shoulder → elbow (the upper arm's segment) → wrist (the forearm's).
  const BoneSegment& upper = bones[solver::kShoulderFlexion + 2];
  const BoneSegment& fore = bones[solver::kForearmPronation];
  const std::array<Eigen::Vector3d, 3> line = {upper.head, upper.tail, fore.tail};
  const Eigen::Vector3d up(0, 1, 0);
  std::vector<raytrace::Vec2> uv(sleeve.positions.size());
  for (size_t i = 0; i < uv.size(); ++i) {
    const Eigen::Vector3d p(sleeve.positions[i].x, sleeve.positions[i].y, sleeve.positions[i].z);
    double best = 1e30, along = 0, around = 0, start = 0;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d d = line[s + 1] - line[s];
      const double length = d.norm();
      if (!(length > 0)) continue;
      const Eigen::Vector3d axis = d / length;
      const double t = std::clamp((p - line[s]).dot(axis), 0.0, length);
      const Eigen::Vector3d r = p - (line[s] + t * axis);
      if (r.norm() < best) {
        best = r.norm();
        along = start + t;
        // The angle from the arm's side (axis × up), mirrored: |angle| from 0 at that side to π
        // at the other, continuous all round.
        const Eigen::Vector3d side = axis.cross(up).normalized();
        const Eigen::Vector3d top = side.cross(axis);
        around = best * std::abs(std::atan2(r.dot(top), r.dot(side)));
      }
      start += length;
    }
    uv[i] = {static_cast<float>(around), static_cast<float>(along)};
  }
  return uv;
}

raytrace::MaterialParams MakeMaterialParams(const MaterialSpec& spec) {
  raytrace::MaterialParams p;
  p.name = spec.name;
  p.kind = spec.kind;
  p.base_color = spec.base_color;
  p.roughness = spec.roughness;
  p.ior = spec.ior;
  p.emission = spec.emission;
  if (spec.kind == MaterialKind::kConductor) {
    p.conductor_eta = raytrace::EtaFromF0(spec.base_color);
    p.conductor_k = raytrace::Color(0);
  }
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
    case TextureSpec::Kind::kSkin:
      if (!(t.frequency_per_m > 0) || t.octaves < 1 || t.octaves > 12 ||
          !(t.knuckle_radius_m > 0) || !(t.fingertip_radius_m > 0) || !InUnit(t.mottle) ||
          !InUnit(t.palm) || !InUnit(t.roughness_variation)) {
        throw Error("material \"" + spec.name +
                    "\": a skin texture needs frequency_per_m > 0, 1..12 octaves, positive radii "
                    "and mottle, palm and roughness_variation in [0, 1]");
      }
      p.base = raytrace::MakeSkinTexture(spec.base_color, t.a, t.b);
      p.roughness_map = raytrace::MakeSkinRoughnessTexture(spec.roughness, t.roughness_variation);
      if (spec.kind == MaterialKind::kSkin) {
        p.subsurface.mode = raytrace::SubsurfaceParams::Mode::kArtist;
      }
      break;
    case TextureSpec::Kind::kNail:
      if (!(t.lunula_end >= 0 && t.lunula_end < t.free_edge_start && t.free_edge_start <= 1)) {
        throw Error("material \"" + spec.name +
                    "\": a nail texture needs 0 <= lunula_end < free_edge_start <= 1");
      }
      p.base =
          raytrace::MakeNailTexture(spec.base_color, t.a, t.b, t.lunula_end, t.free_edge_start);
      break;
    case TextureSpec::Kind::kCloth:
      if (!(t.thread_pitch_m > 0) || !(t.frequency_per_m > 0) || t.octaves < 1 || t.octaves > 12 ||
          !InUnit(t.weave_depth) || !InUnit(t.heather)) {
        throw Error("material \"" + spec.name +
                    "\": a cloth texture needs thread_pitch_m > 0, frequency_per_m > 0, 1..12 "
                    "octaves and weave_depth and heather in [0, 1]");
      }
      p.base = raytrace::MakeClothTexture(t.a, t.b, t.thread_pitch_m, t.weave_depth, t.heather,
                                          t.frequency_per_m, t.octaves);
      break;
  }
  return p;
}

void ValidatePianoOptions(const PianoOptions& o) {
  const double r_tail = 0.5 * o.tail_width_m, s_cap = o.case_depth_m - r_tail;
  if (!(o.tail_width_m > 2 * o.rim_thickness_m + 0.05 && o.bentside_start_m + 0.05 < s_cap &&
        o.lid_front_m < s_cap && o.plate_depth_m > 0.02 &&
        o.case_bottom_m + o.plate_depth_m + 0.02 < o.case_height_m)) {
    throw Error(
        "the grand's case needs tail_width_m > 2 rim_thickness_m + 0.05 m, bentside_start_m "
        "+ 0.05 m and lid_front_m short of case_depth_m − tail_width_m / 2, and plate_depth_m "
        "in (0.02 m, case_height_m − case_bottom_m − 0.02 m)");
  }
  if (!o.strings) return;
  // The pins' three rows span 36 mm, a damper's head is 30 mm long and 20 mm high, the bridge
  // 20 mm long (scene/piano.cpp).
  if (!(o.lowest_bichord_pitch <= o.lowest_trichord_pitch &&
        o.damper_setback_m >= o.pin_setback_m + 0.06 &&
        o.damper_setback_m + 0.03 <= o.bentside_start_m &&
        o.pin_setback_m >= o.rim_thickness_m + 0.5 * o.pin_diameter_m &&
        o.string_height_m + o.wound_diameter_m + 0.02 < o.plate_depth_m)) {
    throw Error(
        "the strings need lowest_bichord_pitch <= lowest_trichord_pitch, damper_setback_m at "
        "least pin_setback_m + 0.06 m and at most bentside_start_m − 0.03 m, the pins behind "
        "the rim's front, and string_height_m + wound_diameter_m + 0.02 m (a damper's head) "
        "below plate_depth_m");
  }
}

MaterialSpec::operator raytrace::MaterialParams() const {
  return MakeMaterialParams(*this);
}

MaterialSpec SurfaceSkin(const MaterialSpec& skin) {
  if (skin.kind != MaterialKind::kSkin) return skin;
  const raytrace::Material walk(MakeMaterialParams(skin));
  MaterialSpec s = skin;
  s.kind = MaterialKind::kCoated;
  // A skin texture is the artist mode's albedo (and roughness), so it stays; without one the walk
  // has Skin1's measured coefficients, which ignore the base colour: its reflectance is one
  // colour.
  if (skin.texture.kind == TextureSpec::Kind::kSkin) return s;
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

// Gold paint on cast iron: a satin coat over a dark bronze-gold.
MaterialSpec PlateSpec() {
  MaterialSpec s;
  s.name = "plate";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.26f, 0.17f, 0.06f};
  s.roughness = 0.3f;
  s.ior = 1.5f;
  return s;
}

// Light skin: a warm base, flushed toward red over the knuckles, the fingertips and in blotches,
// paler on the palm's side; knuckles a little drier (rougher) than the rest.
MaterialSpec SkinSpec() {
  MaterialSpec s;
  s.name = "skin";
  s.kind = MaterialKind::kSkin;
  s.base_color = {0.64f, 0.41f, 0.29f};
  s.texture.kind = TextureSpec::Kind::kSkin;
  s.texture.a = {0.60f, 0.28f, 0.21f};
  s.texture.b = {0.71f, 0.50f, 0.39f};
  s.texture.frequency_per_m = 90;
  s.texture.octaves = 3;
  s.roughness = 0.5f;
  s.ior = 1.4f;
  return s;
}

// A pink nail bed under the plate, a paler lunula at the cuticle and a whitish free edge.
MaterialSpec NailSpec() {
  MaterialSpec s;
  s.name = "nail";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.72f, 0.47f, 0.44f};
  s.texture.kind = TextureSpec::Kind::kNail;
  s.texture.a = {0.86f, 0.82f, 0.76f};
  s.texture.b = {0.80f, 0.64f, 0.60f};
  s.roughness = 0.25f;
  s.ior = 1.5f;
  return s;
}

// Navy wool twill: a heathered weave of two yarns under a very rough, weak coat (IOR 1.25, F0
// about 1%) whose Fresnel rise gives the grazing sheen of fibres.
MaterialSpec SleeveSpec() {
  MaterialSpec s;
  s.name = "sleeve";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.035f, 0.045f, 0.075f};
  s.texture.kind = TextureSpec::Kind::kCloth;
  s.texture.a = {0.05f, 0.062f, 0.10f};
  s.texture.b = {0.022f, 0.028f, 0.048f};
  s.texture.thread_pitch_m = 0.0008f;
  s.texture.weave_depth = 0.45f;
  s.texture.heather = 0.5f;
  s.texture.frequency_per_m = 150;
  s.texture.octaves = 3;
  s.roughness = 0.85f;
  s.ior = 1.25f;
  return s;
}

// Drawn steel (F0 of iron, a little brighter): tuning pins and the plain treble strings.
MaterialSpec SteelSpec() {
  MaterialSpec s;
  s.name = "steel";
  s.kind = MaterialKind::kConductor;
  s.base_color = {0.58f, 0.58f, 0.58f};
  s.roughness = 0.22f;
  return s;
}

// The bass strings' copper winding (F0 of copper, dulled by age).
MaterialSpec CopperSpec() {
  MaterialSpec s;
  s.name = "copper";
  s.kind = MaterialKind::kConductor;
  s.base_color = {0.80f, 0.52f, 0.38f};
  s.roughness = 0.35f;
  return s;
}

MaterialSpec DamperSpec() {
  MaterialSpec s;
  s.name = "damper";
  s.kind = MaterialKind::kCoated;
  s.base_color = {0.018f, 0.016f, 0.015f};
  s.roughness = 0.45f;
  s.ior = 1.5f;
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
