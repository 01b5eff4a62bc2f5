// Constant, image and procedural (noise, wood) textures.
#include "raytrace/texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "raytrace/sampler.h"

namespace ph::raytrace {

Vec3 Texture::RestGradient(const TextureContext& ctx, float step_m) const {
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    TextureContext hi = ctx, lo = ctx;
    hi.p_rest[a] += step_m;
    lo.p_rest[a] -= step_m;
    // The step as the floats took it, not as asked.
    g[a] = (Eval(hi).x - Eval(lo).x) / (hi.p_rest[a] - lo.p_rest[a]);
  }
  return g;
}
namespace {

class ConstantTexture final : public Texture {
 public:
  explicit ConstantTexture(const Color& c) : c_(c) {}
  Color Eval(const TextureContext&) const override { return c_; }

 private:
  Color c_;
};

class ImageTexture final : public Texture {
 public:
  ImageTexture(int w, int h, std::vector<Color> rgb) : w_(w), h_(h), rgb_(std::move(rgb)) {}

  Color Eval(const TextureContext& ctx) const override {
    // Texel centres at half-integers; v runs up, rows run down.
    const float x = (ctx.uv.x - std::floor(ctx.uv.x)) * w_ - 0.5f;
    const float y = (1 - (ctx.uv.y - std::floor(ctx.uv.y))) * h_ - 0.5f;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - x0, fy = y - y0;
    return (1 - fx) * (1 - fy) * Texel(x0, y0) + fx * (1 - fy) * Texel(x0 + 1, y0) +
           (1 - fx) * fy * Texel(x0, y0 + 1) + fx * fy * Texel(x0 + 1, y0 + 1);
  }

 private:
  const Color& Texel(int x, int y) const {
    x = ((x % w_) + w_) % w_;
    y = ((y % h_) + h_) % h_;
    return rgb_[static_cast<size_t>(y) * w_ + x];
  }
  int w_, h_;
  std::vector<Color> rgb_;
};

class NoiseTexture final : public Texture {
 public:
  NoiseTexture(const Color& a, const Color& b, float freq, int octaves)
      : a_(a), b_(b), freq_(freq), octaves_(octaves) {}
  Color Eval(const TextureContext& ctx) const override {
    return Lerp(Fbm(ctx.p * freq_, octaves_), a_, b_);
  }

 private:
  Color a_, b_;
  float freq_;
  int octaves_;
};

class WoodTexture final : public Texture {
 public:
  WoodTexture(const Color& light, const Color& dark, const Vec3& c, float spacing)
      : light_(light), dark_(dark), c_(c), spacing_(spacing) {}
  Color Eval(const TextureContext& ctx) const override {
    const Vec3 d = ctx.p - c_;
    const Vec3 q = d / spacing_;
    // Ring distance from the trunk axis, perturbed so rings are not perfect circles.
    const float r = std::sqrt(q.y * q.y + q.z * q.z) + 0.6f * Fbm(q * Vec3(0.05f, 0.8f, 0.8f), 3);
    const float ring = r - std::floor(r);
    // Late wood is a thin dark band at the end of each ring.
    const float t = std::pow(ring, 4.0f);
    const float grain = 0.15f * Fbm(Vec3(q.x * 0.2f, q.y * 8, q.z * 8), 2);
    return Lerp(std::clamp(t + grain, 0.0f, 1.0f), light_, dark_);
  }

 private:
  Color light_, dark_;
  Vec3 c_;
  float spacing_;
};

class SkinTexture final : public Texture {
 public:
  SkinTexture(const Color& base, const Color& flushed, const Color& pale)
      : base_(base), flushed_(flushed), pale_(pale) {}
  Color Eval(const TextureContext& ctx) const override {
    const float u = std::clamp(ctx.uv.x, 0.0f, 1.0f), v = std::clamp(ctx.uv.y, 0.0f, 1.0f);
    return Lerp(v, Lerp(u, base_, flushed_), pale_);
  }

