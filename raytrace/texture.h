// Textures behind one interface: constant, image files (OpenImageIO) and procedural ones.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "raytrace/vec.h"

namespace ph::raytrace {

// Where a texture is looked up: p is the world-space hit point (m), uv the mesh's texture
// coordinates (unitless, image origin at the bottom-left, repeating), p_rest the hit's rest
// position (m, the mesh's rest frame; the origin when the mesh has no rest positions).
struct TextureContext {
  Vec3 p;
  Vec2 uv;
  Vec3 p_rest;
};

class Texture {
 public:
  virtual ~Texture() = default;
  // Linear RGB, a reflectance in [0, 1] for colour textures.
  virtual Color Eval(const TextureContext& ctx) const = 0;
  // The gradient of Eval(ctx).x with respect to ctx.p_rest (the texture's unit per metre, in
  // the rest frame), for height fields (bump mapping, raytrace/bump.h). By default a central
  // difference at step_m along each rest axis (six lookups); procedural height fields may
  // override it with their analytic gradient.
  virtual Vec3 RestGradient(const TextureContext& ctx, float step_m) const;
};

std::shared_ptr<const Texture> MakeConstantTexture(const Color& c);

// Reads an image with OpenImageIO (8-bit files are taken as sRGB and linearised); throws
// ph::Error when the file cannot be read. Lookups are bilinear and repeat.
std::shared_ptr<const Texture> LoadImageTexture(const std::string& path);
// An image already in memory: width × height linear RGB texels, rows from the top.
std::shared_ptr<const Texture> MakeImageTexture(int width, int height, std::vector<Color> rgb);

// Fractal value noise blending colours a and b; `frequency_per_m` sets the feature size.
std::shared_ptr<const Texture> MakeNoiseTexture(const Color& a, const Color& b,
                                                float frequency_per_m, int octaves);
// Wood grain: rings about an axis along world x through `center`, `ring_spacing_m` apart,
// wobbled by noise, blending `light` (early wood) and `dark` (late wood).
std::shared_ptr<const Texture> MakeWoodTexture(const Color& light, const Color& dark,
                                               const Vec3& center, float ring_spacing_m);

// Skin whose variation was baked per vertex into the mesh's uv (scene/look.h's
// SkinDetailCoordinates, evaluated on the rest mesh so that it moves with the skin): u in [0, 1]
// blends `base` toward `flushed` (knuckles, fingertips, blotches), then v in [0, 1] blends the
// result toward `pale` (the palm).
std::shared_ptr<const Texture> MakeSkinTexture(const Color& base, const Color& flushed,
                                               const Color& pale);
// A scalar texture (in all three channels) from the same coordinates: the perceptual roughness
// `roughness` scaled by 1 + variation · (2u − 1), clamped to [0, 1].
std::shared_ptr<const Texture> MakeSkinRoughnessTexture(float roughness, float variation);
// A fingernail whose uv.x runs from 0 at the cuticle to 1 at the free end (baked on the rest
// mesh): `lunula` below lunula_end, `bed` in the middle, `free_edge` past free_edge_start, each
// blended over a tenth of the nail's length.
std::shared_ptr<const Texture> MakeNailTexture(const Color& bed, const Color& free_edge,
                                               const Color& lunula, float lunula_end,
                                               float free_edge_start);

// Cloth whose uv are metres of cloth (scene/look.h's SleeveCoordinates, baked on the rest mesh):
// a 2/2 twill of threads `thread_pitch_m` apart, warp along v and weft along u, each thread
// rounded so that the weave darkens toward the gaps between threads by up to weave_depth (0..1):
// the yarn's colour times a shade in [1 − weave_depth, 1], 1 on a thread's crown, 1 − weave_depth
// at its edges. The yarn's colour lies between the darker yarn `dark` (at 0) and the lighter
// `light` (at 1): half-way, moved by `heather` (0..1) times 1.2 (slub − ½) + (blotch − ½), each
// thread's slubs and blotches of fractal noise at frequency_per_m (1/m, `octaves`) being in
// [0, 1], clamped to [0, 1].
std::shared_ptr<const Texture> MakeClothTexture(const Color& light, const Color& dark,
                                                float thread_pitch_m, float weave_depth,
                                                float heather, float frequency_per_m, int octaves);

// Smooth 3-D value noise in [0, 1], deterministic.
float ValueNoise(const Vec3& p);
// Fractal sum of ValueNoise over octaves (each twice the frequency, half the weight), in [0, 1].
float Fbm(Vec3 p, int octaves);
// 0 below e0, 1 above e1, the cubic 3t² − 2t³ between (e0 < e1).
float Smoothstep(float e0, float e1, float x);

}  // namespace ph::raytrace
