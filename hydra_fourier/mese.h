// Maximum-entropy spectral estimates (Peters et al. 2019; docs/math.md §5) from convention-P moments.
//
//  * Mese        : unbounded, positive (emission). g(φ) = c₀ E / |A(e^{iφ})|², where A(z) = Σ a_j z^j
//                  is the prediction-error filter of the normalised moments t = c/c₀ (Levinson–Durbin,
//                  a₀ = 1) and E its final prediction error (E = geometric mean / arithmetic mean of g).
//                  Evaluated as c₀E / (r₀ + 2 Σ r_k cos kφ) with the autocorrelation r of a
//                  (docs/math.md (5.1)-(5.4)).
//  * BoundedMese : values in [0, 1] (reflectance), Lagrange form ½ + atan(λ₀ + 2Σ λ_l cos lφ)/π
//                  (docs/math.md (5.7)-(5.11)).
//
// prepare() is O(m²) per attempt, eval() O(m). Degrading gracefully (documented in
// docs/fourier.md, "MESE and bounded MESE"):
//  * A moment vector is ACCEPTED when its Toeplitz matrix is positive definite with a normalised
//    final prediction error E ≥ kMinPredictionError (1e-10; every reflection coefficient |d| < 1).
//    Sums of narrow lines with many coefficients give near-singular matrices (E → 0) and noisy
//    Monte Carlo averages of truncated products give indefinite ones.
//  * Otherwise the moments are SHRUNK toward the uniform signal of the same mean (Peters et al.
//    2019 bias toward a valid interior point): c_k ← (1 − β) c_k for k ≥ 1, c₀ kept, i.e. a lerp
//    toward the constant spectrum of the same mean (Peters lerps bounded moments toward the constant
//    ½; keeping c₀ keeps the energy, and for 0 < c₀ < 1 the constant c₀ is interior too), with β the
//    first of 1e-9·10^{i/2}, i = 0..17 (1e-9 … 0.32) that is accepted (bisection on this ladder:
//    acceptance grows with β; docs/math.md (5.5)). outcome() = Shrunk, shrink() = β.
//    ColorMatcher::xyzMese keeps the measured moments and only extrapolates from the shrunk model,
//    so its colour moves continuously toward the zeroth colour as β grows.
//  * If nothing below β = 1 (the constant itself) is accepted, or c₀ ≤ 0, or the input is not
//    finite: FALLBACK to the linear reconstruction (outcome() = Fallback, shrink() = 1 in the first
//    case): eval() returns max(0, f_M(λ)) (bounded: clamped to [0, 1]); the colour
//    (ColorMatcher::xyzMese) is the zeroth-coefficient colour W·c.
//  * BoundedMese: c₀ ≤ 0 gives exactly 0 and c₀ ≥ 1 exactly 1 (outcome Exact); otherwise c₀ is
//    clamped to [1e-4, 1 − 1e-4] as in Peters' code.
// Valid moments are reproduced to < 1e-10 (outcome Exact, nothing shrunk).
#pragma once
#include <complex>

#include "coeffs.h"

namespace hf::fourier {

enum class MeseOutcome { Exact, Shrunk, Fallback };
const char* meseOutcomeName(MeseOutcome o);

constexpr double kMinPredictionError = 1e-10;  // acceptance threshold on the normalised E
constexpr double kMaxMeseShrink = 1.0;         // β = 1 (the constant) means the linear fallback

class Mese {
 public:
  Mese() = default;
  explicit Mese(const CoeffsD& c) { prepare(c); }
  void prepare(const CoeffsD& c);
  double eval(double lambda) const { return evalAtCos(cosPhase(lambda)); }
  double evalAtCos(double x) const;
  MeseOutcome outcome() const { return outcome_; }
  double shrink() const { return beta_; }
  bool biased() const { return outcome_ != MeseOutcome::Exact; }  // shrunk or fallback
  int size() const { return n_; }
  // The moments ĉ_0 .. ĉ_{K−1} of the MESE density (K may exceed 64): ĉ_k for k < size() are the
  // (shrunk) input moments, beyond that the maximum-entropy (autoregressive) extension
  // ĉ_k = −Σ_{j=1}^{M} a_j ĉ_{k−j}. Not defined for outcome() == Fallback (writes zeros).
  void extendMoments(double* out, int K) const;

 private:
  CoeffsD lin_;       // the input (fallback reconstruction)
  double a_[kMaxCoeffs] = {};  // prediction-error filter, a₀ = 1
  double t_[kMaxCoeffs] = {};  // accepted (shrunk) normalised moments, t₀ = 1
  CoeffsD r_;         // autocorrelation of a
  double c0_ = 0, e_ = 1;
  double beta_ = 0;
  int n_ = 0;
  MeseOutcome outcome_ = MeseOutcome::Fallback;
};

class BoundedMese {
 public:
  BoundedMese() = default;
  explicit BoundedMese(const CoeffsD& c) { prepare(c); }
  void prepare(const CoeffsD& c);
  double eval(double lambda) const { return evalAtCos(cosPhase(lambda)); }
  double evalAtCos(double x) const;
  MeseOutcome outcome() const { return outcome_; }
  double shrink() const { return beta_; }
  bool biased() const { return outcome_ != MeseOutcome::Exact; }
  // The real Lagrange multipliers λ₀..λ_m (the series inside the atan).
  const CoeffsD& lagrange() const { return lambda_; }

 private:
  bool tryPrepare(const CoeffsD& c);  // false if the exponential moments are not accepted
  CoeffsD lambda_;
  CoeffsD lin_;
  int constant_ = -1;  // -1: use λ; 0 or 1: the constant spectrum
  double beta_ = 0;
  MeseOutcome outcome_ = MeseOutcome::Exact;
};

// Levinson–Durbin for the Hermitian Toeplitz system T q = e₀, T_{jk} = t_{j−k} (t_{−k} = conj t_k),
// with biasing: a reflection coefficient with |d| > maxReflection is clamped and t_j adjusted to
// match; returns true if any t_j had to be modified (t is updated in place). n = m+1 entries; t[0]
// must be real > 0. (Kept for callers that want this guard; Mese and BoundedMese shrink instead.)
bool levinsonBiased(std::complex<double>* t, std::complex<double>* q, int n,
                    double maxReflection = 1.0 - 1e-6);
bool levinsonBiased(double* t, double* q, int n, double maxReflection = 1.0 - 1e-6);

}  // namespace hf::fourier
