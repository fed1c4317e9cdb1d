// Coefficient-space (Fourier, convention P) Fresnel tables for the Fourier integrators (MATH §8.3):
// the exact conductor Fresnel F(θ, λ) of a complex IOR η(λ) + i k(λ), optionally times a tint
// spectrum, projected per angle on 180 angles θ_j = (π/2) j/179 (cos clamped ≥ 1e-6) with the
// library's 1 nm trapezoid rule; lookups interpolate linearly in θ (lerping coefficient vectors is
// exactly the coefficients of the lerped spectrum).
#pragma once
#include <vector>

#include "hydra_core/spectral_param.h"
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

}  // namespace hf
