// The skin's relief: grooves about each joint's axis, the palm's lines in the palm's plane and
// a lattice value noise, each with its analytic gradient.
#include "scene/skin_relief.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "core/error.h"
#include "scene/skeleton.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// Closer to a joint's axis than this (m) the angle round the finger is measured against this
// radius instead, so that its gradient stays bounded on the axis.
constexpr float kMinRadius = 0.004f;
// Creases fade out between these distances from their joint's axis (m), so that they stay on
// their own digit and do not reach the one beside it (Site::fade_start, fade_end).
constexpr float kFadeStart = 0.010f, kFadeEnd = 0.013f;
constexpr float kMcpFadeStart = 0.013f, kMcpFadeEnd = 0.016f;

// The cubic smoothstep and its derivative in x.
float Step(float e0, float e1, float x, float* d) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  *d = t > 0 && t < 1 ? 6 * t * (1 - t) / (e1 - e0) : 0;
  return t * t * (3 - 2 * t);
}

// A groove's profile across it: 1 at t = 0, 0 with zero slope at |t| = 1; and its derivative.
float Groove(float t, float* d) {
  const float u = 1 - t * t;
  if (u <= 0) {
    *d = 0;
    return 0;
  }
  *d = -4 * t * u;
  return u * u;
}

// A lattice value in [0, 1] from integer coordinates (a 32-bit integer hash).
float Lattice(int x, int y, int z, uint32_t seed) {
  uint32_t h = seed ^ (static_cast<uint32_t>(x) * 0x8da6b343u) ^
               (static_cast<uint32_t>(y) * 0xd8163841u) ^ (static_cast<uint32_t>(z) * 0xcb1ab31fu);
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// Trilinear value noise in [0, 1] with the cubic fade, and its gradient in q (per unit of q).
float ValueNoise(const Vec3& q, uint32_t seed, Vec3* grad) {
  const float fx = std::floor(q.x), fy = std::floor(q.y), fz = std::floor(q.z);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  const float tx = q.x - fx, ty = q.y - fy, tz = q.z - fz;
  const float sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty), sz = tz * tz * (3 - 2 * tz);
  const float dx = 6 * tx * (1 - tx), dy = 6 * ty * (1 - ty), dz = 6 * tz * (1 - tz);
  float c[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        c[i][j][k] = Lattice(ix + i, iy + j, iz + k, seed);
  // Along x first, then y, then z, carrying the derivatives.
  float e[2][2], ex[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) {
      e[j][k] = c[0][j][k] + sx * (c[1][j][k] - c[0][j][k]);
      ex[j][k] = dx * (c[1][j][k] - c[0][j][k]);
    }
  float f[2], fxd[2], fyd[2];
  for (int k = 0; k < 2; ++k) {
    f[k] = e[0][k] + sy * (e[1][k] - e[0][k]);
    fxd[k] = ex[0][k] + sy * (ex[1][k] - ex[0][k]);
    fyd[k] = dy * (e[1][k] - e[0][k]);
  }
  if (grad) {
    *grad = {fxd[0] + sz * (fxd[1] - fxd[0]), fyd[0] + sz * (fyd[1] - fyd[0]), dz * (f[1] - f[0])};
  }
  return f[0] + sz * (f[1] - f[0]);
}

}  // namespace

