// Environment lights: uniform, gradient and equirectangular maps, importance-sampled by a
// table of radiance × sin θ over the sphere.
#include <OpenImageIO/imageio.h>

#include <memory>

#include "core/error.h"
#include "raytrace/bsdf.h"
#include "raytrace/light.h"

namespace ph::raytrace {

Vec2 DirectionToEquirect(const Vec3& d) {
  const float phi = std::atan2(d.x, -d.z);  // 0 looking along −z
  const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
  float u = phi / (2 * kPi) + 0.5f;
  if (u >= 1) u -= 1;
  return {u, std::min(theta / kPi, 0x1.fffffep-1f)};
}

Vec3 EquirectToDirection(Vec2 uv) {
  const float phi = (uv.x - 0.5f) * 2 * kPi;
  const float theta = uv.y * kPi;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

namespace {

class UniformEnvironment final : public Light {
 public:
  explicit UniformEnvironment(const Color& l) : l_(l) {}
  std::optional<LightSample> Sample(const Vec3&, Vec2 u) const override {
    return LightSample{l_, SampleUniformSphere(u), 1e30f, UniformSpherePdf(), false};
  }
  float Pdf(const Vec3&, const Vec3&, const LightHit&) const override { return UniformSpherePdf(); }
  Color Le(const Vec3&, const LightHit&) const override { return l_; }
  bool IsInfinite() const override { return true; }

 private:
  Color l_;
};

// Any environment given by a radiance function F (a type, so that calls inline rather than go
// through std::function), sampled through a tabulated distribution. The table holds the
// maximum over each cell's corners and centre, so the pdf is positive wherever the radiance is.
template <class F>
class TabulatedEnvironment final : public Light {
 public:
  TabulatedEnvironment(F radiance, int nx, int ny)
      : radiance_(std::move(radiance)), distrib_(Table(radiance_, nx, ny), nx, ny) {}

  std::optional<LightSample> Sample(const Vec3&, Vec2 u) const override {
    float map_pdf;
    const Vec2 uv = distrib_.Sample(u, &map_pdf);
    // EquirectToDirection, θ = π·uv.y and φ = 2π·(uv.x − 1/2), with the warps' sin/cos.
    const SinCos theta = SinCosTurns(0.5f * uv.y);
    if (map_pdf == 0 || theta.s == 0) return std::nullopt;
    const SinCos phi = SinCosTurns(uv.x - 0.5f);
    const Vec3 wi(theta.s * phi.s, theta.c, -theta.s * phi.c);
    return LightSample{radiance_(wi), wi, 1e30f, map_pdf / (2 * kPi * kPi * theta.s), false};
  }
  float Pdf(const Vec3&, const Vec3& wi, const LightHit&) const override {
    const Vec2 uv = DirectionToEquirect(wi);
    // sin θ as Sample computes it.
    const float sin_theta = SinCosTurns(0.5f * uv.y).s;
    if (sin_theta == 0) return 0;
    return distrib_.Pdf(uv) / (2 * kPi * kPi * sin_theta);
  }
  Color Le(const Vec3& wi, const LightHit&) const override { return radiance_(wi); }
  bool IsInfinite() const override { return true; }

 private:
  static std::vector<float> Table(const F& f, int nx, int ny) {
    std::vector<float> t(static_cast<size_t>(nx) * ny);
    for (int y = 0; y < ny; ++y) {
      const float sin_theta = std::sin((y + 0.5f) / ny * kPi);
      for (int x = 0; x < nx; ++x) {
        float m = 0;
        for (float dy : {0.0f, 0.5f, 1.0f}) {
          for (float dx : {0.0f, 0.5f, 1.0f}) {
            const Vec2 uv{(x + dx) / nx, std::min((y + dy) / ny, 0.99999f)};
            m = std::max(m, Luminance(f(EquirectToDirection(uv))));
          }
        }
        // A floor keeps every direction reachable when the map has black regions.
        t[static_cast<size_t>(y) * nx + x] = (m + 1e-4f) * sin_theta;
      }
    }
    return t;
  }
  F radiance_;
  Distribution2D distrib_;
};

// The studio gradient depends on the direction's height y = cos θ alone, so it is sampled in y
// by a 1-D table and uniformly in φ: dω = dy dφ, so a density ∝ L(y) in y is ∝ L in solid
// angle, as the 2-D equirectangular table's (L × sin θ per texel) was. A sample costs one
// table lookup and one sine and cosine instead of two lookups and two, and the pdf of a
// direction needs no atan2 and acos: on the benchmark scene an environment sample took 308
// instructions and a pdf 340.
template <class F>
class HeightEnvironment final : public Light {
 public:
  HeightEnvironment(F radiance, int n)
      : radiance_(std::move(radiance)), distrib_(Table(radiance_, n)) {}

  std::optional<LightSample> Sample(const Vec3&, Vec2 u) const override {
    float pdf_t;
    const Vec3 wi = Direction(u, &pdf_t);
    if (pdf_t == 0) return std::nullopt;
    return LightSample{radiance_(wi), wi, 1e30f, pdf_t * (1 / (4 * kPi)), false};
  }
  float Pdf(const Vec3&, const Vec3& wi, const LightHit&) const override {
    return distrib_.Pdf(0.5f * (wi.y + 1)) * (1 / (4 * kPi));
  }
  // Light::SampleHemisphere and PdfHemisphere in one call, without the virtual calls of
  // Sample, Pdf and Le (~70 instructions an environment sample), and with the radiance
  // looked up once, for the direction kept: the same numbers.
  std::optional<LightSample> SampleHemisphere(const Vec3& p, const Vec3& n, Vec2 u) const override {
    if (n.x == 0 && n.y == 0 && n.z == 0) return Sample(p, u);
    float pdf_t;
    const Vec3 wi = Direction(u, &pdf_t);
    if (pdf_t == 0) return std::nullopt;
    const float c = Dot(wi, n);
    const Vec3 mirrored = wi - (2 * c) * n;
    const Vec3 kept = c < 0 ? mirrored : wi;
    return LightSample{radiance_(kept), kept, 1e30f, pdf_t * (1 / (4 * kPi)) + Pdf(p, mirrored, {}),
                       false};
  }
  float PdfHemisphere(const Vec3& p, const Vec3& n, const Vec3& wi,
                      const LightHit& hit) const override {
    if (n.x == 0 && n.y == 0 && n.z == 0) return Pdf(p, wi, hit);
    const float c = Dot(wi, n);
    if (!(c > 0)) return 0;
    return Pdf(p, wi, hit) + Pdf(p, wi - (2 * c) * n, hit);
  }
  Color Le(const Vec3& wi, const LightHit&) const override { return radiance_(wi); }
  bool IsInfinite() const override { return true; }

 private:
  // The direction of sample u; *pdf_t is the table's density in t = (y + 1) / 2 in [0, 1),
  // and dω = 2 dt dφ.
  Vec3 Direction(Vec2 u, float* pdf_t) const {
    const float t = distrib_.Sample(u.x, pdf_t);
    const float y = 2 * t - 1;
    const float r = std::sqrt(std::max(0.0f, 1 - y * y));
    const SinCos phi = SinCosTurns(u.y - 0.5f);
    return {r * phi.s, y, -r * phi.c};
  }
  // The maximum over each bin's ends and middle, so the pdf is positive wherever the radiance
  // is, with the same floor as the equirectangular table's.
  static std::vector<float> Table(const F& f, int n) {
    std::vector<float> t(n);
    for (int i = 0; i < n; ++i) {
      float m = 0;
      for (float di : {0.0f, 0.5f, 1.0f}) {
        const float y = std::clamp(2 * (i + di) / n - 1, -1.0f, 1.0f);
        m = std::max(m, Luminance(f(Vec3(std::sqrt(std::max(0.0f, 1 - y * y)), y, 0))));
      }
      t[i] = m + 1e-4f;
    }
    return t;
  }
  F radiance_;
  Distribution1D distrib_;
};

struct MapData {
  int w, h;
  std::vector<Color> rgb;
  float scale;
  Color Lookup(const Vec3& d) const {
    const Vec2 uv = DirectionToEquirect(d);
    const float x = uv.x * w - 0.5f, y = uv.y * h - 0.5f;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - x0, fy = y - y0;
    auto at = [&](int xi, int yi) -> const Color& {
      xi = ((xi % w) + w) % w;
      yi = std::clamp(yi, 0, h - 1);
      return rgb[static_cast<size_t>(yi) * w + xi];
    };
    return scale * ((1 - fx) * (1 - fy) * at(x0, y0) + fx * (1 - fy) * at(x0 + 1, y0) +
                    (1 - fx) * fy * at(x0, y0 + 1) + fx * fy * at(x0 + 1, y0 + 1));
  }
};

}  // namespace

std::unique_ptr<Light> MakeUniformEnvironment(const Color& radiance) {
  if (!IsFinite(radiance) || MinComponent(radiance) < 0) {
    throw Error("environment: radiance must be finite and non-negative");
  }
  return std::make_unique<UniformEnvironment>(radiance);
}

std::unique_ptr<Light> MakeGradientEnvironment(const Color& zenith, const Color& horizon,
                                               const Color& ground) {
  for (const Color& c : {zenith, horizon, ground}) {
    if (!IsFinite(c) || MinComponent(c) < 0) {
      throw Error("gradient environment: colours must be finite and non-negative");
    }
  }
  auto f = [=](const Vec3& d) {
    if (d.y < 0) return Lerp(std::min(1.0f, -d.y * 4), horizon, ground);
    return Lerp(std::sqrt(d.y), horizon, zenith);
  };
  // 512 bins in height: with a horizon ten times the ground, the radiance changes by at most
  // 14% within one (the ground's ramp just above its foot at y = −1/4).
  return std::make_unique<HeightEnvironment<decltype(f)>>(f, 512);
}

std::unique_ptr<Light> MakeEnvironmentMap(int width, int height, std::vector<Color> rgb,
                                          float scale) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * height) {
    throw Error("environment map: needs width × height texels");
  }
  if (!(scale >= 0) || !std::isfinite(scale)) throw Error("environment map: bad scale");
  for (Color& c : rgb) {
    if (!IsFinite(c)) c = Color(0);
    c = Max(c, Color(0));
  }
  auto data = std::make_shared<MapData>(MapData{width, height, std::move(rgb), scale});
  // Sample at the map's resolution, capped so the tables stay small.
  const int nx = std::min(width, 1024), ny = std::min(height, 512);
  auto f = [data](const Vec3& d) { return data->Lookup(d); };
  return std::make_unique<TabulatedEnvironment<decltype(f)>>(f, nx, ny);
}

std::unique_ptr<Light> LoadEnvironmentMap(const std::string& path, float scale) {
  auto in = OIIO::ImageInput::open(path);
  if (!in)
    throw Error(SourceLocation{path}, "cannot read the environment map: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  std::vector<float> px(static_cast<size_t>(w) * h * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, px.data())) {
    throw Error(SourceLocation{path}, "cannot read the environment map: " + in->geterror());
  }
  std::vector<Color> rgb(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < rgb.size(); ++i) {
    const float* p = &px[i * nc];
    rgb[i] = Color(p[0], p[nc > 1 ? 1 : 0], p[nc > 2 ? 2 : 0]);
  }
  return MakeEnvironmentMap(w, h, std::move(rgb), scale);
}

}  // namespace ph::raytrace
