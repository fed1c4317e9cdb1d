// brdf_type="torranse_sparrow" (sic, the HydraAPI spelling): Torrance–Sparrow microfacet reflection
// with the normalised Blinn distribution and the V-cavity masking-shadowing, as HydraCore2 uses it
// (pbrt-v2's Blinn + TorranceSparrow):
//   D(h) = (n + 2)/(2π) cos^n θh                 (∫ D cos θh dω = 1; n from the glossiness)
//   G    = min(1, 2 cos θh cos θo / (wo·h), 2 cos θh cos θi / (wo·h))
//   f cos θi = D G / (4 cos θo)
// Sampling: h with density (n + 1)/(2π) cos^n θh (cos θh = u^(1/(n+1))), wi = reflect(wo, h),
// pdf(wi) = (n + 1)/(2π) cos^n θh / (4 wo·h); reflections below the horizon are rejected.
// Reciprocal (wo·h = wi·h).
#include <cmath>

#include "materials/glossy_lobe.h"
#include "materials/legacy_glossiness.h"
#include "materials/microfacet.h"

namespace hf {

class TorranceSparrowLobe final : public GlossyLobe {
 public:
  float eval(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const override {
    if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
    const float n = legacy::cosPowerFromGlossiness(p.glossiness);
    const Vec3 h = halfVector(wo, wi);
    const float oh = dot(wo, h);
    if (!(oh > 0) || !(h.z > 0)) return 0.0f;
    const float D = (n + 2.0f) / (2.0f * kPi) * std::pow(std::min(h.z, 1.0f), n);
    const float G = std::min(1.0f, std::min(2.0f * h.z * wo.z / oh, 2.0f * h.z * wi.z / oh));
    const float v = D * G / (4.0f * wo.z);
    return std::isfinite(v) ? v : 0.0f;
  }
  float pdf(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const override {
    if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
    const float n = legacy::cosPowerFromGlossiness(p.glossiness);
    const Vec3 h = halfVector(wo, wi);
    const float oh = dot(wo, h);
    if (!(oh > 0) || !(h.z > 0)) return 0.0f;
    const float v = (n + 1.0f) / (2.0f * kPi) * std::pow(std::min(h.z, 1.0f), n) / (4.0f * oh);
    return std::isfinite(v) ? v : 0.0f;
  }
  bool sample(const GlossyParams& p, const Vec3& wo, Vec2 u, Vec3& wi) const override {
    if (!(wo.z > 0)) return false;
    const float n = legacy::cosPowerFromGlossiness(p.glossiness);
    const float lu = std::log(std::max(u.x, 1e-30f));
    const float c = std::exp(lu / (n + 1.0f));
    const float s = std::sqrt(std::min(1.0f, std::max(0.0f, -std::expm1(2.0f * lu / (n + 1.0f)))));
    const float phi = 2.0f * kPi * u.y;
    const Vec3 h(s * std::cos(phi), s * std::sin(phi), c);
    const float oh = dot(wo, h);
    if (!(oh > 0)) return false;
    wi = normalize(h * (2.0f * oh) - wo);
    return wi.z > 0;
  }
};

HF_REGISTER_GLOSSY_LOBE(TorranceSparrowLobe, "torranse_sparrow",
                        "Torrance-Sparrow: normalised Blinn distribution, V-cavity shadowing");

}  // namespace hf
