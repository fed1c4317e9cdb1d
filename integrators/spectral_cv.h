// The Fourier estimate as a control variate for wavelength sampling (docs/math.md (7.1)-(7.4); paper eqs. 13-15):
// the wavelength sets (uniform, stratified, hero) and the estimator, shared by the "spectral_cv"
// integrator (integrators/spectral_cv.cpp) and the ColorChecker experiment
// (tools/cv_chart_command.cpp), so that the experiment measures the renderer's own methods.
//
// Per camera sample, with C wavelengths λ_j of marginal pdf p = 1/Δλ each (Δλ = 470 nm):
//   F  = (1/C) Σ_j L(λ_j) x̄(λ_j) / p                  wavelength estimate (unbiased, noisy)
//   G̃  = (1/C) Σ_j L̃(λ_j) x̄(λ_j) / p                 the path's Fourier radiance L̃ at the same λ_j
//   G  = Δλ ⟨W, c⟩                                     its exact integral (zeroth coefficient, docs/math.md (4.2))
//   estimate = F + α (G − G̃)
// E[G̃ | L̃] = G holds because each λ_j is marginally uniform and INDEPENDENT of L̃: nothing that
// shapes the path (directions, lobe choices, Russian roulette, termination) may depend on the λ_j.
// The integrator therefore drives the path with a separate direction wavelength λ_d (see
// spectral_cv.cpp), and the estimate is unbiased for any α that does not depend on this sample.
// (G and G̃ use the same 1 nm CMF table: G by the library's trapezoid rule, G̃ by linear
// interpolation; the two integrals of L̃ x̄ differ by O(1e-6) relative, far below any noise.)
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>

#include "hydra_core/spectra/color.h"
#include "hydra_core/sampling/sampler.h"
#include "hydra_fourier/fourier.h"

namespace hf::cv {

enum class WavelengthSet { Uniform, Stratified, Hero };
constexpr int kMaxWavelengths = 32;

inline const char* setName(WavelengthSet s) {
  return s == WavelengthSet::Uniform ? "uniform" : s == WavelengthSet::Stratified ? "stratified" : "hero";
}
inline WavelengthSet parseSet(const std::string& s) {
  if (s == "uniform") return WavelengthSet::Uniform;
  if (s == "stratified") return WavelengthSet::Stratified;
  if (s == "hero") return WavelengthSet::Hero;
  throw std::invalid_argument("unknown wavelength set '" + s + "' (uniform, stratified, hero)");
}
// Sampler dimensions a set consumes (C independent numbers, or one for hero rotation).
inline int setDimensions(WavelengthSet s, int C) { return s == WavelengthSet::Hero ? 1 : C; }

// C wavelengths in [360, 830) nm, each marginally uniform (pdf 1/470; docs/math.md (6.1), (6.6)):
//   uniform    : independent,
//   stratified : one jittered sample in each of C equal strata,
//   hero       : one uniform offset, the others rotated by Δλ/C (Wilkie et al. 2014).
// `u` holds setDimensions(s, C) uniform numbers.
inline void wavelengthsFrom(WavelengthSet s, int C, const float* u, float* lambda) {
  for (int j = 0; j < C; ++j) {
    float x;
    if (s == WavelengthSet::Uniform) {
      x = u[j];
    } else if (s == WavelengthSet::Stratified) {
      x = (float(j) + u[j]) / float(C);
    } else {
      x = u[0] + float(j) / float(C);
      if (x >= 1) x -= 1;
    }
    x = std::min(x, 0x1.fffffep-1f);
    lambda[j] = kLambdaMin + x * kLambdaRange;
  }
}
inline void sampleWavelengths(WavelengthSet s, int C, Sampler& smp, float* lambda) {
  float u[kMaxWavelengths];
  const int d = setDimensions(s, C);
  for (int i = 0; i < d; ++i) u[i] = smp.next1D();
  wavelengthsFrom(s, C, u, lambda);
}

// The 1 nm grid cell of a wavelength (SpectralQuery's precomputed look-up).
inline void gridCell(float lambda, int& cell, float& frac) {
  float x = clampv(lambda - kLambdaMin, 0.0f, float(kCieCount - 1));
  cell = std::min(int(x), kCieCount - 2);
  frac = x - float(cell);
}
// x̄, ȳ, z̄ at a grid cell (linear interpolation of the 1 nm table, as SampledRep does).
inline Vec3 cmfAt(int i, float f) {
  const float* tx = cieX();
  const float* ty = cieY();
  const float* tz = cieZ();
  return {tx[i] + f * (tx[i + 1] - tx[i]), ty[i] + f * (ty[i + 1] - ty[i]), tz[i] + f * (tz[i + 1] - tz[i])};
}

// Accumulates Σ_j v_j x̄(λ_j) Δλ / (C ∫ȳ): the XYZ of C wavelength values (uniform pdf).
struct XYZAccumulator {
  double x = 0, y = 0, z = 0;
  void add(const Vec3& cmf, double v) { x += v * cmf.x, y += v * cmf.y, z += v * cmf.z; }
  Vec3 result(int C) const {
    const double k = double(kLambdaRange) / (double(C) * kCieYIntegral);
    return {float(x * k), float(y * k), float(z * k)};
  }
};

// The three terms of one sample's estimate (XYZ).
struct Terms {
  Vec3 F, Gt, G;
  Vec3 estimate(const Vec3& alpha) const {
    return {F.x + alpha.x * (G.x - Gt.x), F.y + alpha.y * (G.y - Gt.y), F.z + alpha.z * (G.z - Gt.z)};
  }
};

// G̃ and G of a coefficient vector at C wavelengths (cells precomputed).
inline void fourierTerms(const fourier::Coeffs& c, const fourier::ColorMatcher& cm, int C, const float* lambda,
                         const int* cell, const float* frac, Vec3& Gt, Vec3& G) {
  XYZAccumulator a;
  for (int j = 0; j < C; ++j) a.add(cmfAt(cell[j], frac[j]), double(fourier::evalSeries(c, lambda[j])));
  Gt = a.result(C);
  fourier::XYZf g = cm.xyzZeroth(c);
  G = {g.x, g.y, g.z};
}

// Exact colour weights of an emitter spectrum E for a coefficient vector b of the path throughput
// (docs/math.md (7.6)):
//   XYZ_c = Σ_k W[c][k] b_k = ∫ b̃(λ) E(λ) cmf_c(λ) dλ / ∫ȳ,   W[c][k] = ω_k ∫ cos(kφ) E cmf_c dλ / ∫ȳ
// (ω₀ = 1, ω_k = 2; b̃ the series of b). The integral is composite Simpson on 1/4 nm panels of E times
// the linearly interpolated 1 nm CMFs: exact to ~1e-9 relative for tables with knots on whole
// nanometres (the integrand is smooth inside every panel). With it the control variate keeps the
// lamp's peaks EXACTLY (only the throughput is a truncated series): G̃ = (1/C) Σ_j b̃(λ_j) E(λ_j) x̄/p
// has the same peaks as F, which is what makes it correlate under line spectra.
struct EmitterWeights {
  alignas(32) float w[3][fourier::kMaxCoeffs + 4] = {};
  template <class Fn>
  void build(const Fn& E) {
    constexpr int kPerNm = 4;
    const int panels = int(kLambdaRange) * kPerNm;  // even
    const double h = 1.0 / kPerNm;
    double acc[3][fourier::kMaxCoeffs] = {};
    for (int i = 0; i <= panels; ++i) {
      const double l = kLambdaMin + i * h;
      const double sw = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      int cell;
      float frac;
      gridCell(float(l), cell, frac);
      const Vec3 cmf = cmfAt(cell, frac);
      const double e = double(E(float(l))) * sw * h / 3.0;
      const double x = fourier::cosPhase(l);
      double t0 = 1, t1 = x;  // Chebyshev T_k(cos φ) = cos kφ
      for (int k = 0; k < fourier::kMaxCoeffs; ++k) {
        const double t = k == 0 ? 1.0 : (k == 1 ? x : 2 * x * t1 - t0);
        if (k >= 2) t0 = t1, t1 = t;
        acc[0][k] += e * cmf.x * t;
        acc[1][k] += e * cmf.y * t;
        acc[2][k] += e * cmf.z * t;
      }
    }
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < fourier::kMaxCoeffs; ++k) w[c][k] = float((k == 0 ? 1.0 : 2.0) * acc[c][k] / kCieYIntegral);
  }
  Vec3 xyz(const fourier::Coeffs& b) const {
    double s[3] = {0, 0, 0};
    for (int k = 0; k < b.n; ++k)
      for (int c = 0; c < 3; ++c) s[c] += double(w[c][k]) * b.c[k];
    return {float(s[0]), float(s[1]), float(s[2])};
  }
};

