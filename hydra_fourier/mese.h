// Maximum-entropy spectral estimates (Peters et al. 2019; MATH §5) from convention-P moments.
//
//  * Mese        : unbounded, positive (emission). g(φ) = q₀ / |Σ_j q_j e^{ijφ}|², q = T(c)⁻¹ e₀,
//                  evaluated as q₀ / (r₀ + 2 Σ r_k cos kφ) with the autocorrelation r of q
//                  (one Clenshaw loop per wavelength).
//  * BoundedMese : values in [0, 1] (reflectance), Lagrange form ½ + atan(λ₀ + 2Σ λ_l cos lφ)/π.
//
// prepare() is O(m²), eval() O(m). Both are robust to INVALID moment vectors (what truncated
// products produce): never NaN, Inf or negative. Guards (documented, MATH §5.2 / pitfall 7):
//  * non-finite input -> the zero spectrum;
//  * Mese: c₀ ≤ 0 -> the zero spectrum; the moments are normalised by c₀ (scale invariance, so
//    1e-30 and 1e30 behave like 1); Levinson with biasing: when a reflection coefficient has
//    |d| > 1 − 1e-6 it is clamped to ±(1 − 1e-6) and the moment t_j adjusted to match, so the
//    recursion continues on a nearby valid (Toeplitz positive-definite) moment sequence;
//  * BoundedMese: c₀ ≤ 0 -> exactly 0, c₀ ≥ 1 -> exactly 1 (the only reflectances with such a
//    mean); otherwise c₀ is clamped to [1e-4, 1 − 1e-4] (Peters) and the same biased Levinson
//    runs on the exponential moments.
// For valid moments nothing is biased and the estimate reproduces all m+1 moments.
#pragma once
#include <complex>

#include "coeffs.h"

namespace hf::fourier {

class Mese {
 public:
  Mese() = default;
  explicit Mese(const CoeffsD& c) { prepare(c); }
  void prepare(const CoeffsD& c);
  double eval(double lambda) const { return evalAtCos(cosPhase(lambda)); }
  double evalAtCos(double x) const;
  bool biased() const { return biased_; }  // true if the Levinson guard changed the moments
  int size() const { return r_.n; }

 private:
  CoeffsD r_;        // autocorrelation of q (q normalised to c₀ = 1)
  double num_ = 0;   // q₀ · c₀
  bool zero_ = true;
  bool biased_ = false;
};

class BoundedMese {
 public:
  BoundedMese() = default;
  explicit BoundedMese(const CoeffsD& c) { prepare(c); }
  void prepare(const CoeffsD& c);
  double eval(double lambda) const { return evalAtCos(cosPhase(lambda)); }
  double evalAtCos(double x) const;
  bool biased() const { return biased_; }
  // The real Lagrange multipliers λ₀..λ_m (the series inside the atan).
  const CoeffsD& lagrange() const { return lambda_; }

 private:
  CoeffsD lambda_;
  int constant_ = -1;  // -1: use λ; 0 or 1: the constant spectrum
  bool biased_ = false;
};

// Levinson–Durbin for the Hermitian Toeplitz system T q = e₀, T_{jk} = t_{j−k} (t_{−k} = conj t_k),
// with biasing: returns true if any t_j had to be modified (t is updated in place).
// n = m+1 entries; t[0] must be real > 0.
bool levinsonBiased(std::complex<double>* t, std::complex<double>* q, int n,
                    double maxReflection = 1.0 - 1e-6);
bool levinsonBiased(double* t, double* q, int n, double maxReflection = 1.0 - 1e-6);

}  // namespace hf::fourier
