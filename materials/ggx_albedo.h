// Directional albedo E(μ, r) = ∫ D G2 / (4 μ) dωi of the isotropic GGX lobe with alpha = r²
// (single scattering, white, Fresnel 1), tabulated once on first use (32 × 32 nodes in μ = cos θo
// and r in [0, 1], each a 64 × 64 stratified visible-normal estimate of E[G2/G1]; deterministic),
// bilinear in between. Used by the legacy GGX energy_fix (ggx_lobes.cpp). docs/math.md (11.8).
#pragma once

namespace hf {

float ggxAlbedo(float cosTheta, float roughness);

}  // namespace hf
