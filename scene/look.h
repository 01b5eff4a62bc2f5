// The look of a frame: materials, piano dimensions, studio lights and camera presets, as plain
// options structs that config/scene_config.cpp fills from TOML (config/scene/default.toml).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "raytrace/material.h"
#include "raytrace/vec.h"
#include "scene/body_mesh.h"
#include "scene/skeleton.h"
#include "scene/skin_relief.h"

namespace ph::scene {

// A procedural or image texture for a material's base colour, described by value so that it
// can be read from and written to TOML (raytrace textures are opaque).
// kSkin, kNail and kCloth read coordinates baked into the mesh's uv on the rest pose
// (SkinDetailCoordinates, NailCoordinates, SleeveCoordinates), so that they stay on the skin or
// the cloth as it moves; on another mesh they see its uv or barycentrics.
struct TextureSpec {
  enum class Kind { kNone, kNoise, kWood, kImage, kSkin, kNail, kCloth };
  Kind kind = Kind::kNone;
  // noise: one end; wood: the early (light) wood; skin: the flushed colour of knuckles,
  // fingertips and blotches; nail: the whitish free edge; cloth: the lighter yarn
  raytrace::Color a{0.8f, 0.8f, 0.8f};
  // noise: the other end; wood: the late (dark) wood; skin: the paler palm; nail: the lunula;
  // cloth: the darker yarn
  raytrace::Color b{0.6f, 0.6f, 0.6f};
  float frequency_per_m = 300;     // noise, skin mottling, cloth heather: feature frequency, 1/m
  int octaves = 3;                 // noise, skin mottling, cloth heather: octaves
  raytrace::Vec3 center{0, 0, 0};  // wood: a point on the ring axis (along x), W, m
  float ring_spacing_m = 0.002f;   // wood: distance between rings, m
  std::string path;                // image: the file (8-bit files are sRGB)
  // skin: the flush's Gaussian radius about each knuckle and each fingertip (m), the mottling's
  // strength (0..1, added to the flush), how much paler the palm's side gets (0..1), and the
  // fraction by which roughness rises on flushed skin and falls elsewhere (0..1)
  float knuckle_radius_m = 0.006f;
  float fingertip_radius_m = 0.008f;
  float mottle = 0.35f;
  float palm = 0.8f;
  float roughness_variation = 0.25f;
  // nail: where the lunula ends and the free edge starts, fractions of the nail's length from
  // the cuticle
  float lunula_end = 0.15f;
  float free_edge_start = 0.86f;
  // cloth: the weave's thread pitch (m), how far the crossings between threads darken toward
  // the gaps (0..1), and the heather: how much each yarn and each blotch of frequency_per_m
  // varies between the two yarn colours (0..1)
  float thread_pitch_m = 0.0008f;
  float weave_depth = 0.45f;
  float heather = 0.5f;
};

// A material by value: what raytrace::MaterialParams holds, with the texture as a TextureSpec.
// Colours linear Rec.709 in [0, 1]; emission W/(m²·sr). For kConductor, base_color is the
// metal's reflectance at normal incidence (F0), made an IOR by raytrace::EtaFromF0.
struct MaterialSpec {
  std::string name;
  raytrace::MaterialKind kind = raytrace::MaterialKind::kDiffuse;
  raytrace::Color base_color{0.8f, 0.8f, 0.8f};  // used when texture.kind is kNone
  TextureSpec texture;
  float roughness = 0.5f;  // perceptual, 0..1
  float ior = 1.5f;
  raytrace::Color emission{0, 0, 0};