void ValidateSkinRelief(const SkinReliefOptions& o) {
  auto check = [](float v, float lo, float hi, const char* name) {
    if (!(v >= lo && v <= hi)) {
      throw Error(std::string("skin relief: ") + name + " must lie in [" + std::to_string(lo) +
                  ", " + std::to_string(hi) + "] m");
    }
  };
  for (auto [v, name] : {std::pair{o.dorsal_depth_m, "dorsal_depth_m"},
                         {o.mcp_depth_m, "mcp_depth_m"},
                         {o.palmar_depth_m, "palmar_depth_m"},
                         {o.palm_line_depth_m, "palm_line_depth_m"},
                         {o.pore_depth_m, "pore_depth_m"},
                         {o.fine_depth_m, "fine_depth_m"}})
    check(v, 0, 0.001f, name);
  for (auto [v, name] : {std::pair{o.dorsal_width_m, "dorsal_width_m"},
                         {o.palmar_width_m, "palmar_width_m"},
                         {o.palm_line_width_m, "palm_line_width_m"}})
    check(v, 0.0001f, 0.005f, name);
  for (auto [v, name] : {std::pair{o.pore_size_m, "pore_size_m"}, {o.fine_size_m, "fine_size_m"}})
    check(v, 0.00005f, 0.005f, name);
  if (!(o.cavity_darkening >= 0 && o.cavity_darkening <= 1)) {
    throw Error("skin relief: cavity_darkening must lie in [0, 1]");
  }
  check(o.dorsal_spacing_m, 0.5f * o.dorsal_width_m, 0.005f,
        "dorsal_spacing_m (at least half of dorsal_width_m)");
  if (o.dorsal_count < 0 || o.dorsal_count > 6 || o.mcp_count < 0 || o.mcp_count > 6) {
    throw Error("skin relief: dorsal_count and mcp_count must be integers in [0, 6]");
  }
}

