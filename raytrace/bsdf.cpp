// The per-hit Bsdf: world ↔ shading frame, and the geometric-normal test against light leaks.
#include "raytrace/bsdf.h"

#include <type_traits>

namespace ph::raytrace {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

template <class L>
Color LobeEvalPdf(const L& lobe, const Vec3& wo, const Vec3& wi, float* pdf) {
  if constexpr (requires { lobe.EvalPdf(wo, wi, pdf); }) {
    return lobe.EvalPdf(wo, wi, pdf);
  } else {
    *pdf = lobe.Pdf(wo, wi);
    return lobe.Eval(wo, wi);
  }
}

}  // namespace

Color Bsdf::Eval(const Vec3& wo, const Vec3& wi) const {
  const Vec3 lo = frame_.ToLocal(wo), li = frame_.ToLocal(wi);
  if (lo.z == 0) return {};
  // The geometric normal decides whether wi is reflection or transmission, so interpolated
  // normals cannot let light through a surface or reflect it from behind.
  const bool reflect = Dot(wi, ng_) * Dot(wo, ng_) > 0;
  if (reflect != SameHemisphere(lo, li)) return {};
  return std::visit([&](const auto& l) { return l.Eval(lo, li); }, lobe_);
}

Color Bsdf::EvalPdf(const Vec3& wo, const Vec3& wi, float* pdf) const {
  return EvalPdf(Prepare(wo), wi, pdf);
}

Color Bsdf::EvalPdf(const Outgoing& wo, const Vec3& wi, float* pdf) const {
  const Vec3& lo = wo.local;
  *pdf = 0;
  if (const auto* diffuse = std::get_if<DiffuseLobe>(&lobe_)) {
    // The general path below for a diffuse lobe, which needs only cos θi: the same numbers.
    // Four light samples in five on the benchmark scene are on diffuse walls, and the change
    // of frame, the visit and DiffuseLobe's Eval and Pdf calls took ~135 instructions each.
    const float cos_i = Dot(wi, frame_.n);
    // Outside wo's hemisphere both Eval and Pdf are zero, whichever side ng says.
    if (lo.z == 0 || !(lo.z * cos_i > 0)) return {};
    *pdf = CosineHemispherePdf(std::abs(cos_i));
    const bool reflect = Dot(wi, ng_) * wo.dot_ng > 0;
    return reflect ? diffuse->r * kInvPi : Color(0);
  }
  const Vec3 li = frame_.ToLocal(wi);
  if (lo.z == 0) return {};
  const bool reflect = Dot(wi, ng_) * wo.dot_ng > 0;
  if (reflect != SameHemisphere(lo, li)) {
    *pdf = std::visit([&](const auto& l) { return l.Pdf(lo, li); }, lobe_);
    return {};
  }
  return std::visit(
      [&](const auto& l) {
        if constexpr (std::is_same_v<std::decay_t<decltype(l)>, CoatedLobe>) {
          return l.EvalPdf(lo, li, wo.coat, pdf);
        } else {
          return LobeEvalPdf(l, lo, li, pdf);
        }
      },
      lobe_);
}

float Bsdf::Pdf(const Vec3& wo, const Vec3& wi) const {
  const Vec3 lo = frame_.ToLocal(wo), li = frame_.ToLocal(wi);
  if (lo.z == 0) return 0;
  return std::visit([&](const auto& l) { return l.Pdf(lo, li); }, lobe_);
}

std::optional<BsdfSample> Bsdf::Sample(const Vec3& wo, float uc, Vec2 u) const {
  return Sample(Prepare(wo), uc, u);
}

std::optional<BsdfSample> Bsdf::Sample(const Outgoing& wo, float uc, Vec2 u) const {
  const Vec3& lo = wo.local;
  if (lo.z == 0) return std::nullopt;
  auto s = std::visit(
      [&](const auto& l) {
        if constexpr (std::is_same_v<std::decay_t<decltype(l)>, CoatedLobe>) {
          return l.Sample(lo, uc, u, wo.coat);
        } else {
          return l.Sample(lo, uc, u);
        }
      },
      lobe_);
  if (!s || s->pdf == 0 || IsBlack(s->f) || s->wi.z == 0) return std::nullopt;
  const Vec3 lw = s->wi;
  s->wi = frame_.ToWorld(lw);
  const bool reflect = Dot(s->wi, ng_) * wo.dot_ng > 0;
  if (reflect != SameHemisphere(lo, lw)) return std::nullopt;
  return s;
}

bool Bsdf::IsSpecular() const {
  return std::visit(
      Overloaded{
          [](const DiffuseLobe&) { return false; },
          [](const ConductorLobe& l) { return l.distrib.EffectivelySmooth(); },
          [](const DielectricLobe& l) { return l.eta == 1 || l.distrib.EffectivelySmooth(); },
          [](const ThinDielectricLobe&) { return true; }, [](const CoatedLobe&) { return false; }},
      lobe_);
}

Color Bsdf::Albedo(const Lobe& lobe) {
  return std::visit(Overloaded{[](const DiffuseLobe& l) { return l.r; },
                               [](const ConductorLobe& l) { return FrConductor(1, l.eta, l.k); },
                               [](const DielectricLobe&) { return Color(1); },
                               [](const ThinDielectricLobe&) { return Color(1); },
                               [](const CoatedLobe& l) { return l.base; }},
                    lobe);
}

}  // namespace ph::raytrace