  // The path tracer's parameters (MakeMaterialParams), so that a spec passes where
  // raytrace::Material wants MaterialParams.
  operator raytrace::MaterialParams() const;  // NOLINT(google-explicit-constructor)
};

// The path tracer's parameters (with the texture built); throws ph::Error for an unreadable
// image texture or a texture parameter out of range. Parameter ranges of the material itself are
// checked by raytrace::Material. A kSkin material with a kSkin texture scatters in the artist
// mode (its colour from the texture, Skin1's radii) and takes its roughness from the same baked
// coordinates; a kSkin material without one uses Skin1's measured coefficients.
raytrace::MaterialParams MakeMaterialParams(const MaterialSpec& spec);

// The presets of the piano and the player, after raytrace/material.h's.
MaterialSpec IvorySpec();    // white keys: a smooth coat over a warm, faintly mottled white
MaterialSpec EbonySpec();    // black keys: a satin coat over dark grained wood
MaterialSpec LacquerSpec();  // case, fallboard, name board, cheek blocks, key slip
MaterialSpec FeltSpec();     // the red strip at the back of the keys
MaterialSpec KeyBedSpec();   // the dark wood seen through the gaps between keys
MaterialSpec PlateSpec();    // the gilded iron frame inside a grand's rim
MaterialSpec SteelSpec();    // treble strings and tuning pins: drawn steel wire
MaterialSpec CopperSpec();   // the bass strings' copper winding
MaterialSpec DamperSpec();   // the damper heads over the strings: black felt on wood
MaterialSpec SkinSpec();     // the hands' and forearms' skin slot
MaterialSpec NailSpec();     // fingernails
MaterialSpec SleeveSpec();   // the sleeve and cuff: a navy twill with a soft sheen
MaterialSpec FloorSpec();    // the studio floor

// The skin slot without its subsurface walk, for quick previews: a coated diffuse material whose
// base is the walk's diffuse reflectance (raytrace::Material::SubsurfaceAlbedo), so that the
// hands keep the colour of the full render, under the same coat (roughness, IOR); a kSkin texture
// is kept, being that reflectance. A spec of another kind than kSkin is returned unchanged.
MaterialSpec SurfaceSkin(const MaterialSpec& skin);

// The coordinates a kSkin texture reads, one a vertex of the rest-pose skin mesh (positions and
// outward normals in K, m, at RestPose; bones numbered as scene/skeleton.h, their segments at the
// rest pose): u, the flush: a Gaussian of knuckle_radius_m about each finger's MCP, PIP and DIP
// joint and the thumb's MCP and IP (fuller on the back of the hand than on the palm's side) and
// of fingertip_radius_m about each fingertip, plus `mottle` times fractal noise of the rest
// position at frequency_per_m (contrast-stretched to [0, 1]); v, the pallor: `palm` times how far
// the normal faces down (the palm's side of a hand that rests palm down above the keys). Both in
// [0, 1]. Empty for a texture of another kind.
std::vector<raytrace::Vec2> SkinDetailCoordinates(const BodyMesh& rest,
                                                  const std::array<BoneSegment, kNumBones>& bones,
                                                  const TextureSpec& texture);
// The coordinates a kNail texture reads on the rest-pose nail of a distal bone with segment
// `bone` (K, m): u from 0 at the nail's proximal end to 1 at its free end, along the bone.
std::vector<raytrace::Vec2> NailCoordinates(const BodyMesh& nail, const BoneSegment& bone);
// The coordinates a kCloth texture reads on the rest-pose sleeve (K, m, at RestPose), in metres
// of cloth: v along the arm (the arc length of the vertex's nearest point on the shoulder →
// elbow → wrist line of `bones`), u around it (the distance from that line times the angle from
// the arm's side, mirrored past the top and the bottom so that there is no seam: |angle|).
// Empty for a texture of another kind.
std::vector<raytrace::Vec2> SleeveCoordinates(const BodyMesh& sleeve,
                                              const std::array<BoneSegment, kNumBones>& bones,
                                              const TextureSpec& texture);

// The piano's case and key shapes around solver::Keyboard's layout, all in frame K (m; y up,
// the white key tops at y = 0, the front edge of the keys at z = 0, the hinge at z = −0.15).
struct PianoOptions {
  // Rounded top edges of the keys (a quarter-circle fillet), radius m, and its segments.
  double white_bevel_m = 0.001;
  double black_bevel_m = 0.0015;
  int bevel_segments = 4;
  // A black key's top starts this far behind its base's front end: the sloped front face.
  double black_front_slope_m = 0.003;
  // The key bed under the keys: the gap below the key bottoms and its thickness.
  double key_bed_gap_m = 0.002;
  double key_bed_thickness_m = 0.030;
  // The key slip: the rail in front of the keys. Its top y (below the white tops), its height
  // downward, its depth along z and the gap between it and the key fronts.
  double key_slip_top_m = -0.011;
  double key_slip_height_m = 0.045;
  double key_slip_depth_m = 0.018;
  double key_slip_gap_m = 0.0015;
  // Cheek blocks at both ends: width along x, top above the white tops, gap to the end keys,
  // and the fillet radius of their edges.
  double cheek_width_m = 0.065;
  double cheek_height_m = 0.032;
  double cheek_gap_m = 0.002;
  double cheek_bevel_m = 0.004;
  // The felt strip behind the keys: gap behind the hinge line, thickness (z), top above the
  // white tops.
  double felt_gap_m = 0.0005;
  double felt_thickness_m = 0.005;
  double felt_height_m = 0.014;
  // The name board behind the felt (vertical) and the fallboard above and behind it, leaning
  // back by fallboard_tilt_deg; heights above the white tops.
  double name_board_height_m = 0.060;
  double name_board_thickness_m = 0.022;
  double fallboard_height_m = 0.040;
  double fallboard_thickness_m = 0.018;
  double fallboard_tilt_deg = 10;
  // A grand's case behind the fallboard: its length along −z from its front (the fallboard's
  // back) to the tail, the rim's top above and its bottom below the white tops, and the fillet
  // of the music desk's and the legs' edges. The spine (the bass side) is straight; the treble
  // side runs straight for bentside_start_m, then the bentside curves in to tail_width_m (from
  // the spine's outside) and the tail rounds it off.
  double case_depth_m = 1.75;
  double case_height_m = 0.055;
  double case_bevel_m = 0.006;
  double case_bottom_m = -0.27;
  double bentside_start_m = 0.30;
  double tail_width_m = 0.50;
  double rim_thickness_m = 0.045;
  // The iron frame (plate) inside the rim: its top below the rim's top.
  double plate_depth_m = 0.07;
  // The lid, hinged on the spine's top outer edge and open by lid_angle_deg (0: closed) on its
  // prop stick; it begins lid_front_m behind the case's front (the front flap folded onto it).
  double lid_angle_deg = 30;
  double lid_thickness_m = 0.02;
  double lid_front_m = 0.30;
  // The music desk: a panel leaning back by desk_tilt_deg on a ledge desk_setback_m behind the
  // case's front, centred on the keyboard; width, height and thickness in m.
  bool music_desk = true;
  double desk_width_m = 0.80;
  double desk_height_m = 0.27;
  double desk_thickness_m = 0.016;
  double desk_tilt_deg = 16;
  double desk_setback_m = 0.07;
  // Three legs from the case's bottom down this far (0: none), square of leg_width_m.
  double leg_length_m = 0.47;
  double leg_width_m = 0.09;
  // The strings over the plate, one to three a key (single below lowest_bichord_pitch, three
  // from lowest_trichord_pitch; the ones below that copper-wound), running from the tuning pins
  // pin_setback_m behind the case's front back to the rim, string_height_m above the plate's
  // top; the dampers' heads sit on them damper_setback_m behind the front, for the keys up to
  // highest_damped_pitch. Diameters and the pins' size in m. false: the bare plate.
  bool strings = true;
  double string_height_m = 0.03;
  double steel_diameter_m = 0.0011;
  double wound_diameter_m = 0.0035;
  int lowest_bichord_pitch = 29;
  int lowest_trichord_pitch = 49;
  double pin_setback_m = 0.085;
  double pin_diameter_m = 0.005;
  double pin_height_m = 0.034;
  double damper_setback_m = 0.25;
  int highest_damped_pitch = 88;