SkinRelief::SkinRelief(const solver::ArmModel& model, const SkinReliefOptions& options)
    : options_(options) {
  ValidateSkinRelief(options);
  solver::ArmData data;
  solver::ForwardKinematics(model, RestPose(model), &data);
  const SkinReliefOptions& o = options_;

  // Grooves n of them `spacing` apart about the centre, the middle one deepest.
  auto wrinkles = [](int n, float spacing, float depth, Site* s) {
    const float mid = 0.5f * static_cast<float>(n - 1);
    for (int i = 0; i < n; ++i) {
      const float taper = mid > 0 ? 1 - 0.4f * std::abs(static_cast<float>(i) - mid) / mid : 1;
      s->back_offset.push_back((static_cast<float>(i) - mid) * spacing);
      s->back_depth.push_back(taper * depth);
    }
  };
  // A site at joint j of digit `finger` (1..5), between the joint before (`prev`, a position)
  // and the next point along the digit.
  auto site = [&](int finger, int j, const Eigen::Vector3d& prev, const Eigen::Vector3d& next,
                  bool mcp, std::vector<float> palm_offsets) {
    Site s;
    s.joint = j;
    s.mcp = mcp;
    const Eigen::Vector3d c = data.p_KJ[j];
    const Eigen::Vector3d axis = ((c - prev).normalized() + (next - c).normalized()).normalized();
    const Eigen::Vector3d up = data.R_KJ[j - 1].col(2) + data.R_KJ[j].col(2);
    Eigen::Vector3d dorsal = (up - up.dot(axis) * axis).normalized();
    // The pad is on the palm's side: whatever the bone frames, the back faces away from it.
    const Eigen::Vector3d pad = data.p_KP[finger - 1] - c;
    if ((pad - pad.dot(axis) * axis).dot(dorsal) > 0) dorsal = -dorsal;
    s.fade_start = mcp ? kMcpFadeStart : kFadeStart;
    s.fade_end = mcp ? kMcpFadeEnd : kFadeEnd;
    s.centre = ToVec3(c);
    s.axis = ToVec3(axis);
    s.dorsal = ToVec3(dorsal);
    if (mcp) {
      wrinkles(o.mcp_depth_m > 0 ? o.mcp_count : 0, 1.5f * o.dorsal_spacing_m, o.mcp_depth_m, &s);
      s.back_half_width = 0.75f * o.dorsal_width_m;
    } else {
      wrinkles(o.dorsal_depth_m > 0 ? o.dorsal_count : 0, o.dorsal_spacing_m, o.dorsal_depth_m, &s);
      s.back_half_width = 0.5f * o.dorsal_width_m;
    }
    if (o.palmar_depth_m > 0) s.palm_offset = std::move(palm_offsets);
    s.palm_half_width = 0.5f * o.palmar_width_m;
    for (float a : s.back_offset)
      s.reach = std::max(s.reach, std::abs(a) + s.back_half_width);
    for (float a : s.palm_offset)
      s.reach = std::max(s.reach, std::abs(a) + s.palm_half_width);
    if (s.reach > 0) sites_.push_back(std::move(s));
  };
  // Each digit's sites and the sphere about them that they reach.
  auto close_digit = [&](size_t begin) {
    if (begin == sites_.size()) return;
    Digit d;
    d.begin = begin;
    d.end = sites_.size();
    for (size_t i = begin; i < d.end; ++i)
      d.centre += sites_[i].centre / static_cast<float>(d.end - begin);
    float r = 0;
    for (size_t i = begin; i < d.end; ++i) {
      r = std::max(r, raytrace::Length(sites_[i].centre - d.centre) +
                          std::hypot(sites_[i].reach, sites_[i].fade_end));
    }
    d.radius2 = r * r;
    digits_.push_back(d);
  };
  // A double crease: two lines 1 mm apart about `at`.
  auto pair = [](float at) { return std::vector<float>{at - 0.0005f, at + 0.0005f}; };
  // The thumb: MCP flexion (joint 9) and IP (10); CMC at 7.
  const Eigen::Vector3d thumb_tip = FingertipEnd(model, data, 1);
  site(1, 9, data.p_KJ[7], data.p_KJ[10], true, pair(0));
  site(1, 10, data.p_KJ[9], thumb_tip, false, {0});
  close_digit(0);
  for (int finger = 2; finger <= 5; ++finger) {
    const size_t begin = sites_.size();
    const int first = solver::FingerFirstJoint(finger);
    const int mcp = first + 1, pip = first + 2, dip = first + 3;
    const float proximal = static_cast<float>((data.p_KJ[pip] - data.p_KJ[mcp]).norm());
    site(finger, mcp, data.p_KJ[solver::kWristFlexion], data.p_KJ[pip], true, pair(proximal / 3));
    site(finger, pip, data.p_KJ[mcp], data.p_KJ[dip], false, pair(0));
    site(finger, dip, data.p_KJ[pip], FingertipEnd(model, data, finger), false, {0});
    close_digit(begin);
  }

  // The palm's frame from the wrist and the index and little fingers' MCPs; the back is the
  // side that faces up at the rest pose (a hand resting palm down above the keys).
  const Eigen::Vector3d wrist = data.p_KJ[solver::kWristFlexion];
  const Eigen::Vector3d index = data.p_KJ[solver::FingerFirstJoint(2) + 1];
  const Eigen::Vector3d little = data.p_KJ[solver::FingerFirstJoint(5) + 1];
  Eigen::Vector3d knuckles = Eigen::Vector3d::Zero();
  for (int finger = 2; finger <= 5; ++finger)
    knuckles += 0.25 * data.p_KJ[solver::FingerFirstJoint(finger) + 1];
  const Eigen::Vector3d along = (knuckles - wrist).normalized();
  Eigen::Vector3d across = little - index;
  across = (across - across.dot(along) * along).normalized();
  Eigen::Vector3d back = across.cross(along);
  if (back.y() < 0) back = -back;
  palm_origin_ = ToVec3(wrist);
  palm_across_ = ToVec3(across);
  palm_along_ = ToVec3(along);
  palm_back_ = ToVec3(back);
  palm_u0_ = static_cast<float>((index - wrist).dot(across));
  palm_u1_ = static_cast<float>((little - wrist).dot(across));
  palm_length_ = static_cast<float>((knuckles - wrist).dot(along));
  if (o.palm_line_depth_m > 0) {
    // (ξ, η): ξ from the index's MCP (0) to the little finger's (1) across the palm, η from the
    // wrist (0) to the knuckles (1), as the lines run on an adult palm.
    const std::vector<std::vector<std::pair<float, float>>> lines = {
        // distal transverse: from the ulnar border to the web of the index and middle fingers
        {{1.2f, 0.74f}, {0.85f, 0.76f}, {0.55f, 0.80f}, {0.35f, 0.90f}},
        // proximal transverse: from the radial border, obliquely toward the ulnar side
        {{-0.12f, 0.74f}, {0.2f, 0.67f}, {0.55f, 0.61f}, {0.85f, 0.56f}},
        // thenar: round the ball of the thumb from the radial border toward the wrist
        {{-0.12f, 0.74f}, {0.03f, 0.58f}, {0.1f, 0.40f}, {0.1f, 0.22f}, {0.03f, 0.06f}}};
    for (const auto& line : lines) {
      std::vector<Eigen::Vector2f> pts;
      for (auto [xi, eta] : line)
        pts.emplace_back(palm_u0_ + xi * (palm_u1_ - palm_u0_), eta * palm_length_);
      lines_.push_back(std::move(pts));
    }
  }
}

