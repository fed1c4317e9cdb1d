// Fresnel reflectance formulas shared by the material plugins (docs/math.md §8).
// All functions are numerically safe: cosines are clamped to [0, 1] (or [-1, 1] where the sign
// selects the side), degenerate indices return 1 (total reflection) instead of NaN.
#pragma once

namespace hf {

// Unpolarised Fresnel reflectance of a dielectric interface. cosThetaI is measured against the
// normal on the incident side's convention: cosThetaI > 0 means the light arrives from the outside
// (medium with index 1) and eta = n_inside / n_outside; cosThetaI < 0 means it arrives from the
// inside, and the relative index is inverted. Total internal reflection returns 1. docs/math.md (8.1).
float fresnelDielectric(float cosThetaI, float eta);

// Exact unpolarised Fresnel reflectance of a conductor with complex relative IOR eta = n + i k
// (outside medium index 1): complex form (pbrt-v4 FrComplex, docs/math.md (8.5)), computed in double.
// cosThetaI is clamped to [0, 1].
float fresnelConductor(float cosThetaI, float n, float k);
// The same quantity in the real-arithmetic form (pbrt-v3 FrConductor, docs/math.md (8.6)); kept as an
// independent cross-check for the tests.
float fresnelConductorReal(float cosThetaI, float n, float k);
// Normal-incidence reflectance ((n-1)^2 + k^2) / ((n+1)^2 + k^2).
float fresnelConductorNormal(float n, float k);

// Schlick's approximation F0 + (1 - F0)(1 - cos)^5, cos clamped to [0, 1] (docs/math.md (8.3)).
float fresnelSchlick(float f0, float cosTheta);
// Normal-incidence reflectance of a dielectric: ((eta - 1) / (eta + 1))^2.
float dielectricF0(float eta);

}  // namespace hf
