// GGX (Trowbridge-Reitz) microfacet distribution with Smith masking-shadowing, anisotropic, in the
// local shading frame (z = normal, x = alpha_u / tangent direction, y = alpha_v); docs/math.md (11.1)-(11.4).
// Shared by every microfacet material (rough conductor, hydra_material coat, later dielectric,
// plastic, gltf, thin film).
//
//   D(m)      = 1 / (pi ax ay (mx^2/ax^2 + my^2/ay^2 + mz^2)^2)                  (m in the upper hemisphere)
//   Lambda(w) = (sqrt(1 + (ax^2 wx^2 + ay^2 wy^2) / wz^2) - 1) / 2
//   G1(w)     = 1 / (1 + Lambda(w))                = 2 |wz| / (|wz| + s(w))
//   G2(o, i)  = 1 / (1 + Lambda(o) + Lambda(i))    = 2 |oz| |iz| / (s(o) |iz| + s(i) |oz|)   (height-correlated)
//   with s(w) = sqrt(wz^2 + ax^2 wx^2 + ay^2 wy^2).
// The s(w) forms never divide by wz, so grazing directions give 0, never NaN.
//
// Visible normals (Heitz 2018, "Sampling the GGX Distribution of Visible Normals"):
//   D_wo(m) = G1(wo) max(0, wo.m) D(m) / wo.z
// and for mirror reflection wi = reflect(wo, m) the solid-angle pdf of wi is
//   pdf(wi) = D_wo(m) / (4 wo.m) = G1(wo) D(m) / (4 wo.z) = D(m) / (2 (wo.z + s(wo))).
#pragma once
#include <algorithm>

#include "hydra_core/base/math.h"

namespace hf {

// Below this alpha a microfacet lobe is treated as a perfect mirror (delta lobe) by the materials.
constexpr float kDeltaAlpha = 1e-3f;
// Smallest alpha used for a non-delta lobe (keeps D within float range).
constexpr float kMinAlpha = 1e-4f;

class GGX {
 public:
  GGX() = default;
  GGX(float alphaX, float alphaY);
  float alphaX() const { return ax_; }
  float alphaY() const { return ay_; }
  // True when the lobe should be treated as a delta (max(alpha) < kDeltaAlpha).
  bool effectivelySmooth() const { return std::max(ax_, ay_) < kDeltaAlpha; }

  // Normal distribution D(m), per unit solid angle of m, normalised so that ∫ D(m) m.z dm = 1.
  float D(const Vec3& m) const;
  // s(w) = sqrt(wz^2 + ax^2 wx^2 + ay^2 wy^2).
  float s(const Vec3& w) const;
  float Lambda(const Vec3& w) const;
  float G1(const Vec3& w) const;
  float G2(const Vec3& wo, const Vec3& wi) const;

  // Samples a visible normal for wo (wo.z > 0). u in [0,1)^2.
  Vec3 sampleVisibleNormal(const Vec3& wo, Vec2 u) const;
  // Density of the visible normal m for wo.
  float visibleNormalPdf(const Vec3& wo, const Vec3& m) const;
  // Solid-angle pdf of wi = reflect(wo, m) when m is sampled with sampleVisibleNormal; 0 when
  // either direction is below the surface.
  float reflectionPdf(const Vec3& wo, const Vec3& wi) const;
  // D G2 / (4 wo.z wi.z) * wi.z = D G2 / (4 wo.z), the cosine-weighted microfacet reflection term
  // without Fresnel, in a form stable at grazing angles. 0 when either direction is below.
  float reflectionTerm(const Vec3& wo, const Vec3& wi) const;

 private:
  float ax_ = 0.5f, ay_ = 0.5f;
};

// Half vector of two local directions in the upper hemisphere; (0,0,1) for the degenerate case.
Vec3 halfVector(const Vec3& wo, const Vec3& wi);

}  // namespace hf