float SkinRelief::Sites(const Vec3& p, Vec3* grad) const {
  float h = 0;
  for (const Digit& digit : digits_) {
    if (raytrace::LengthSquared(p - digit.centre) >= digit.radius2) continue;
    for (size_t i = digit.begin; i < digit.end; ++i)
      h += SiteHeight(sites_[i], p, grad);
  }
  return h;
}

float SkinRelief::SiteHeight(const Site& s, const Vec3& p, Vec3* grad) const {
  const Vec3 l = p - s.centre;
  const float a = Dot(l, s.axis);
  if (std::abs(a) >= s.reach) return 0;
  const Vec3 r = l - a * s.axis;
  const float rho = raytrace::Length(r);
  if (rho >= s.fade_end) return 0;
  // cos of the angle from the back round the finger, and its gradient (r ⟂ axis ⟂ dorsal).
  const float rr = std::max(rho, kMinRadius);
  const float cos_back = Dot(r, s.dorsal) / rr;
  const Vec3 dcos = rho > kMinRadius ? (s.dorsal - (cos_back / rho) * r) / rho : s.dorsal / rr;
  float dfade;
  const float fade = 1 - Step(s.fade_start, s.fade_end, rho, &dfade);
  const Vec3 dfade_v = rho > 0 ? (-dfade / rho) * r : Vec3(0);
  // The wrinkles cover the back; the flexion creases wrap further round toward the sides.
  float dback, dpalm;
  const float back = Step(0.25f, 0.75f, cos_back, &dback);
  const float palm = Step(0.05f, 0.55f, -cos_back, &dpalm);
  float groove_back = 0, dgroove_back = 0, groove_palm = 0, dgroove_palm = 0;
  if (back > 0) {
    for (size_t i = 0; i < s.back_offset.size(); ++i) {
      float d;
      groove_back += s.back_depth[i] * Groove((a - s.back_offset[i]) / s.back_half_width, &d);
      dgroove_back += s.back_depth[i] * d / s.back_half_width;
    }
  }
  if (palm > 0) {
    for (float offset : s.palm_offset) {
      float d;
      groove_palm += options_.palmar_depth_m * Groove((a - offset) / s.palm_half_width, &d);
      dgroove_palm += options_.palmar_depth_m * d / s.palm_half_width;
    }
  }
  const float depth = fade * (back * groove_back + palm * groove_palm);
  if (grad) {
    // ∂/∂p of fade · (back · G_b + palm · G_p), with ∂a/∂p = axis.
    const Vec3 dmask = (groove_back * dback - groove_palm * dpalm) * dcos;
    *grad -= (back * groove_back + palm * groove_palm) * dfade_v +
             fade * (dmask + (back * dgroove_back + palm * dgroove_palm) * s.axis);
  }
  return -depth;
}