 private:
  Color base_, flushed_, pale_;
};

class SkinRoughnessTexture final : public Texture {
 public:
  SkinRoughnessTexture(float roughness, float variation)
      : roughness_(roughness), variation_(variation) {}
  Color Eval(const TextureContext& ctx) const override {
    const float u = std::clamp(ctx.uv.x, 0.0f, 1.0f);
    return Color(std::clamp(roughness_ * (1 + variation_ * (2 * u - 1)), 0.0f, 1.0f));
  }

 private:
  float roughness_, variation_;
};

class NailTexture final : public Texture {
 public:
  NailTexture(const Color& bed, const Color& free_edge, const Color& lunula, float lunula_end,
              float free_edge_start)
      : bed_(bed),
        free_edge_(free_edge),
        lunula_(lunula),
        lunula_end_(lunula_end),
        free_edge_start_(free_edge_start) {}
  Color Eval(const TextureContext& ctx) const override {
    const float t = ctx.uv.x;
    const Color c = Lerp(Smoothstep(lunula_end_ - 0.05f, lunula_end_ + 0.05f, t), lunula_, bed_);
    return Lerp(Smoothstep(free_edge_start_ - 0.05f, free_edge_start_ + 0.05f, t), c, free_edge_);
  }

 private:
  Color bed_, free_edge_, lunula_;
  float lunula_end_, free_edge_start_;
};

class ClothTexture final : public Texture {
 public:
  ClothTexture(const Color& light, const Color& dark, float pitch, float depth, float heather,
               float freq, int octaves)
      : light_(light),
        dark_(dark),
        pitch_(pitch),
        depth_(depth),
        heather_(heather),
        freq_(freq),
        octaves_(octaves) {}
  Color Eval(const TextureContext& ctx) const override {
    const float x = ctx.uv.x / pitch_, y = ctx.uv.y / pitch_;
    const float fx = std::floor(x), fy = std::floor(y);
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    // 2/2 twill: the warp thread i floats over two weft threads, then under two, one step
    // further at each weft: diagonal wales.
    const bool warp_on_top = (((i - j) % 4) + 4) % 4 < 2;
    // Across the thread on top, a round yarn: bright on its crown, dark at its edges.
    const float across = warp_on_top ? x - fx : y - fy;
    const float crown = std::sqrt(std::sin(kPi * across));
    const float shade = 1 - depth_ * (1 - crown);
    // Slubs: each thread's yarn varies slowly along it (value noise on an integer lattice
    // coordinate is independent per thread); blotches of heather over the cloth.
    const float along = (warp_on_top ? ctx.uv.y : ctx.uv.x) * 0.3f * freq_;
    const float slub = ValueNoise(
        Vec3(static_cast<float>(warp_on_top ? i : j), along, warp_on_top ? 0.5f : 17.5f));
    const float blotch =
        Smoothstep(0.3f, 0.7f, Fbm(Vec3(ctx.uv.x, ctx.uv.y, 0.25f) * freq_, octaves_));
    const float mix = std::clamp(
        0.5f + 2 * heather_ * (0.6f * (slub - 0.5f) + 0.5f * (blotch - 0.5f)), 0.0f, 1.0f);
    return shade * Lerp(mix, dark_, light_);
  }

 private:
  Color light_, dark_;
  float pitch_, depth_, heather_, freq_;
  int octaves_;
};

float SrgbToLinear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

float ValueNoise(const Vec3& p) {
  const float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  auto lattice = [](int x, int y, int z) {
    uint32_t h =
        HashCombine(HashCombine(Hash32(static_cast<uint32_t>(x)), static_cast<uint32_t>(y)),
                    static_cast<uint32_t>(z));
    return static_cast<float>(h >> 8) * 0x1p-24f;
  };
  auto smooth = [](float t) { return t * t * (3 - 2 * t); };
  const float tx = smooth(p.x - fx), ty = smooth(p.y - fy), tz = smooth(p.z - fz);
  float c[2][2];
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      c[dz][dy] = (1 - tx) * lattice(ix, iy + dy, iz + dz) + tx * lattice(ix + 1, iy + dy, iz + dz);
    }
  }
  const float y0 = (1 - ty) * c[0][0] + ty * c[0][1];
  const float y1 = (1 - ty) * c[1][0] + ty * c[1][1];
  return (1 - tz) * y0 + tz * y1;
}

