// The two GGX (Trowbridge-Reitz) lobes of the legacy material, on the shared GGX class
// (microfacet.h: anisotropic D, height-correlated Smith G2, visible-normal sampling):
//   brdf_type="ggx":   alpha = (1 − glossiness)², isotropic (HydraCore2 ignores anisotropy here);
//                      energy_fix: the multiple-scattering factor 1 + ρ (1 − E(μo, r))/E(μo, r) of
//                      HydraCore2, E the directional albedo of the single-scattering lobe
//                      (ggx_albedo.h), r = 1 − glossiness (docs/math.md (11.8)).
//   brdf_type="trggx": alpha from the Beckmann roughness mapping (pbrt-v3 RoughnessToAlpha of
//                      ((1 − g)/2)², anisotropic), as HydraCore2's TR-GGX material.
// f cos θi = D G2 / (4 cos θo); pdf = D_wo(m)/(4 wo·m); reflections below the horizon are rejected.
#include <algorithm>

#include "materials/ggx_albedo.h"
#include "materials/glossy_lobe.h"
#include "materials/legacy_glossiness.h"
#include "materials/microfacet.h"

namespace hf {

namespace {

// A GGX whose alpha stays a (very sharp) lobe: the legacy lobes are never delta here (an
// untextured mirror glossiness is a separate mirror lobe in the material).
GGX sharpGGX(float ax, float ay) { return GGX(std::max(ax, kMinAlpha), std::max(ay, kMinAlpha)); }

bool sampleGGX(const GGX& g, const Vec3& wo, Vec2 u, Vec3& wi) {
  if (!(wo.z > 0)) return false;
  const Vec3 m = g.sampleVisibleNormal(wo, u);
  const float om = dot(wo, m);
  if (!(om > 0)) return false;
  wi = normalize(m * (2.0f * om) - wo);
  return wi.z > 0;
}

// The GGX lobes' sampling: visible normals, reflections below the horizon rejected.
template <class Derived>
class GGXGlossyLobe : public MicrofacetGlossyLobe<Derived> {
 public:
  static bool sampleReflection(const GGX& g, const Vec3& wo, Vec2 u, Vec3& wi) { return sampleGGX(g, wo, u, wi); }
};

class GGXLobe final : public GGXGlossyLobe<GGXLobe> {
 public:
  float multiScatter(const GlossyParams& p, const Vec3& wo) const override {
    if (!p.energyFix) return 0.0f;
    const float E = ggxAlbedo(wo.z, 1.0f - std::clamp(p.glossiness, 0.0f, 1.0f));
    return E > 1e-6f ? (1.0f - E) / E : 0.0f;
  }
  bool hasEnergyFix() const override { return true; }
  static GGX dist(const GlossyParams& p) {
    const float a = legacy::ggxAlpha(p.glossiness);
    return sharpGGX(a, a);
  }
};

class TRGGXLobe final : public GGXGlossyLobe<TRGGXLobe> {
 public:
  bool anisotropic() const override { return true; }
  static GGX dist(const GlossyParams& p) {
    float ax, ay;
    legacy::beckmannAlphas(p.glossiness, p.anisotropy, ax, ay);
    return sharpGGX(ax, ay);
  }
};

}  // namespace

HF_REGISTER_GLOSSY_LOBE(GGXLobe, "ggx", "GGX, alpha = (1 - glossiness)^2, optional multiple-scattering energy fix");
HF_REGISTER_GLOSSY_LOBE(TRGGXLobe, "trggx", "anisotropic Trowbridge-Reitz (GGX) with the Beckmann roughness mapping");

}  // namespace hf
