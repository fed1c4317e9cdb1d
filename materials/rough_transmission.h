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
//
// Energy: a single-scattering microsurface passes only E(μo) = E[G2/G1] (refracted and TIR parts,
// the 1/etap² taken out) of what arrives; the rest is the light that scatters more than once
// between microfacets, which this model drops (at alpha = 1 a third of it at normal incidence, more
// at grazing angles). Since the lobe has no Fresnel factor, all of that light leaves through the
// interface (refracted or reflected) in a real non-absorbing microsurface. The albedo
// compensation below restores it: the lobe times 1/E(μo) passes exactly 1 (a white furnace, with
// the η² radiance scaling, sees a lossless glass object disappear at every roughness). E is
// tabulated per eta (both sides of the interface) from the sampling estimator; the factor depends
// on wo only (like the legacy material's blend weights), so the compensated lobe keeps the shape
// and the sampling pdf of the single-scattering one.
#pragma once
#include <array>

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

// E(μo, r) of RoughTransmission(eta, alpha = r²) for wo outside (μo > 0) and inside (μo < 0):
// 32 × 32 nodes in |μo| ∈ [0, 1] and r ∈ [0, 1] per side, each a 24 × 24 stratified estimate of
// E[weight · etap²] over visible normals (deterministic), bilinear in between. One table per eta,
// built on first use and shared (thread-safe).
class RoughTransmissionAlbedo {
 public:
  static constexpr int kN = 32;
  static const RoughTransmissionAlbedo& forEta(float eta);
  explicit RoughTransmissionAlbedo(float eta);
  // cosO: the signed cosine of wo (z = the outward normal); r = sqrt(alpha).
  float albedo(float cosO, float r) const;
  // 1 / albedo, bounded (a factor of at most 8: E never gets that small for alpha <= 1).
  float compensation(float cosO, float r) const;
  float eta() const { return eta_; }

 private:
  float eta_;
  std::array<float, kN * kN> out_{}, in_{};
};

// Thin-walled glossy glass (hydra_material thin_walled = 1): a power-cosine lobe around −wo
// (power_cosine.h, exponent cosPowerFromGlossiness(g)) of which the part that points back to wo's
// side is lost. thinTransmissionPass(|μo|, g) is the part that passes (32 × 32 nodes in |μo| and
// g ∈ [0, 1], 48 × 48 stratified samples each, bilinear; 1 at g >= 0.99, the straight-through
// delta); the material divides the lobe by it so that the thin glass passes everything.
float thinTransmissionPass(float cosO, float glossiness);

}  // namespace hf