float Fbm(Vec3 p, int octaves) {
  float sum = 0, amp = 0.5f, norm = 0;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * ValueNoise(p);
    norm += amp;
    amp *= 0.5f;
    p *= 2.03f;
  }
  return sum / norm;
}

float Smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

std::shared_ptr<const Texture> MakeConstantTexture(const Color& c) {
  return std::make_shared<ConstantTexture>(c);
}

std::shared_ptr<const Texture> MakeImageTexture(int width, int height, std::vector<Color> rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * height) {
    throw Error("an image texture needs width × height texels");
  }
  return std::make_shared<ImageTexture>(width, height, std::move(rgb));
}

std::shared_ptr<const Texture> LoadImageTexture(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(SourceLocation{path}, "cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  std::vector<float> pixels(static_cast<size_t>(w) * h * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw Error(SourceLocation{path}, "cannot read the image: " + in->geterror());
  }
  const bool srgb = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                    spec.get_string_attribute("oiio:ColorSpace") == "sRGB";
  std::vector<Color> rgb(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < rgb.size(); ++i) {
    const float* px = &pixels[i * nc];
    Color c(px[0], px[nc > 1 ? 1 : 0], px[nc > 2 ? 2 : 0]);
    if (srgb) c = {SrgbToLinear(c.x), SrgbToLinear(c.y), SrgbToLinear(c.z)};
    if (!IsFinite(c)) c = Color(0);
    rgb[i] = c;
  }
  return MakeImageTexture(w, h, std::move(rgb));
}

std::shared_ptr<const Texture> MakeNoiseTexture(const Color& a, const Color& b,
                                                float frequency_per_m, int octaves) {
  if (!(frequency_per_m > 0) || octaves < 1) {
    throw Error("noise texture: the frequency must be positive and octaves at least 1");
  }
  return std::make_shared<NoiseTexture>(a, b, frequency_per_m, octaves);
}

std::shared_ptr<const Texture> MakeWoodTexture(const Color& light, const Color& dark,
                                               const Vec3& center, float ring_spacing_m) {
  if (!(ring_spacing_m > 0)) throw Error("wood texture: the ring spacing must be positive");
  return std::make_shared<WoodTexture>(light, dark, center, ring_spacing_m);
}

std::shared_ptr<const Texture> MakeClothTexture(const Color& light, const Color& dark,
                                                float thread_pitch_m, float weave_depth,
                                                float heather, float frequency_per_m, int octaves) {
  if (!(thread_pitch_m > 0) || !(weave_depth >= 0 && weave_depth <= 1) ||
      !(heather >= 0 && heather <= 1) || !(frequency_per_m > 0) || octaves < 1) {
    throw Error(
        "cloth texture: needs thread_pitch_m > 0, weave_depth and heather in [0, 1], a positive "
        "frequency and at least one octave");
  }
  return std::make_shared<ClothTexture>(light, dark, thread_pitch_m, weave_depth, heather,
                                        frequency_per_m, octaves);
}

std::shared_ptr<const Texture> MakeSkinTexture(const Color& base, const Color& flushed,
                                               const Color& pale) {
  return std::make_shared<SkinTexture>(base, flushed, pale);
}

std::shared_ptr<const Texture> MakeSkinRoughnessTexture(float roughness, float variation) {
  if (!(roughness >= 0 && roughness <= 1 && variation >= 0 && variation <= 1)) {
    throw Error("skin roughness texture: roughness and variation must lie in [0, 1]");
  }
  return std::make_shared<SkinRoughnessTexture>(roughness, variation);
}

std::shared_ptr<const Texture> MakeNailTexture(const Color& bed, const Color& free_edge,
                                               const Color& lunula, float lunula_end,
                                               float free_edge_start) {
  if (!(lunula_end >= 0 && lunula_end < free_edge_start && free_edge_start <= 1)) {
    throw Error("nail texture: needs 0 <= lunula_end < free_edge_start <= 1");
  }
  return std::make_shared<NailTexture>(bed, free_edge, lunula, lunula_end, free_edge_start);
}

}  // namespace ph::raytrace
