// brdf_type="phong": the modified (energy-normalised) Phong lobe of Lafortune & Willems 1994 around
// the mirror direction r = (−wo.x, −wo.y, wo.z), as HydraCore2 uses it:
//   f(wo, wi) cos θi = (n + 2)/(2π) · cos^n α · cos θi       α = angle(wi, r), n from the glossiness
//   energy_fix:        (n + 2)/(2π) · cos^n α · cos α        (the cosine moved into the lobe: a white
//                      lobe then reflects exactly what of it lies above the horizon)
// Sampling: the normalised density (n + 1)/(2π) cos^n α around r; directions below the horizon are
// rejected (that part of the lobe is lost, as in HydraCore2), so ∫pdf < 1 at grazing wo.
// Reciprocal without energy_fix (cos α is symmetric in wo and wi).
#include <cmath>

#include "materials/glossy_lobe.h"
#include "materials/legacy_glossiness.h"
#include "materials/power_cosine.h"

namespace hf {

class PhongLobe final : public GlossyLobe {
 public:
  float eval(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const override {
    if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
    const float n = legacy::cosPowerFromGlossiness(p.glossiness);
    const float ca = dot(wi, Vec3(-wo.x, -wo.y, wo.z));
    if (!(ca > 0)) return 0.0f;
    const float v = (n + 2.0f) / (2.0f * kPi) * std::pow(std::min(ca, 1.0f), n) * (p.energyFix ? ca : wi.z);
    return std::isfinite(v) ? v : 0.0f;
  }
  float pdf(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const override {
    if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
    const float n = legacy::cosPowerFromGlossiness(p.glossiness);
    return powerCosinePdf(dot(wi, Vec3(-wo.x, -wo.y, wo.z)), n);
  }
  bool sample(const GlossyParams& p, const Vec3& wo, Vec2 u, Vec3& wi) const override {
    if (!(wo.z > 0)) return false;
    const float n = legacy::cosPowerFromGlossiness(p.glossiness);
    wi = samplePowerCosine(Vec3(-wo.x, -wo.y, wo.z), n, u);
    return wi.z > 0 && dot(wi, Vec3(-wo.x, -wo.y, wo.z)) > 0;
  }
  bool hasEnergyFix() const override { return true; }
};

HF_REGISTER_GLOSSY_LOBE(PhongLobe, "phong", "modified Phong lobe around the mirror direction (HydraCore2 exponent table)");

}  // namespace hf