// Adds the G̃ and G of throughput coefficients b lit by an emitter E (weights W, E's values at the
// C wavelengths in Eval) to Gt and G.
inline void emitterTerms(const fourier::Coeffs& b, const EmitterWeights& W, const float* Eval, int C, const float* lambda,
                         const int* cell, const float* frac, Vec3& Gt, Vec3& G) {
  XYZAccumulator a;
  for (int j = 0; j < C; ++j)
    a.add(cmfAt(cell[j], frac[j]), double(fourier::evalSeries(b, lambda[j])) * double(Eval[j]));
  Gt = Gt + a.result(C);
  G = G + W.xyz(b);
}

// α* = Cov(F, D) / Var(D) (docs/math.md (7.5)) with D = G̃ − G, from sums over earlier samples, per XYZ channel.
// Sums of several pixels are pooled by adding their centred moments (within-pixel covariances), so
// that differing pixel means do not enter. Clamped to [lo, hi]; `fallback` when Var(D) is ~0.
struct AlphaStats {
  double sF[3] = {0, 0, 0}, sD[3] = {0, 0, 0}, sFD[3] = {0, 0, 0}, sDD[3] = {0, 0, 0};
  double n = 0;
  void add(const Terms& t) {
    const float F[3] = {t.F.x, t.F.y, t.F.z};
    const float D[3] = {t.Gt.x - t.G.x, t.Gt.y - t.G.y, t.Gt.z - t.G.z};
    for (int c = 0; c < 3; ++c) sF[c] += F[c], sD[c] += D[c], sFD[c] += double(F[c]) * D[c], sDD[c] += double(D[c]) * D[c];
    n += 1;
  }
  // Centred moments: cov[c] += Σ(F−F̄)(D−D̄), var[c] += Σ(D−D̄)².
  void centred(double* cov, double* var) const {
    if (n < 2) return;
    for (int c = 0; c < 3; ++c) {
      cov[c] += sFD[c] - sF[c] * sD[c] / n;
      var[c] += sDD[c] - sD[c] * sD[c] / n;
    }
  }
};
inline Vec3 alphaFromMoments(const double* cov, const double* var, double n, float lo, float hi, float fallback) {
  float a[3];
  for (int c = 0; c < 3; ++c) {
    double v = var[c];
    a[c] = (n >= 8 && v > 1e-30 && std::isfinite(v) && std::isfinite(cov[c])) ? clampv(float(cov[c] / v), lo, hi) : fallback;
  }
  return {a[0], a[1], a[2]};
}

}  // namespace hf::cv
