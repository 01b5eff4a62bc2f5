// Lights: rectangle and disc area lights, a distant light with an angular size, emissive
// triangle meshes, and the environment (uniform, studio gradient, equirectangular map).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "raytrace/distribution.h"
#include "raytrace/vec.h"

namespace ph::raytrace {

// A sampled direction toward a light from a shading point: incident radiance L along wi
// (W/(m²·sr)), the distance to the light (m, infinity for infinite lights) and the pdf per
// unit solid angle (a discrete 1 for delta lights).
struct LightSample {
  Color L;
  Vec3 wi;
  float distance = 0;
  float pdf = 0;
  bool delta = false;
};

// Where a ray met a light: the point and the light's surface normal there (world space).
struct LightHit {
  float t = 0;
  Vec3 p;
  Vec3 n;
};

class Light {
 public:
  virtual ~Light() = default;
  // `p` is the world-space shading point (m), `u` a 2-D sample.
  virtual std::optional<LightSample> Sample(const Vec3& p, Vec2 u) const = 0;
  // Solid-angle pdf that Sample from p picks wi, given where the ray along wi met the light
  // (`hit` is ignored by infinite lights).
  virtual float Pdf(const Vec3& p, const Vec3& wi, const LightHit& hit) const = 0;
  // Radiance leaving the light toward -wi at `hit` (area) or arriving along wi (infinite).
  virtual Color Le(const Vec3& wi, const LightHit& hit) const = 0;
  // Analytic ray intersection for lights that are not in the BVH (rectangles, discs).
  virtual std::optional<LightHit> Intersect(const Vec3&, const Vec3&, float) const {
    return std::nullopt;
  }
  // True for lights that Intersect can hit (rectangles, discs).
  virtual bool IsAnalytic() const { return false; }
  virtual bool IsInfinite() const { return false; }
  // Infinite lights need the scene's bounding sphere for nothing but their power estimate.
  virtual void SetSceneRadius(float) {}

  // Sample and Pdf for a shading point whose BSDF reflects only, into the hemisphere about the
  // unit normal `n` (zero: a BSDF that also transmits, which takes Sample and Pdf as they are).
  // An infinite light's samples are folded onto that hemisphere: a direction below it is
  // mirrored through the tangent plane, so the density there is p(w) + p(mirrored w) and none
  // of it lies where the BSDF is zero. Unfolded, 51% of the environment's samples on the
  // benchmark scene fell below the hemisphere and were drawn, evaluated and thrown away. Other
  // lights are left as they are.
  // Virtual so that a light can do it in one call: here, in terms of Sample, Pdf and Le.
  virtual std::optional<LightSample> SampleHemisphere(const Vec3& p, const Vec3& n, Vec2 u) const;
  virtual float PdfHemisphere(const Vec3& p, const Vec3& n, const Vec3& wi,
                              const LightHit& hit) const;
};

// A one-sided rectangle (a softbox) at `corner` spanned by perpendicular edges `edge_u`,
// `edge_v` (m); it emits `radiance` toward cross(edge_u, edge_v).
std::unique_ptr<Light> MakeRectLight(const Vec3& corner, const Vec3& edge_u, const Vec3& edge_v,
                                     const Color& radiance);
// A one-sided disc of `radius_m` at `center`, emitting toward `normal`.
std::unique_ptr<Light> MakeDiscLight(const Vec3& center, const Vec3& normal, float radius_m,
                                     const Color& radiance);
// The sun or a far key light: toward `to_light` (unit), a cone of half-angle
// `half_angle_rad` (0 gives a delta light), delivering `irradiance` (W/m² per channel) on a
// surface facing it.
std::unique_ptr<Light> MakeDistantLight(const Vec3& to_light, float half_angle_rad,
                                        const Color& irradiance);

// An emissive triangle mesh (world-space triangles) sampled by area. It emits on the front
// side only: where the vertex normals point (`n_W`, one per vertex, may be empty), else the
// side from which the triangle's vertices run counter-clockwise.
std::unique_ptr<Light> MakeMeshLight(const std::vector<Vec3>& p_W, const std::vector<Vec3>& n_W,
                                     const std::vector<uint32_t>& indices, const Color& radiance);

// Environments: radiance arriving along every direction that escapes the scene. Y is up;
// the map's centre column looks along −z.
std::unique_ptr<Light> MakeUniformEnvironment(const Color& radiance);
// A studio/sky gradient: `ground` below the horizon, `horizon` at it and `zenith` overhead.
std::unique_ptr<Light> MakeGradientEnvironment(const Color& zenith, const Color& horizon,
                                               const Color& ground);
// An equirectangular HDR/EXR map read with OpenImageIO, scaled by `scale`; throws ph::Error
// when the file cannot be read.
std::unique_ptr<Light> LoadEnvironmentMap(const std::string& path, float scale = 1);
// A map in memory: width × height linear RGB texels, rows from the top (+y).
std::unique_ptr<Light> MakeEnvironmentMap(int width, int height, std::vector<Color> rgb,
                                          float scale = 1);

// Equirectangular mapping between directions and [0, 1)².
Vec2 DirectionToEquirect(const Vec3& d);
Vec3 EquirectToDirection(Vec2 uv);

}  // namespace ph::raytrace
