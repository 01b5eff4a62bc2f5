// Area, distant and mesh lights: sampling, pdfs and analytic intersection.
#include "raytrace/light.h"

#include "core/error.h"
#include "raytrace/bsdf.h"

namespace ph::raytrace {
namespace {

// Converts an area-measure pdf at a light point to solid angle from the shading point.
float AreaToSolidAngle(float pdf_area, float dist, float cos_light) {
  if (cos_light <= 0) return 0;
  return pdf_area * dist * dist / cos_light;
}

class RectLight final : public Light {
 public:
  RectLight(const Vec3& c, const Vec3& u, const Vec3& v, const Color& l)
      : c_(c), u_(u), v_(v), n_(Normalize(Cross(u, v))), l_(l), area_(Length(Cross(u, v))) {}

  std::optional<LightSample> Sample(const Vec3& p, Vec2 u) const override {
    const Vec3 q = c_ + u.x * u_ + u.y * v_;
    const Vec3 d = q - p;
    const float dist = Length(d);
    if (dist == 0) return std::nullopt;
    const Vec3 wi = d / dist;
    const float pdf = AreaToSolidAngle(1 / area_, dist, -Dot(wi, n_));
    if (pdf == 0) return std::nullopt;
    return LightSample{l_, wi, dist, pdf, false};
  }
  float Pdf(const Vec3& p, const Vec3& wi, const LightHit& hit) const override {
    return AreaToSolidAngle(1 / area_, Length(hit.p - p), -Dot(wi, n_));
  }
  Color Le(const Vec3& wi, const LightHit&) const override {
    return Dot(wi, n_) < 0 ? l_ : Color(0);
  }
  bool IsAnalytic() const override { return true; }
  std::optional<LightHit> Intersect(const Vec3& o, const Vec3& d, float tmax) const override {
    const float dn = Dot(d, n_);
    if (dn == 0) return std::nullopt;
    const float t = Dot(c_ - o, n_) / dn;
    if (!(t > 0 && t < tmax)) return std::nullopt;
    const Vec3 q = o + t * d;
    const float a = Dot(q - c_, u_) / LengthSquared(u_);
    const float b = Dot(q - c_, v_) / LengthSquared(v_);
    if (a < 0 || a > 1 || b < 0 || b > 1) return std::nullopt;
    return LightHit{t, q, n_};
  }

 private:
  Vec3 c_, u_, v_, n_;
  Color l_;
  float area_;
};

class DiscLight final : public Light {
 public:
  DiscLight(const Vec3& c, const Vec3& n, float r, const Color& l)
      : c_(c), frame_(Frame::FromZ(n)), r_(r), l_(l), area_(kPi * r * r) {}

  std::optional<LightSample> Sample(const Vec3& p, Vec2 u) const override {
    const Vec2 d2 = SampleUniformDisk(u);
    const Vec3 q = c_ + frame_.ToWorld(Vec3(r_ * d2.x, r_ * d2.y, 0));
    const Vec3 d = q - p;
    const float dist = Length(d);
    if (dist == 0) return std::nullopt;
    const Vec3 wi = d / dist;
    const float pdf = AreaToSolidAngle(1 / area_, dist, -Dot(wi, frame_.n));
    if (pdf == 0) return std::nullopt;
    return LightSample{l_, wi, dist, pdf, false};
  }
  float Pdf(const Vec3& p, const Vec3& wi, const LightHit& hit) const override {
    return AreaToSolidAngle(1 / area_, Length(hit.p - p), -Dot(wi, frame_.n));
  }
  Color Le(const Vec3& wi, const LightHit&) const override {
    return Dot(wi, frame_.n) < 0 ? l_ : Color(0);
  }
  bool IsAnalytic() const override { return true; }
  std::optional<LightHit> Intersect(const Vec3& o, const Vec3& d, float tmax) const override {
    const float dn = Dot(d, frame_.n);
    if (dn == 0) return std::nullopt;
    const float t = Dot(c_ - o, frame_.n) / dn;
    if (!(t > 0 && t < tmax)) return std::nullopt;
    const Vec3 q = o + t * d;
    if (LengthSquared(q - c_) > r_ * r_) return std::nullopt;
    return LightHit{t, q, frame_.n};
  }

