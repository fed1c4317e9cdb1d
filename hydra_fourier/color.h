// Coefficients -> CIE XYZ, three consistent ways (docs/math.md §4), plus CIELAB / ΔE76 (docs/math.md §10).
//
// The library embeds no data: the caller passes the CIE 1931 2° CMFs sampled at 1 nm on
// 360..830 (471 values each). All three methods use the same 1 nm trapezoid rule, so they agree
// to rounding:
//   (a) Series : reconstruct f_M(λ_i) by Clenshaw at λ_i = 360..830, Σ w_i f_M(λ_i) cmf_i · 1 nm
//   (b) Lut    : the same with a precomputed cosine table (CosineLut, 471 × n)
//   (c) Zeroth : Δλ · p₀[f·cmf] = W · c, W_{c,k} = Δλ ω_k X_k^{(c)} (ω₀ = 1, ω_k = 2),
//                X^{(c)} = trapezoid projection of the CMF (3(M+1) multiply-adds)
//   ((a) and (b): docs/math.md (4.4); (c): (4.1)-(4.2); Y_n: (4.3))
// Results are divided by Y_n (default ∫ȳ dλ with the same trapezoid rule = 106.8568...), so a white
// reflector under an equal-energy illuminant of radiance 1 (c = (1,0,...)) gives Y = 1.
#pragma once
#include <array>
#include <vector>

#include "coeffs.h"
#include "mese.h"
#include "projection.h"

namespace hf::fourier {

struct XYZ {
  double x = 0, y = 0, z = 0;
};
struct XYZf {
  float x = 0, y = 0, z = 0;
};

enum class ColorMethod { Series, Lut, Zeroth, Mese };
const char* methodName(ColorMethod m);

class ColorMatcher {
 public:
  // xbar/ybar/zbar: kGridCount values at 360, 361, ..., 830 nm. yNormalisation <= 0 means
  // "∫ȳ dλ by the library's trapezoid rule". Non-finite values throw FourierError.
  ColorMatcher(const double* xbar, const double* ybar, const double* zbar, double yNormalisation = 0);
  ColorMatcher(const float* xbar, const float* ybar, const float* zbar, double yNormalisation = 0);

  double yNormalisation() const { return yn_; }
  const double* cmf(int channel) const { return cmf_[channel].data(); }  // 471 values
  // Convention-P coefficients of the CMF (trapezoid), 64 of them.
  const CoeffsD& cmfCoeffs(int channel) const { return cmfCoeffs_[channel]; }
  // Row `channel` of W (kMaxCoeffs entries; the first n are used for n coefficients), already
  // divided by Y_n. Rows do not depend on M.
  const double* weightRow(int channel) const { return w_[channel]; }
  const float* weightRowF(int channel) const { return wf_[channel]; }

  // (c) zeroth coefficient: XYZ = W·c.
  XYZ xyzZeroth(const CoeffsD& c) const;
  // Float hot path (per sample / per pixel): 3 dot products (the dispatched kernel of simd.h).
  XYZf xyzZeroth(const Coeffs& c) const {
    float o[3];
    kernels().dot3(wf_[0], wf_[1], wf_[2], c.c, c.n, o);
    return {o[0], o[1], o[2]};
  }
  // (a) Clenshaw reconstruction on the 1 nm grid + trapezoid.
  XYZ xyzSeries(const CoeffsD& c) const;
  XYZf xyzSeries(const Coeffs& c) const;
  // XYZ of any sampled spectrum on the 1 nm grid (trapezoid): the reference for all methods.
  XYZ xyzOfGrid(const double* values471) const;
  // Colour of the unbounded MESE density (positive; emission), in closed form (docs/math.md (5.6)): the measured
  // moments' colour W·c plus the maximum-entropy (autoregressive) extension of the moments from
  // k = n to kMeseHarmonics − 1 weighted by the CMF coefficients of those harmonics (rows k < 64:
  // the trapezoid coefficients of W; k ≥ 64: exact moments of the piecewise-linear CMFs). For
  // valid moments this equals ∫ g_MESE · cmf, without a quadrature grid, so line spectra (peaks
  // narrower than 1 nm) keep their colour. Shrunk moments (Mese) extend from the shrunk model; the
  // fallback (Mese outcome Fallback: c₀ ≤ 0, non-finite, too invalid) is the zeroth colour W·c.
  // The outcome and the shrinkage β are returned through `outcome` / `shrink` if given.
  XYZ xyzMese(const CoeffsD& c, MeseOutcome* outcome = nullptr, double* shrink = nullptr) const;
  static constexpr int kMeseHarmonics = 128;

