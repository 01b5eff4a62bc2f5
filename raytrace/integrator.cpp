// The path tracer's inner loop (pbrt-v4's PathIntegrator, §13.4, with power-heuristic MIS).
#include "raytrace/integrator.h"

#include <limits>
#include <utility>
#include <variant>

#include "raytrace/bump.h"
#include "raytrace/microfacet.h"
#include "raytrace/subsurface.h"

namespace ph::raytrace {
namespace {

constexpr float kFar = 1e30f;

struct LightRayHit {
  int light = -1;
  LightHit hit;
};

// The nearest analytic light (rectangle, disc) along the ray before tmax.
LightRayHit NearestLight(const Scene& scene, const Ray& ray, float tmax) {
  LightRayHit best;
  for (const int i : scene.analytic_lights()) {
    if (auto h = scene.lights()[i]->Intersect(ray.o, ray.d, tmax)) {
      tmax = h->t;
      best = {i, *h};
    }
  }
  return best;
}

// True when something, geometry or another light's body, blocks the shadow ray.
bool ShadowBlocked(const Scene& scene, const Ray& ray, int target_light) {
  for (const int i : scene.analytic_lights()) {
    if (i != target_light && scene.lights()[i]->Intersect(ray.o, ray.d, ray.tmax)) return true;
  }
  return scene.Occluded(ray);
}

}  // namespace

Color TracePath(const Scene& scene, Ray ray, Sampler& sampler, const PathOptions& options,
                FirstHit* first, RayCounts* counts) {
  // Counted locally and added to *counts once, on return: the caller's counters may share a
  // cache line with another thread's, and the loop's stores must not alias the scene.
  RayCounts local;
  const auto& lights = scene.lights();
  const int num_lights = static_cast<int>(lights.size());
  const bool all_lights = options.sample_all_lights;
  // The probability that next-event estimation samples a given light.
  const float select_pdf = all_lights ? 1.0f : num_lights > 0 ? 1.0f / num_lights : 0;

  Color radiance(0), beta(1);
  float eta_scale = 1;
  // The camera ray takes emission at full weight, as a specular bounce would.
  bool specular = true;
  float prev_pdf = 0;
  Vec3 prev_p;
  // The previous vertex's reflection hemisphere (Bsdf::ReflectionHemisphere), which its light
  // samples of infinite lights were folded onto: their pdf for MIS is the folded one.
  Vec3 prev_hemisphere(0);
  // The first light sample of the first hit is still to be recorded in first->visibility.
  bool record_visibility = first != nullptr;

  for (int segments = 1;; ++segments) {
    // Find the nearest surface or analytic light along the ray.
    ++local.extension;
    auto hit = scene.Intersect(ray);
    const LightRayHit light_hit = NearestLight(scene, ray, hit ? hit->t : kFar);

    // Emitters seen by this segment, weighted against light sampling of the previous vertex.
    auto add_emission = [&](const Light& light, const Color& le, const LightHit& lh) {
      if (IsBlack(le)) return;
      float w = 1;
      if (!specular) {
        w = PowerHeuristic(prev_pdf,
                           select_pdf * light.PdfHemisphere(prev_p, prev_hemisphere, ray.d, lh));
      }
      radiance += beta * le * w;
    };
    if (light_hit.light >= 0) {
      const Light& light = *lights[light_hit.light];
      add_emission(light, light.Le(ray.d, light_hit.hit), light_hit.hit);
      break;  // a softbox is opaque
    }
    if (!hit) {
      for (const Light* light : scene.infinite_lights()) {
        add_emission(*light, light->Le(ray.d, {}), {});
      }
      break;
    }
    const Material& material = scene.material(hit->material);
    if (hit->light >= 0) {
      const LightHit lh{hit->t, hit->p, hit->ng};
      add_emission(*lights[hit->light], lights[hit->light]->Le(ray.d, lh), lh);
    }
    if (segments >= options.max_depth) break;

    // The BSDF at the hit.
    // Bump mapping tilts the shading normal (lobes, walk entry, normal AOV) of materials that
    // have one; others are left bit for bit.
    ApplyBump(scene, material, -ray.d, &*hit);
    const TextureContext ctx{hit->p, hit->uv, hit->p_rest};
    Lobe lobe = material.MakeLobe(ctx);
    Vec3 wo = -ray.d;
    if (first && segments == 1) {
      Color albedo = material.HasSubsurface() ? material.SubsurfaceAlbedo(ctx) : Bsdf::Albedo(lobe);
      if (const auto* coat = std::get_if<CoatedLobe>(&lobe)) {
        // A layered surface's albedo is the sum of its layers' (as OpenImageDenoise asks of
        // its albedo AOV): the coat's Fresnel reflectance at the view angle and the base
        // seen through it, not the base alone. The denoiser divides it out, and the black
        // keys (base 0.02) are mostly their coat's reflection: on the Für Elise crop
        // (out/denoise/hd9) the denoised 64-spp frame's corrected relMSE −7% (black keys
        // −20%). The skin's surface reflection added the same way measured +4% (skin +12%).
        const float f = FrDielectric(AbsDot(wo, hit->ns), coat->eta);
        albedo = coat->base * (1 - f) + Color(f);
      }
      *first = FirstHit{true, hit->p, hit->ns, albedo, hit->object, hit->material};
    }
    // Next-event estimation: every light (or one, chosen uniformly), MIS-weighted against
    // the BSDF. All lights share the vertex's BSDF and cost a shadow ray each, cheaper than
    // the closest hit a path segment takes.
    // `visibility_weight` is what reaching the light adds to first->visibility (0: nothing).
    // Inlined: as a call it spent ~30 instructions a light sample saving and restoring registers.
    auto sample_light = [&](const Bsdf& b, const SurfaceHit& at, const Bsdf::Outgoing& wo_at,
                            const Vec3& hemisphere, int li, float visibility_weight)
        __attribute__((always_inline)) {
      const Light& light = *lights[li];
      const auto ls = light.SampleHemisphere(at.p, hemisphere, sampler.Get2D());
      if (!ls || IsBlack(ls->L) || !(ls->pdf > 0)) return;
      float bsdf_pdf;
      const Color f = b.EvalPdf(wo_at, ls->wi, &bsdf_pdf) * AbsDot(ls->wi, at.ns);
      if (IsBlack(f)) return;
      // Stop short of area lights: mesh emitters are in the BVH themselves.
      const float tmax = ls->distance >= kFar ? kFar : ls->distance * (1 - 1e-4f);
      const Ray shadow{OffsetRayOrigin(at.p, at.ng, ls->wi), ls->wi, tmax, ray.time};
      ++local.shadow;
      if (ShadowBlocked(scene, shadow, li)) return;
      if (visibility_weight > 0) first->visibility += visibility_weight;
      const float light_pdf = select_pdf * ls->pdf;
      const float w = ls->delta ? 1 : PowerHeuristic(light_pdf, bsdf_pdf);
      radiance += beta * f * ls->L * (w / light_pdf);
    };
    auto add_direct = [&](const Bsdf& b, const SurfaceHit& at, const Bsdf::Outgoing& wo_at) {
      // The first hit's light samples feed the visibility AOV: the fraction of the lights
      // reached, the same in the mean as one uniformly chosen light reached or not.
      const bool record = std::exchange(record_visibility, false) && segments == 1;
      if (b.IsSpecular() || num_lights == 0) return;
      const Vec3 hemisphere = b.ReflectionHemisphere(wo_at);
      if (all_lights) {
        for (int li = 0; li < num_lights; ++li)
          sample_light(b, at, wo_at, hemisphere, li, record ? 1.0f / num_lights : 0.0f);
      } else {
        const int li = std::min(static_cast<int>(sampler.Get1D() * num_lights), num_lights - 1);
        sample_light(b, at, wo_at, hemisphere, li, record ? 1.0f : 0.0f);
      }
    };

    // Subsurface scattering: the surface's highlight takes its light sample every time; then
    // the path either reflects off the surface or enters the medium, which the light leaves
    // elsewhere, to go on from a Lambertian exit (albedo 1) with a light sample of its own.
    bool direct_done = false;
    if (material.HasSubsurface() && Dot(ray.d, hit->ng) < 0) {
      const Bsdf surface(lobe, Frame::FromZ(hit->ns), hit->ng);
      add_direct(surface, *hit, surface.Prepare(wo));
      const float fresnel = FrDielectric(AbsDot(wo, hit->ns), material.params().ior);
      // Any split is unbiased; the surface's share carries its indirect reflection only.
      const float p_surface = 0.1f + 0.9f * fresnel;
      if (sampler.Get1D() < p_surface) {
        beta /= p_surface;
        direct_done = true;
      } else {
        const auto exit = RandomWalk(scene, *hit, material.Medium(ctx), sampler, &local);
        if (!exit) break;
        beta *= exit->weight * ((1 - fresnel) / (1 - p_surface));
        hit = exit->hit;
        ApplyBump(scene, scene.material(hit->material), hit->ng, &*hit);
        lobe = DiffuseLobe{Color(1)};
        wo = hit->ns;
      }
    }
    const Bsdf bsdf(lobe, Frame::FromZ(hit->ns), hit->ng);
    // wo in the shading frame once for the light samples and the BSDF sample.
    const Bsdf::Outgoing out = bsdf.Prepare(wo);
    if (!direct_done) add_direct(bsdf, *hit, out);

    // Continue the path by sampling the BSDF.
    // Lobes with one way to scatter ignore uc: its dimension is skipped, not drawn (~60
    // instructions at five vertices in six on the benchmark scene), and the draws after it
    // stay the same.
    float uc = 0;
    if (bsdf.UsesLobeChoice()) {
      uc = sampler.Get1D();
    } else {
      sampler.Skip1D();
    }
    const auto bs = bsdf.Sample(out, uc, sampler.Get2D());
    if (!bs) break;
    beta *= bs->f * (AbsDot(bs->wi, hit->ns) / bs->pdf);
    specular = bs->IsSpecular();
    prev_pdf = bs->pdf;
    prev_p = hit->p;
    prev_hemisphere = bsdf.ReflectionHemisphere(out);
    if (bs->IsTransmission()) eta_scale *= bs->eta * bs->eta;
    ray = Ray{OffsetRayOrigin(hit->p, hit->ng, bs->wi), bs->wi, kFar, ray.time};

    // Russian roulette on the throughput without the radiance scaling of refraction.
    const float rr = MaxComponent(beta * eta_scale);
    if (segments >= options.rr_min_depth && rr < 1) {
      const float q = std::max(0.0f, 1 - rr);
      if (sampler.Get1D() < q) break;
      beta /= 1 - q;
    }
  }
  if (counts) {
    counts->extension += local.extension;
    counts->shadow += local.shadow;
  }
  return radiance;
}

}  // namespace ph::raytrace