 private:
  Vec3 c_;
  Frame frame_;
  float r_;
  Color l_;
  float area_;
};

class DistantLight final : public Light {
 public:
  DistantLight(const Vec3& w, float half_angle, const Color& e)
      : frame_(Frame::FromZ(w)), cos_max_(std::cos(half_angle)), delta_(half_angle == 0) {
    // A cone of half-angle θ about the normal delivers E = L π sin²θ.
    const float s = std::sin(half_angle);
    l_ = delta_ ? e : e / (kPi * s * s);
  }
  std::optional<LightSample> Sample(const Vec3&, Vec2 u) const override {
    if (delta_) return LightSample{l_, frame_.n, kInfinity, 1, true};
    const Vec3 wi = frame_.ToWorld(SampleUniformCone(u, cos_max_));
    return LightSample{l_, wi, kInfinity, UniformConePdf(cos_max_), false};
  }
  float Pdf(const Vec3&, const Vec3& wi, const LightHit&) const override {
    if (delta_ || Dot(wi, frame_.n) < cos_max_) return 0;
    return UniformConePdf(cos_max_);
  }
  Color Le(const Vec3& wi, const LightHit&) const override {
    if (delta_ || Dot(wi, frame_.n) < cos_max_) return {};
    return l_;
  }
  bool IsInfinite() const override { return true; }

 private:
  static constexpr float kInfinity = 1e30f;
  Frame frame_;
  float cos_max_;
  bool delta_;
  Color l_;
};

class MeshLight final : public Light {
 public:
  MeshLight(const std::vector<Vec3>& p, const std::vector<Vec3>& n,
            const std::vector<uint32_t>& idx, const Color& l)
      : p_(p), idx_(idx), l_(l), areas_(Areas(p, idx)) {
    area_ = 0;
    for (size_t i = 0; i < idx.size() / 3; ++i) {
      area_ += TriangleArea(i);
      const Vec3 &a = p[idx[3 * i]], &b = p[idx[3 * i + 1]], &c = p[idx[3 * i + 2]];
      Vec3 fn = Cross(b - a, c - a);
      fn = LengthSquared(fn) > 0 ? Normalize(fn) : Vec3(0, 1, 0);
      if (!n.empty() && Dot(fn, n[idx[3 * i]] + n[idx[3 * i + 1]] + n[idx[3 * i + 2]]) < 0) {
        fn = -fn;
      }
      triangles_.push_back({{a, b, c}, fn});
    }
  }
  std::optional<LightSample> Sample(const Vec3& p, Vec2 u) const override {
    // A triangle by area; the position of u.x inside its bin is uniform again and becomes
    // the second barycentric coordinate.
    int tri = 0;
    const float x = areas_.Sample(u.x, nullptr, &tri);
    const float u1 = std::clamp(x * areas_.size() - tri, 0.0f, 0x1.fffffep-1f);
    const Triangle& t = triangles_[tri];
    const Vec3 &a = t.p[0], &b = t.p[1], &c = t.p[2];
    // Uniform point on the triangle (Heitz 2019's square-root-free variant not needed here).
    const float su = std::sqrt(u.y);
    const Vec3 q = (1 - su) * a + su * (1 - u1) * b + su * u1 * c;
    const Vec3 d = q - p;
    const float dist = Length(d);
    if (dist == 0) return std::nullopt;
    const Vec3 wi = d / dist;
    const float pdf = AreaToSolidAngle(1 / area_, dist, -Dot(wi, t.n));
    if (pdf == 0) return std::nullopt;
    return LightSample{l_, wi, dist, pdf, false};
  }
  float Pdf(const Vec3& p, const Vec3& wi, const LightHit& hit) const override {
    return AreaToSolidAngle(1 / area_, Length(hit.p - p), -Dot(wi, hit.n));
  }
  // Not folded (an area light): Sample without Light's checks around a virtual call.
  std::optional<LightSample> SampleHemisphere(const Vec3& p, const Vec3&, Vec2 u) const override {
    return Sample(p, u);
  }
  Color Le(const Vec3& wi, const LightHit& hit) const override {
    return Dot(wi, hit.n) < 0 ? l_ : Color(0);
  }

