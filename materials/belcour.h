// Belcour, Bati, Barla 2020 preintegrable Fresnel decomposition (docs/math.md (8.8)-(8.10), docs/materials.md):
//
//   F(θ; λ) ≈ Σ_{i=0}^{3} c_i(λ) b_i(μ),   μ = cos θ,   b_0 = 1,
//   c_0 = F0,  c_1 = 1 − F0,  (c_2, c_3): the 2×2 system that makes the model exact at the nodes
//   where b_2 and b_3 peak.
//
// The angular basis b_1..b_3 is this project's own fit (scripts/fit_belcour.py, an SVD over 1000
// analytic Fresnel curves); its table, kNodes points uniform in μ, is the generated
// materials/belcour_table.cpp. Between nodes the basis is interpolated linearly, in both domains.
// Because the model is linear in c_i, its coefficient (Fourier) form is Σ_i b_i(μ) · coef[c_i]
// exactly: 4 coefficient vectors per material, no angular table per material.
#pragma once

namespace hf::belcour {

constexpr int kNodes = 256;                 // μ_j = j / (kNodes − 1)
extern const float kBasis[kNodes][3];       // b_1, b_2, b_3 at μ_j (generated)
extern const int kPeakNode[2];              // nodes of max |b_2| and max |b_3| (generated)

// b_0..b_3 at μ (clamped to [0, 1]), linear interpolation between nodes.
void basis(float mu, float b[4]);
// μ of the two fitting nodes (peaks of b_2, b_3).
float peakMu(int i);
// c_0..c_3 of a conductor with complex IOR n + i k (k = 0: a dielectric seen from outside),
// computed in double from the exact Fresnel at the two peak nodes.
void conductorCoeffs(float n, float k, double c[4]);
// Σ c_i b_i(μ).
float evalModel(float mu, const double c[4]);
// Size of the shared basis table (bytes), for the memory report.
constexpr unsigned long kTableBytes = sizeof(float) * kNodes * 3;

}  // namespace hf::belcour
