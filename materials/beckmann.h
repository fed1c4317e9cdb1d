// The anisotropic Beckmann microfacet distribution with Smith masking-shadowing, in the local
// shading frame (z = normal, x = alpha_x axis). Shared by the legacy material's brdf_type="beckmann"
// lobe (beckmann.cpp) and available to other materials. docs/math.md (11.5)-(11.7).
//
//   D(m)      = exp(−tan²θm (cos²φm/ax² + sin²φm/ay²)) / (π ax ay cos⁴θm)         (m.z > 0)
//   Λ(w)      = (erf(a) − 1)/2 + exp(−a²)/(2 a √π),   a = 1/(α(w) tan θw),
//               α(w) = √(cos²φw ax² + sin²φw ay²)        (the exact Smith Λ of Beckmann)
//   G1 = 1/(1 + Λ(w)),   G2 = 1/(1 + Λ(wo) + Λ(wi))    (height-correlated)
// Sampling of normals proportional to D(m) cos θm (Walter et al. 2007; the anisotropic φ as in
// pbrt-v3): tan²θ = −log(1 − u1) / (cos²φ/ax² + sin²φ/ay²), φ = atan(ay/ax tan(2π u2 + π/2)) (+π
// for u2 > 1/2). Reflection: pdf(wi) = D(m) cos θm / (4 |wo·m|), f cos θi = D G2 / (4 cos θo).
#pragma once
#include "hydra_core/base/math.h"

namespace hf {

class Beckmann {
 public:
  Beckmann(float alphaX, float alphaY);
  float alphaX() const { return ax_; }
  float alphaY() const { return ay_; }
  float D(const Vec3& m) const;
  float Lambda(const Vec3& w) const;
  float G1(const Vec3& w) const { return 1.0f / (1.0f + Lambda(w)); }
  float G2(const Vec3& wo, const Vec3& wi) const { return 1.0f / (1.0f + Lambda(wo) + Lambda(wi)); }
  // A normal with density D(m) cos θm (upper hemisphere).
  Vec3 sampleNormal(Vec2 u) const;
  // Cosine-weighted reflection term D G2/(4 cos θo) and its sampling pdf (0 below the horizon).
  float reflectionTerm(const Vec3& wo, const Vec3& wi) const;
  float reflectionPdf(const Vec3& wo, const Vec3& wi) const;
  // wi = reflect(wo, m) with m = sampleNormal(u); false if below the horizon.
  bool sampleReflection(const Vec3& wo, Vec2 u, Vec3& wi) const;

 private:
  float ax_, ay_;
};

}  // namespace hf
