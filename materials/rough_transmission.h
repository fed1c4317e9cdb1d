// Rough dielectric transmission through a GGX microsurface (Walter et al. 2007), spectrally flat and
// without the Fresnel factor: the legacy Hydra material weights its reflection and transmission
// lobes by a Fresnel blend of their own (hydra_material.cpp), as HydraCore2 does. Where refraction
// through a microfacet is impossible (total internal reflection) the lobe reflects about it.
//
// Local frame with z = the surface's outward normal (not flipped): wo.z < 0 means the path is
// inside. eta = η_inside/η_outside; etap = η(wi's side)/η(wo's side) for a refracted wi.
//   refraction  (wi on the other side), m = normalize(wo + etap wi) turned to wo's side:
//     f |cos θi| = D(m) G2 |wi·m| |wo·m| / (|cos θo| (wi·m + wo·m/etap)²) / etap²
//     (the 1/etap² is the radiance scaling of camera paths, as in the `dielectric` material)
//   TIR reflection (wi on wo's side, only for half vectors m where sin²θt(m) > 1):
//     f |cos θi| = D(m) G2 / (4 |cos θo|)
// Sampling: m from the visible normals of wo (microfacet.h), then refraction or, at TIR,
// reflection; pdf = D_wo(m) |wi·m| / (wi·m + wo·m/etap)² resp. D_wo(m)/(4 wo·m), and value/pdf is
// G2/G1 (/etap² when refracted). A white lobe therefore passes E[G2/G1] ≤ 1 of the importance.
// Smooth (alpha < kDeltaAlpha or smoothSample): Snell refraction through the normal, mirror
// reflection at TIR, weights 1/etap² and 1.
#pragma once
#include "materials/microfacet.h"

namespace hf {

class RoughTransmission {
 public:
  RoughTransmission(float eta, float alpha);
  struct Sample {
    Vec3 wi;
    float weight = 0;   // value / pdf (uncoloured)
    float pdf = 0;      // solid angle (1 for smooth)
    bool refracted = false;
    float etap = 1;     // η(wi side)/η(wo side) when refracted, else 1
  };
  bool smooth() const { return ggx_.effectivelySmooth(); }
  bool sample(const Vec3& wo, Vec2 u, Sample& s) const;
  // f |cos θi| (uncoloured); *refracted says which part it was.
  float eval(const Vec3& wo, const Vec3& wi, bool* refracted = nullptr) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  // The smooth lobe: Snell refraction through z, or mirror reflection under TIR.
  static bool smoothSample(const Vec3& wo, float eta, Sample& s);

 private:
  float eta_;
  GGX ggx_;
};

}  // namespace hf
