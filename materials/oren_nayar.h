// The Oren–Nayar rough diffuse lobe (the "qualitative" model of Oren & Nayar 1994 as in pbrt),
// spectrally flat (the caller multiplies by the reflectance), in the local frame (z = normal):
//   f cos θi = (1/π) (A + B max(0, cos(φi − φo)) sin α tan β) cos θi,
//   α = max(θi, θo), β = min(θi, θo), A = 1 − σ²/(2(σ² + 0.33)), B = 0.45 σ²/(σ² + 0.09).
// σ = 0 is exactly Lambert (A = 1, B = 0). Reciprocal. Sampled like Lambert (cosine-weighted);
// the legacy material's roughness in [0, 1] maps to σ = roughness · π/2 (legacy_glossiness.h).
#pragma once
#include <algorithm>
#include <cmath>

#include "hydra_core/base/math.h"

namespace hf {

struct OrenNayar {
  float A = 1.0f, B = 0.0f;

  static OrenNayar fromSigma(float sigma) {
    const float s2 = sigma * sigma;
    return {1.0f - s2 / (2.0f * (s2 + 0.33f)), 0.45f * s2 / (s2 + 0.09f)};
  }
  // The factor (A + B max(0, cos Δφ) sin α tan β) (1 for Lambert).
  float factor(const Vec3& wo, const Vec3& wi) const {
    if (B == 0.0f) return A;
    const float so = safeSqrt(1.0f - wo.z * wo.z), si = safeSqrt(1.0f - wi.z * wi.z);
    float cdphi = 0.0f;
    if (so > 1e-4f && si > 1e-4f) cdphi = std::max(0.0f, (wo.x * wi.x + wo.y * wi.y) / (so * si));
    // sin α tan β with α the larger angle (smaller cosine)
    float sinAlpha, tanBeta;
    if (std::abs(wi.z) > std::abs(wo.z)) {
      sinAlpha = so;
      tanBeta = si / std::max(std::abs(wi.z), 1e-6f);
    } else {
      sinAlpha = si;
      tanBeta = so / std::max(std::abs(wo.z), 1e-6f);
    }
    return A + B * std::min(cdphi, 1.0f) * sinAlpha * tanBeta;
  }
  // f cos θi / ρ (0 below the horizon).
  float eval(const Vec3& wo, const Vec3& wi) const {
    if (!(wo.z > 0) || !(wi.z > 0)) return 0.0f;
    return factor(wo, wi) * wi.z * kInvPi;
  }
};

}  // namespace hf
