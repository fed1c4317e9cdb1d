// Tabulated spectra and the visible range. Wavelengths in nm.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

constexpr float kLambdaMin = 360.0f;
constexpr float kLambdaMax = 830.0f;
constexpr float kLambdaRange = kLambdaMax - kLambdaMin;  // 470 nm

// Piecewise-linear spectrum over strictly ascending wavelengths.
// Outside the tabulated range the outermost value is held (documented choice, docs/math.md §1, shared by every
// spectral representation so that wavelength and Fourier renders see the same function; HydraCore3
// takes 0 outside, which makes e.g. 400-nm-start reflectances black below 400 nm).
class TabulatedSpectrum {
 public:
  TabulatedSpectrum() = default;
  // Validates: same sizes, >= 1 sample, finite values, strictly ascending wavelengths.
  TabulatedSpectrum(std::vector<float> lambda, std::vector<float> value, const SourceLoc& loc = {});
  static TabulatedSpectrum constant(float v) { return TabulatedSpectrum({kLambdaMin}, {v}); }

  float eval(float lambda) const;
  // out[i] = eval(lambda[i]); a branch-light loop for uniformly spaced data (the common 1/4/5 nm
  // tables), which the compiler vectorises.
  void evalMany(const float* lambda, int n, float* out) const;
  // Spectra whose knots all lie on whole nanometres are also kept on the 360..830 nm grid (471
  // nodes; linear interpolation between nodes is the same function). evalGrid() then takes the
  // precomputed grid cells of SpectralQuery.
  bool hasGrid() const { return !grid_.empty(); }
  void evalGrid(const int* cell, const float* frac, int n, float* out) const {
    const float* g = grid_.data();
    for (int j = 0; j < n; ++j) {
      const float a = g[cell[j]], b = g[cell[j] + 1];
      out[j] = a + frac[j] * (b - a);
    }
  }
  const std::vector<float>& lambdas() const { return lambda_; }
  const std::vector<float>& values() const { return value_; }
  float maxValue() const;
  std::string name;  // for messages

 private:
  std::vector<float> lambda_, value_;
  // O(1) lookup: bucket_[b] = index of the first sample with λ > front + b (1 nm buckets), so
  // eval() walks at most the samples inside one nanometre instead of a binary search.
  std::vector<uint32_t> bucket_;
  std::vector<float> slope_;  // (v[i+1] - v[i]) / (λ[i+1] - λ[i])
  // Direct-index path: equally spaced samples, or samples that all sit on whole nanometres
  // (resampled once at 1 nm: the same piecewise-linear function, since every knot is a node).
  bool uniform_ = false;
  float step_ = 1, invStep_ = 1;
  std::vector<float> uniformValues_;
  std::vector<float> grid_;  // values at 360, 361, ..., 830 nm (empty unless all knots are whole nm)
  void buildBuckets();
};

}  // namespace hf