  MaterialSpec ivory = IvorySpec();
  MaterialSpec ebony = EbonySpec();
  MaterialSpec lacquer = LacquerSpec();
  MaterialSpec felt = FeltSpec();
  MaterialSpec key_bed = KeyBedSpec();
  MaterialSpec plate = PlateSpec();
  MaterialSpec steel = SteelSpec();
  MaterialSpec copper = CopperSpec();
  MaterialSpec damper = DamperSpec();
};

// Throws ph::Error when the grand's case cannot be built from `options` (a tail wider than the
// rim leaves, a bentside or lid starting behind the tail, a plate below the rim's bottom); the
// tail no wider than the keyboard is checked where the keyboard is known (Piano); strings that
// cannot be laid out (pitches out of order, the dampers in front of the pins or behind the
// bentside's start, the dampers' heads above the rim).
void ValidatePianoOptions(const PianoOptions& options);

// A rectangular softbox: centre and the point it aims at, both in K relative to the keyboard
// centre (the middle of the 88 keys' top at half the white-key length), m; width along the
// horizontal edge and height, m; radiance W/(m²·sr).
struct SoftboxOptions {
  bool enabled = true;
  raytrace::Vec3 centre_m{0, 1, 0.5f};
  raytrace::Vec3 aim_m{0, 0, 0};
  float width_m = 0.6f;
  float height_m = 0.6f;
  raytrace::Color radiance{10, 10, 10};
};

// The light arriving from everywhere else: a map when `map` names one (equirectangular EXR or
// HDR, scaled), else a gradient from `ground` below the horizon to `zenith` above.
struct EnvironmentOptions {
  std::string map;
  float scale = 1;
  raytrace::Color zenith{0.02f, 0.02f, 0.025f};
  raytrace::Color horizon{0.012f, 0.012f, 0.014f};
  raytrace::Color ground{0.004f, 0.004f, 0.004f};
};

// The studio: three softboxes, the environment, a floor and the display exposure the rig is
// lit for.
struct StudioOptions {
  SoftboxOptions key{true, {0.30f, 1.80f, 0.60f}, {0.05f, 0, 0}, 1.2f, 0.9f, {10, 9.6f, 9}};
  SoftboxOptions fill{true, {-0.50f, 0.45f, 1.30f}, {0, 0, 0}, 1.4f, 0.8f, {1.5f, 1.6f, 1.9f}};
  SoftboxOptions rim{true, {1.20f, 0.45f, -0.55f}, {0.20f, 0.05f, 0}, 1.0f, 0.35f, {6, 6, 6.4f}};
  EnvironmentOptions environment;
  bool floor_enabled = true;
  double floor_y_m = -0.74;  // the floor under the white tops (keyboard height), K
  MaterialSpec floor = FloorSpec();
  float exposure_stops = 0;  // the display exposure these lights are set for
};

enum class CameraPreset { kOverhead, kPlayer, kSide, kCloseupRight };

// One preset: where the camera looks from and how much it takes in.
struct CameraPresetOptions {
  // Direction from the framed box's centre to the eye: azimuth about +y from +z (the player's
  // side; 90 is the treble end, +x), elevation above the horizontal; degrees.
  double azimuth_deg = 0;
  double elevation_deg = 60;
  double fov_y_deg = 30;
  // Fraction of the image's half-width and half-height kept free around the framed box.
  double margin = 0.05;
  // The box framed: the used keys, extended toward the player (z) and upward (y) so that the
  // hands and wrists above the keys are in the picture, m.
  double reach_toward_player_m = 0.12;
  double reach_above_m = 0.06;
  // Thin lens: aperture radius (0: pinhole), m; focus at the box centre.
  double aperture_radius_m = 0;
  // The camera stays between these distances from the box centre (m): a small range of keys
  // narrows the field of view instead of coming nearer, a large one widens it instead of going
  // further, so that the eye stays where the preset puts it (e.g. in front of the shoulders,
  // whose sleeve ends must stay out of the picture).
  double min_distance_m = 0.5;
  double max_distance_m = 100;
  // The box also reaches this far behind the keys' back ends (−z, m) at the white tops'
  // height: a view that takes in the strings, the music desk and the open lid behind the hands.
  double reach_behind_m = 0;
};

struct CameraRigOptions {
  // The paper's view (its Fig. 8, Fig. 10): both hands from above, on the player's side; no
  // further than 0.65 m so that the eye stays in front of the shoulders.
  CameraPresetOptions overhead{0, 62, 28, 0.04, 0.14, 0.05, 0, 0.6, 0.65};
  // Over the player's right shoulder: from +z and toward the treble, so that the upper arm
  // passes beside the picture instead of filling it (at 15° azimuth the right sleeve hid the
  // keys), in front of the shoulders so that they stay out of it.
  CameraPresetOptions player{40, 58, 45, 0.04, 0.10, 0.04, 0, 0.5, 0.56};
  // From the treble end, low, along the keys to the hands, with the music desk and the dampers
  // behind them (reaching 0.5 m behind the keys, the strings took half the picture and the
  // hands were small in its corner).
  CameraPresetOptions side{72, 22, 30, 0.04, 0.10, 0.10, 0, 0.6, 100, 0.2};
  // The right hand's region, tighter.
  CameraPresetOptions closeup_right{22, 48, 30, 0.06, 0.10, 0.06, 0, 0.45, 100};
  // Semitones added below the lowest and above the highest used pitch (clamped to the 88).
  int margin_semitones = 2;
  // closeup-right frames only the top this many semitones of the used range.
  int closeup_span_semitones = 19;
};

// Everything config/scene/default.toml sets: the piano, the studio, the cameras, and the
// player's materials, which the frame builder puts on the hand, nail and sleeve meshes.
struct SceneOptions {
  PianoOptions piano;
  StudioOptions studio;
  CameraRigOptions cameras;
  MaterialSpec skin = SkinSpec();
  // [player.skin.relief]: the skin's wrinkles, creases and pores, bump-mapped (scene/skin_relief.h)
  SkinReliefOptions skin_relief;
  MaterialSpec nail = NailSpec();
  MaterialSpec sleeve = SleeveSpec();
};

}  // namespace ph::scene