float SkinRelief::PalmLines(const Vec3& p, Vec3* grad) const {
  if (lines_.empty()) return 0;
  const Vec3 l = p - palm_origin_;
  // Only the palm's side: the lines are cut straight through the hand and seen from below.
  float dside;
  const float side = Step(0.002f, 0.006f, -Dot(l, palm_back_), &dside);
  if (side <= 0) return 0;
  const Eigen::Vector2f q(Dot(l, palm_across_), Dot(l, palm_along_));
  const float hw = 0.5f * options_.palm_line_width_m;
  if (q.y() < -hw || q.y() > palm_length_ + hw) return 0;
  float groove = 0;
  Eigen::Vector2f dgroove(0, 0);
  for (const auto& line : lines_) {
    // The nearest point of the polyline.
    float best = 1e30f;
    Eigen::Vector2f nearest(0, 0);
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      const Eigen::Vector2f e = line[k + 1] - line[k];
      const float t = std::clamp((q - line[k]).dot(e) / e.squaredNorm(), 0.0f, 1.0f);
      const Eigen::Vector2f c = line[k] + t * e;
      const float d2 = (q - c).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = c;
      }
    }
    const float dist = std::sqrt(best);
    if (dist >= hw) continue;
    float d;
    groove += Groove(dist / hw, &d);
    if (dist > 0) dgroove += (d / (hw * dist)) * (q - nearest);
  }
  const float depth = options_.palm_line_depth_m;
  if (grad) {
    const Vec3 dq = dgroove.x() * palm_across_ + dgroove.y() * palm_along_;
    *grad -= depth * (side * dq - groove * dside * palm_back_);
  }
  return -depth * side * groove;
}

float SkinRelief::Noise(const Vec3& p, Vec3* grad) const {
  float h = 0;
  if (options_.pore_depth_m > 0) {
    // Pits where the noise rises past 0.62: a pore in a few cells out of ten.
    const float f = 1 / options_.pore_size_m;
    Vec3 g;
    const float n = ValueNoise(f * p, 0x9e3779b9u, grad ? &g : nullptr);
    constexpr float kThreshold = 0.62f, kSpan = 1 - kThreshold;
    if (n > kThreshold) {
      const float t = (n - kThreshold) / kSpan;
      h -= options_.pore_depth_m * t * t;
      if (grad) *grad -= (options_.pore_depth_m * 2 * t / kSpan * f) * g;
    }
  }
  if (options_.fine_depth_m > 0) {
    const float f = 1 / options_.fine_size_m;
    Vec3 g;
    const float n = ValueNoise(f * p, 0x85ebca6bu, grad ? &g : nullptr);
    h -= options_.fine_depth_m * n;
    if (grad) *grad -= (options_.fine_depth_m * f) * g;
  }
  return h;
}

namespace {

class CreasedSkin : public raytrace::Texture {
 public:
  CreasedSkin(std::shared_ptr<const raytrace::Texture> base, const raytrace::Color& base_color,
              std::shared_ptr<const SkinRelief> relief)
      : base_(std::move(base)),
        base_color_(base_color),
        relief_(std::move(relief)),
        per_m_(relief_->options().cavity_darkening / 0.0005f) {}
  raytrace::Color Eval(const raytrace::TextureContext& ctx) const override {
    const raytrace::Color c = base_ ? base_->Eval(ctx) : base_color_;
    const float depth = -relief_->Height(ctx.p_rest, nullptr);
    return c * (1 - std::min(per_m_ * std::max(depth, 0.0f), relief_->options().cavity_darkening));
  }

 private:
  std::shared_ptr<const raytrace::Texture> base_;
  raytrace::Color base_color_;
  std::shared_ptr<const SkinRelief> relief_;
  float per_m_;
};

}  // namespace

std::shared_ptr<const raytrace::Texture> MakeCreasedSkinTexture(
    std::shared_ptr<const raytrace::Texture> base, const raytrace::Color& base_color,
    std::shared_ptr<const SkinRelief> relief) {
  return std::make_shared<CreasedSkin>(std::move(base), base_color, std::move(relief));
}

float SkinRelief::Height(const Vec3& p, Vec3* grad) const {
  if (grad) *grad = Vec3(0);
  return Sites(p, grad) + PalmLines(p, grad) + Noise(p, grad);
}

raytrace::Color SkinRelief::Eval(const raytrace::TextureContext& ctx) const {
  return raytrace::Color(Height(ctx.p_rest, nullptr));
}

Vec3 SkinRelief::RestGradient(const raytrace::TextureContext& ctx, float) const {
  Vec3 g;
  Height(ctx.p_rest, &g);
  return g;
}

}  // namespace ph::scene
