// A glossy reflection lobe of the legacy Hydra material, one per `reflectivity brdf_type`
// (phong, torranse_sparrow, beckmann, ggx, trggx), each in its own file and registered by name:
//
//   HF_REGISTER_GLOSSY_LOBE(PhongLobe, "phong", "modified Phong (Lafortune) lobe around the mirror direction");
//
// The lobes are spectrally flat: they return scalars, and the material multiplies them by its
// reflectivity colour in whatever spectral domain it evaluates (wavelengths or coefficients), so
// one lobe serves both. All directions are in the local shading frame (z = normal, x = the
// anisotropy axis), pointing away from the surface; below-horizon directions give 0.
//
//   eval(p, wo, wi)  = f(wo, wi) · cos θi          (single scattering)
//   pdf(p, wo, wi)   = solid-angle density of sample() (directions sample() rejects are not in it:
//                      ∫pdf may be < 1)
//   sample(p, wo, u) -> wi, false if the sampled direction is below the horizon
//   multiScatter(p, wo) = k with (1 + ρ k) the energy_fix factor of lobes that have one (GGX:
//                      k = (1 − E(wo))/E(wo), E the directional albedo), 0 otherwise
// The per-point parameters (glossiness after its texture, anisotropy, energy_fix) come in p.
#pragma once
#include <memory>
#include <string>

#include "hydra_core/base/math.h"
#include "hydra_core/base/registry.h"

namespace hf {

struct GlossyParams {
  float glossiness = 0.5f;  // [0, 1] at the shading point (texture applied)
  float anisotropy = 0.0f;  // [0, 1]
  bool energyFix = false;   // <energy_fix val="1"/>
};

class GlossyLobe {
 public:
  virtual ~GlossyLobe() = default;
  virtual float eval(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const = 0;
  virtual float pdf(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const = 0;
  virtual bool sample(const GlossyParams& p, const Vec3& wo, Vec2 u, Vec3& wi) const = 0;
  virtual float multiScatter(const GlossyParams&, const Vec3&) const { return 0.0f; }
  // Whether the lobe reads GlossyParams::anisotropy (HydraCore2: beckmann and trggx only).
  virtual bool anisotropic() const { return false; }
  // Whether energy_fix changes this lobe (HydraCore2: phong and ggx).
  virtual bool hasEnergyFix() const { return false; }
};

// A lobe that is one microfacet distribution (microfacet.h's GGX, beckmann.h's Beckmann), whose
// reflectionTerm and reflectionPdf are eval and pdf. Derived gives `static Dist dist(const
// GlossyParams&)`, and may replace sampleReflection (by default Dist::sampleReflection).
template <class Derived>
class MicrofacetGlossyLobe : public GlossyLobe {
 public:
  float eval(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const override {
    return Derived::dist(p).reflectionTerm(wo, wi);
  }
  float pdf(const GlossyParams& p, const Vec3& wo, const Vec3& wi) const override {
    return Derived::dist(p).reflectionPdf(wo, wi);
  }
  bool sample(const GlossyParams& p, const Vec3& wo, Vec2 u, Vec3& wi) const override {
    return Derived::sampleReflection(Derived::dist(p), wo, u, wi);
  }
  template <class Dist>
  static bool sampleReflection(const Dist& d, const Vec3& wo, Vec2 u, Vec3& wi) {
    return d.sampleReflection(wo, u, wi);
  }
};

using GlossyLobeRegistry = Registry<GlossyLobe>;
#define HF_REGISTER_GLOSSY_LOBE(CLASS, NAME, DESC) HF_REGISTER(::hf::GlossyLobeRegistry, CLASS, NAME, DESC)

}  // namespace hf
