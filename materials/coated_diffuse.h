// Directional sampling shared by the "GGX dielectric coat over a Lambertian base" materials
// (hydra_material with a reflectivity coat, plastic): the coat lobe is chosen with probability pc
// (a function of wo only, so that sample() and pdf() agree), a smooth coat is a mirror (delta).
// The spectral weights stay in each material (their Fresnel models differ).
#pragma once
#include "hydra_core/shading/material.h"
#include "materials/microfacet.h"
#include "materials/sampling_util.h"

namespace hf::coated {

// Solid-angle pdf (local frame) of the mixture; hasCoat = false is the plain Lambertian.
inline float pdfLocal(const GGX& ggx, bool hasCoat, const Vec3& lo, const Vec3& li, float pc) {
  if (!(lo.z > 0) || !(li.z > 0)) return 0.0f;
  float p = (1.0f - pc) * li.z * kInvPi;
  if (hasCoat && !ggx.effectivelySmooth()) p += pc * ggx.reflectionPdf(lo, li);
  return p;
}

// Samples the mixture; lo = wo in the local frame f (lo.z > 0). Returns false if no direction.
inline bool sample(const GGX& ggx, bool hasCoat, const Frame& f, const Vec3& lo, float uc, Vec2 u, float pc,
                   int coatLobe, int baseLobe, BSDFSample& s) {
  s.eta = 1;
  s.wavelengthDependentDirection = false;
  if (uc < pc) {
    s.lobe = coatLobe;
    if (ggx.effectivelySmooth()) {
      s.wi = normalize(f.toWorld(Vec3(-lo.x, -lo.y, lo.z)));
      s.pdf = pc;
      s.flags = kReflection | kSpecular;
      return true;
    }
    Vec3 m = ggx.sampleVisibleNormal(lo, u);
    if (!(dot(lo, m) > 0)) return false;
    Vec3 li = reflectAbout(lo, m);
    if (!(li.z > 0)) return false;
    s.wi = normalize(f.toWorld(li));
    s.flags = kReflection | kGlossy;
  } else {
    Vec3 li = sampleCosineHemisphere(u);
    if (!(li.z > 0)) return false;
    s.lobe = baseLobe;
    s.wi = normalize(f.toWorld(li));
    s.flags = kReflection | kDiffuse;
  }
  s.pdf = pdfLocal(ggx, hasCoat, lo, f.toLocal(s.wi), pc);
  return s.pdf > 0 && std::isfinite(s.pdf);
}

}  // namespace hf::coated