 private:
  static Distribution1D Areas(const std::vector<Vec3>& p, const std::vector<uint32_t>& idx) {
    std::vector<float> a(idx.size() / 3);
    for (size_t i = 0; i < a.size(); ++i) {
      a[i] = 0.5f *
             Length(Cross(p[idx[3 * i + 1]] - p[idx[3 * i]], p[idx[3 * i + 2]] - p[idx[3 * i]]));
    }
    return Distribution1D(a);
  }
  float TriangleArea(size_t i) const {
    return 0.5f * Length(Cross(p_[idx_[3 * i + 1]] - p_[idx_[3 * i]],
                               p_[idx_[3 * i + 2]] - p_[idx_[3 * i]]));
  }
  std::vector<Vec3> p_;
  std::vector<uint32_t> idx_;
  // Each triangle's vertices and the normal of its emitting side, in one record: a sample
  // reads it, not the index list, three positions and a normal from four arrays.
  struct Triangle {
    Vec3 p[3];
    Vec3 n;
  };
  std::vector<Triangle> triangles_;
  Color l_;
  Distribution1D areas_;
  float area_;
};

void CheckRadiance(const Color& l, const char* what) {
  if (!IsFinite(l) || MinComponent(l) < 0) {
    throw Error(std::string(what) + ": radiance must be finite and non-negative");
  }
}

}  // namespace

std::optional<LightSample> Light::SampleHemisphere(const Vec3& p, const Vec3& n, Vec2 u) const {
  auto ls = Sample(p, u);
  if (!ls || ls->delta || !IsInfinite() || (n.x == 0 && n.y == 0 && n.z == 0)) return ls;
  // w and its mirror image are the two directions that fold onto the same one.
  const float c = Dot(ls->wi, n);
  const Vec3 mirrored = ls->wi - (2 * c) * n;
  const float pdf_mirrored = Pdf(p, mirrored, {});
  if (c < 0) {
    ls->wi = mirrored;
    ls->L = Le(mirrored, {});
  }
  ls->pdf += pdf_mirrored;
  return ls;
}

float Light::PdfHemisphere(const Vec3& p, const Vec3& n, const Vec3& wi,
                           const LightHit& hit) const {
  if (!IsInfinite() || (n.x == 0 && n.y == 0 && n.z == 0)) return Pdf(p, wi, hit);
  const float c = Dot(wi, n);
  if (!(c > 0)) return 0;
  return Pdf(p, wi, hit) + Pdf(p, wi - (2 * c) * n, hit);
}

std::unique_ptr<Light> MakeRectLight(const Vec3& corner, const Vec3& edge_u, const Vec3& edge_v,
                                     const Color& radiance) {
  CheckRadiance(radiance, "rectangle light");
  const float lu = Length(edge_u), lv = Length(edge_v);
  if (!(lu > 0) || !(lv > 0) || std::abs(Dot(edge_u, edge_v)) > 1e-4f * lu * lv) {
    throw Error("rectangle light: the edges must be non-zero and perpendicular");
  }
  return std::make_unique<RectLight>(corner, edge_u, edge_v, radiance);
}

std::unique_ptr<Light> MakeDiscLight(const Vec3& center, const Vec3& normal, float radius_m,
                                     const Color& radiance) {
  CheckRadiance(radiance, "disc light");
  if (!(radius_m > 0) || !(Length(normal) > 0)) {
    throw Error("disc light: the radius and the normal must be non-zero");
  }
  return std::make_unique<DiscLight>(center, Normalize(normal), radius_m, radiance);
}

std::unique_ptr<Light> MakeDistantLight(const Vec3& to_light, float half_angle_rad,
                                        const Color& irradiance) {
  CheckRadiance(irradiance, "distant light");
  if (!(Length(to_light) > 0) || !(half_angle_rad >= 0 && half_angle_rad < kPi / 2)) {
    throw Error("distant light: needs a direction and a half-angle in [0, 90°)");
  }
  return std::make_unique<DistantLight>(Normalize(to_light), half_angle_rad, irradiance);
}

std::unique_ptr<Light> MakeMeshLight(const std::vector<Vec3>& p_W, const std::vector<Vec3>& n_W,
                                     const std::vector<uint32_t>& indices, const Color& radiance) {
  CheckRadiance(radiance, "emissive mesh");
  if (indices.empty()) throw Error("emissive mesh: no triangles");
  return std::make_unique<MeshLight>(p_W, n_W, indices, radiance);
}

}  // namespace ph::raytrace
