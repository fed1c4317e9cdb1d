// Coefficient-space (Fourier, convention P) Fresnel tables for the Fourier integrators (docs/math.md (8.7)):
// the exact conductor Fresnel F(θ, λ) of a complex IOR η(λ) + i k(λ), optionally times a tint
// spectrum, projected per angle on 180 angles θ_j = (π/2) j/179 (cos clamped ≥ 1e-6) with the
// library's 1 nm trapezoid rule; lookups interpolate linearly in θ (lerping coefficient vectors is
// exactly the coefficients of the lerped spectrum).
// Also the table-free forms of the approximate Fresnel choices of rough_conductor
// (<fresnel type="schlick|belcour"/>, docs/materials.md), exact in coefficient space by linearity:
//   SchlickFresnelCoeffs:  coef[t·F(μ)] = (1 − w)·coef[t·F0] + w·coef[t],  w = (1 − μ)^5  (docs/math.md (8.4))
//   BelcourFresnelCoeffs:  coef[t·F(μ)] = Σ_i b_i(μ)·coef[t·c_i]        (materials/belcour.h; docs/math.md (8.9))
// (t = the optional untextured tint; without it coef[t] = e0 and Schlick is fourier::blendConstant).
#pragma once
#include <vector>

#include "hydra_core/spectra/spectral_param.h"
#include "hydra_fourier/coeffs.h"

namespace hf {

class ConductorFresnelTable {
 public:
  static constexpr int kAngles = 180;
  // eta, k (and tint, if given) are evaluated untextured (evalBase) on the 1 nm grid.
  void build(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint, int n);
  void eval(float cosTheta, fourier::Coeffs& out) const;
  int size() const { return n_; }
  size_t memoryBytes() const { return table_.size() * sizeof(float); }

 private:
  int n_ = 0;
  std::vector<float> table_;  // kAngles × n
};

// Schlick with F0(λ) = ((n−1)² + k²)/((n+1)² + k²): 2 coefficient vectors (1 without a tint).
class SchlickFresnelCoeffs {
 public:
  void build(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint, int n);
  void eval(float cosTheta, fourier::Coeffs& out) const;
  int size() const { return n_; }
  size_t memoryBytes() const { return sizeof(float) * size_t(n_) * (hasTint_ ? 2 : 1); }

 private:
  int n_ = 0;
  bool hasTint_ = false;
  fourier::Coeffs f0_, tint_;  // coef[t·F0], coef[t]
};

// Belcour–Bati–Barla 4-term decomposition: 4 coefficient vectors coef[t·c_i].
class BelcourFresnelCoeffs {
 public:
  void build(const SpectralParam& eta, const SpectralParam& k, const SpectralParam* tint, int n);
  void eval(float cosTheta, fourier::Coeffs& out) const;
  int size() const { return n_; }
  size_t memoryBytes() const { return sizeof(float) * size_t(n_) * 4; }
  const fourier::Coeffs& term(int i) const { return c_[i]; }

 private:
  int n_ = 0;
  fourier::Coeffs c_[4];
};

}  // namespace hf