 private:
  void init(double yn);
  std::array<std::vector<double>, 3> cmf_;
  std::array<CoeffsD, 3> cmfCoeffs_;
  alignas(32) double w_[3][kMaxCoeffs];
  alignas(32) float wf_[3][kMaxCoeffs];
  std::vector<double> wExt_[3];  // kMeseHarmonics rows of W (see xyzMese)
  double yn_ = 1;
  std::vector<double> xgrid_;  // cos φ(λ_i)
  // Float copies for the per-sample series path, padded to a multiple of 8 grid points (the
  // padding has weight 0): cos φ(λ_i) and w_i · cmf_i / Y_n.
  static constexpr int kGridPadded = (kGridCount + 7) & ~7;
  std::vector<float> xgridF_;
  std::vector<float> cmfWF_[3];
};

// (b) the cosine look-up table for n coefficients: LUT[i][k] = ω_k cos(kφ_i), i = 0..470 (docs/math.md (2.2))
// (ω folded in, so f_M(λ_i) = Σ_k LUT[i][k] c_k). Stores double and float copies.
class CosineLut {
 public:
  CosineLut(const ColorMatcher& cm, int n);
  int size() const { return n_; }
  // Reconstruct on the 1 nm grid (471 values).
  void reconstruct(const CoeffsD& c, double* out471) const;
  void reconstruct(const Coeffs& c, float* out471) const;
  XYZ xyz(const CoeffsD& c) const;
  XYZf xyz(const Coeffs& c) const;

 private:
  const ColorMatcher* cm_;
  int n_, stride_;
  std::vector<double> lut_;
  std::vector<float> lutf_;
  std::vector<float> cmfWf_[3];  // w_i · cmf_i / Y_n (float)
};

// A linear colour method (zeroth, series or lut) as its 3×n matrix: XYZ = A·c. Series and lut
// reconstruct on the 1 nm grid and integrate, which is linear in c, so their matrix is the method
// itself applied (in double) to the unit vectors e_k; applying it costs what zeroth costs (3 dot
// products, the dispatched kernel) and equals the method to rounding. MESE is not linear.
struct LinearColor {
  ColorMethod method = ColorMethod::Zeroth;
  int n = 0;
  alignas(64) double rows[3][kMaxCoeffs] = {};  // entries n..63 are zero
  alignas(64) float rowsF[3][kMaxCoeffs] = {};
  XYZ apply(const CoeffsD& c) const;
  XYZf apply(const Coeffs& c) const {
    float o[3];
    kernels().dot3(rowsF[0], rowsF[1], rowsF[2], c.c, c.n < n ? c.n : n, o);
    return {o[0], o[1], o[2]};
  }
};
inline bool isLinearMethod(ColorMethod m) { return m != ColorMethod::Mese; }
// The matrix of method m for n coefficients (lut: the table to use, built here when null).
// Throws FourierError for Mese or n outside 1..64.
LinearColor linearColor(const ColorMatcher& cm, ColorMethod m, int n, const CosineLut* lut = nullptr);
// The matrix of c ↦ A·product(c, e) (docs/math.md (3.3); the truncated product is linear in c: product(c, e) = P(e)·c
// with P(e)_{kj} = e_{|k−j|} + e_{k+j} for j ≥ 1 and e_k for j = 0), computed in double: the colour
// of a throughput-like vector times a fixed spectrum e (an emitter) without the product.
LinearColor composeWithProduct(const LinearColor& a, const CoeffsD& e);

// CIELAB (docs/math.md (10.1), ΔE76 (10.2)) with white (Xn, Yn, Zn) on the same scale as xyz. Default: D65 with Y = 1.
std::array<double, 3> xyzToLab(const XYZ& xyz, const XYZ& white = {0.95047, 1.0, 1.08883});
double deltaE76(const std::array<double, 3>& lab1, const std::array<double, 3>& lab2);

}  // namespace hf::fourier
