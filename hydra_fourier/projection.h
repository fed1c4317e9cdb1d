// Spectrum -> coefficients (convention P, see coeffs.h), loader-independent.
//
// Two rules, both documented and used consistently:
//  * projectTabulated: EXACT moments of the piecewise-linear interpolant of (λ_i, v_i) (docs/math.md (1.6),
//    closed form per segment). Outside [λ_0, λ_{n−1}] the outermost value is held (not 0); data
//    outside 360..830 nm only shapes the function through interpolation at the range ends.
//  * projectGrid / projectFunction: the 1 nm trapezoid rule on λ = 360, 361, ..., 830
//    (c_k = 1/470 Σ w_i f_i cos kφ_i, w = ½ at both ends, 1 elsewhere). This is THE quadrature of
//    the library (CMF coefficients, LUT reconstruction, normalisation use it: docs/math.md (1.7)).
#pragma once
#include <stdexcept>
#include <string>

#include "coeffs.h"

namespace hf::fourier {

// Invalid input. index() is the offending sample (0-based position in the arrays the caller passed,
// −1 if none), so a loader can turn it into "file:line: message".
class FourierError : public std::runtime_error {
 public:
  FourierError(const std::string& msg, int index = -1) : std::runtime_error(msg), index_(index) {}
  int index() const { return index_; }

 private:
  int index_;
};

// Exact projection of piecewise-linear data. λ strictly ascending (nm, any range), values finite,
// count ≥ 1 (a single sample is a constant). Throws FourierError otherwise. n = M+1 in 1..64.
CoeffsD projectTabulated(const double* lambda, const double* value, int count, int n);
CoeffsD projectTabulated(const float* lambda, const float* value, int count, int n);
// Validation only (the same checks; throws FourierError).
void validateTabulated(const double* lambda, const double* value, int count);

// The piecewise-linear function projectTabulated projects (for reference computations).
double evalTabulated(const double* lambda, const double* value, int count, double at);

// Trapezoid projection of values sampled on the 1 nm grid (kGridCount = 471 values, 360..830).
// Non-finite values throw FourierError(index).
CoeffsD projectGrid(const double* values471, int n);
CoeffsD projectGrid(const float* values471, int n);

// Trapezoid projection of an arbitrary callable f(λ [nm]) -> number, sampled at 360..830 step 1.
template <class F>
CoeffsD projectFunction(const F& f, int n) {
  double v[kGridCount];
  for (int i = 0; i < kGridCount; ++i) v[i] = double(f(kLambdaMin + i));
  return projectGrid(v, n);
}

// cos(k φ(360 + i)), i = 0..470, k = 0..63: a shared, lazily built, immutable table
// (row-major, row i has kMaxCoeffs entries). Thread-safe initialisation.
const double* gridCosTable();
// Trapezoid weights of the 1 nm grid (½, 1, ..., 1, ½).
inline double gridWeight(int i) { return (i == 0 || i == kGridCount - 1) ? 0.5 : 1.0; }

}  // namespace hf::fourier
